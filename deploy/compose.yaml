# The eco-driving deployment: four DDS services on one host. One description, two runners:
#   docker compose -f deploy/compose.yaml up --build --exit-code-from simulator   (containers)
#   eco-launch up --exit-with simulator                                           (native)
# Written for Compose v2 and for Debian bookworm's docker-compose 1.29 alike, hence no top-level
# `name` (1.29 refuses it) and no named build contexts (neither 1.29 nor the legacy builder has
# them): the image is built from the checkout alone.
# Docker Compose ignores the x-* keys; eco-launch reads x-native (the host's command lines, paths
# relative to the repository) in place of the container values and ignores the container-only
# keys (image, build, volumes, network_mode, ipc) with one note. `eco-launch config` prints the
# native plan.
#
# A $ that the shell must see is written $$: Compose (and eco-launch) interpolate ${VAR} and $VAR
# in every value, and refuse "$(".
# Native runs only: where the services run and find their programs.
x-native:
  project_dir: ..  # relative to this file: the repository
  # The services' build folders go in front of PATH, so the native commands name the same
  # programs as the container's (which has them installed on PATH).
  path: ["${ECO_BUILD_DIR:-build/release}/services/*"]
  dirs: [out/run]  # health files and the emissions database

# The NeuralMOVES data of the paper's group stays beside the checkout (../shared), outside the
# image: every container mounts it read-only where the image's ECO_NEURALMOVES_DIR points.
# ECO_NEURALMOVES_DIR on the host names another copy.
x-neuralmoves: &neuralmoves ${ECO_NEURALMOVES_DIR:-../../shared/data/neuralmoves}:/opt/shared/data/neuralmoves:ro

# Shared by every service (YAML merge keys).
x-service: &service
  image: eco-mrtl:latest
  build:
    context: ..
    dockerfile: deploy/Dockerfile
  volumes: [*neuralmoves]
  # DDS over loopback (configs/dds/loopback.xml) needs the host's network.
  network_mode: host
  stop_grace_period: 10s
  # Secure mode (DDS Security): the keystore of deploy/keystore.sh, each service in its own
  # enclave; empty runs open. In a container the path is the container's: mount the keystore.
  environment:
    ECO_DDS_KEYSTORE: ${ECO_DDS_KEYSTORE:-}

# A health file is rewritten every second by a healthy service: healthy while it is fresh.
x-health: &health
  interval: 1s
  timeout: 1s
  retries: 5
  start_period: 5s

services:
  # Serves the dashboard on 127.0.0.1:${ECO_DASHBOARD_PORT:-8787} (host network: no port mapping
  # needed; http.bind in its config to serve other hosts).
  emission-monitor:
    <<: *service
    command: [eco-emission-monitor, --config, configs/services/emission_monitor.yaml,
              --db, /var/lib/eco/emissions.sqlite,
              --health-file, /run/eco/emission-monitor.health,
              --http-port, "${ECO_DASHBOARD_PORT:-8787}"]
    volumes:
      - *neuralmoves
      - emissions:/var/lib/eco
    healthcheck:
      <<: *health
      test: ["CMD-SHELL", "test -n \"$$(find /run/eco/emission-monitor.health -newermt '-3 seconds' 2>/dev/null)\""]
    restart: unless-stopped
    x-native:
      command: [eco-emission-monitor, --config, configs/services/emission_monitor.yaml,
                --db, out/emissions.sqlite,
                --health-file, out/run/emission-monitor.health,
                --http-port, "${ECO_DASHBOARD_PORT:-8787}"]
      healthcheck:
        test: ["CMD-SHELL", "test -n \"$$(find out/run/emission-monitor.health -newermt '-3 seconds' 2>/dev/null)\""]

  spat:
    <<: *service
    command: [eco-spat, --config, configs/services/spat.yaml,
              --health-file, /run/eco/spat.health]
    healthcheck:
      <<: *health
      test: ["CMD-SHELL", "test -n \"$$(find /run/eco/spat.health -newermt '-3 seconds' 2>/dev/null)\""]
    restart: unless-stopped
    x-native:
      command: [eco-spat, --config, configs/services/spat.yaml,
                --health-file, out/run/spat.health]
      healthcheck:
        test: ["CMD-SHELL", "test -n \"$$(find out/run/spat.health -newermt '-3 seconds' 2>/dev/null)\""]

  policy:
    <<: *service
    command: [eco-policy, --config, configs/services/policy.yaml,
              --method, mrtl, --policy, configs/policies/mrtl-p20/policy.eco,
              --health-file, /run/eco/policy.health]
    healthcheck:
      <<: *health
      test: ["CMD-SHELL", "test -n \"$$(find /run/eco/policy.health -newermt '-3 seconds' 2>/dev/null)\""]
    restart: unless-stopped
    x-native:
      command: [eco-policy, --config, configs/services/policy.yaml,
                --method, mrtl, --policy, configs/policies/mrtl-p20/policy.eco,
                --health-file, out/run/policy.health]
      healthcheck:
        test: ["CMD-SHELL", "test -n \"$$(find out/run/policy.health -newermt '-3 seconds' 2>/dev/null)\""]

  # Drives the run; exits 0 at its end, so on-failure restarts only a crash. Further options:
  # natively `eco-launch --set simulator.OPTION=VALUE up`, in containers
  # `docker compose run simulator eco-simulator --config ... --OPTION VALUE`.
  simulator:
    <<: *service
    # --monitors 1: the first tick waits for the emission monitor's readers, or a run flat out
    # would be hundreds of simulated seconds along before the monitor heard of it.
    command: [eco-simulator, --config, configs/services/simulator.yaml, --monitors, "1",
              --health-file, /run/eco/simulator.health]
    depends_on:
      emission-monitor: {condition: service_healthy}
      spat: {condition: service_healthy}
      policy: {condition: service_healthy}
    healthcheck:
      <<: *health
      test: ["CMD-SHELL", "test -n \"$$(find /run/eco/simulator.health -newermt '-3 seconds' 2>/dev/null)\""]
    restart: on-failure
    x-native:
      command: [eco-simulator, --config, configs/services/simulator.yaml, --monitors, "1",
                --health-file, out/run/simulator.health]
      healthcheck:
        test: ["CMD-SHELL", "test -n \"$$(find out/run/simulator.health -newermt '-3 seconds' 2>/dev/null)\""]

volumes:
  emissions:
    name: eco-mrtl-emissions  # the same whatever the project is called
