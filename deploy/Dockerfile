# The image of the eco-driving services (deploy/compose.yaml runs four containers of it).
# Built and checked by tests/container/image_test.sh (Docker or Podman; README, Deployment).
#
# Build from the repository root, with any builder (BuildKit or the legacy one; no frontend
# image to pull, no named contexts):
#   docker build -f deploy/Dockerfile -t eco-mrtl:latest .
# The NeuralMOVES data is not in the image: it sits beside the checkout
# (../shared/data/neuralmoves) and a container mounts it read-only at /opt/shared/data/neuralmoves
# (deploy/compose.yaml does), where ECO_NEURALMOVES_DIR below points.
#
# Two stages: `build` has the development packages and compiles; the image itself has only
# what the services need at run time (deploy/eco.sh: runtime_packages), the programs, the
# configs and the smoke suite.
FROM debian:bookworm AS build

ARG ECO_PRESET=release

SHELL ["/bin/bash", "-o", "pipefail", "-c"]
ENV DEBIAN_FRONTEND=noninteractive

# The layout of a checkout: the sources in /opt/eco, the shared data mounted at /opt/shared, so
# the build compiles in ../shared/data/neuralmoves as on a workstation and the services run from
# /opt/eco with the same relative config paths (configs/services/*.yaml) as in the compose
# commands.
WORKDIR /opt/eco

# The package list lives in deploy/eco.sh only; copied alone first, so this layer is rebuilt
# when the list changes and reused when only the sources do.
COPY deploy/eco.sh deploy/eco.sh
RUN deploy/eco.sh install && rm -rf /var/lib/apt/lists/*

# Only what the build needs: a host's build/ or out/ folders must not come along (a CMake cache
# from another path would break the configure step).
COPY CMakeLists.txt CMakePresets.json ./
COPY idl idl
COPY libs libs
COPY services services
COPY configs configs
COPY tests tests
COPY deploy deploy

# The release preset (tests are run by `deploy/eco.sh test` on a workstation, not in the image).
# Every service executable goes on PATH; the build tree is dropped afterwards (the programs are
# linked statically against the project's libraries and find configs and data by the absolute
# /opt/eco and /opt/shared paths compiled in, or by the relative paths of their command lines).
RUN cmake --preset "${ECO_PRESET}" -DECO_BUILD_TESTS=OFF -DECO_BUILD_BENCHMARKS=OFF \
 && cmake --build "build/${ECO_PRESET}" -j "$(nproc)" \
 && find "build/${ECO_PRESET}/services" -mindepth 2 -maxdepth 2 -type f -name 'eco-*' -perm -u+x \
      -exec install -m 0755 -t /usr/local/bin {} + \
 && rm -rf build \
 && eco-scenarios generate --suite configs/scenarios/smoke.yaml --out out/scenarios/smoke --quiet

FROM debian:bookworm

SHELL ["/bin/bash", "-o", "pipefail", "-c"]
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /opt/eco

COPY deploy/eco.sh deploy/eco.sh
RUN deploy/eco.sh install-runtime && rm -rf /var/lib/apt/lists/*

# The same paths as in the build stage: the programs find configs by the absolute /opt/eco paths
# compiled in. The default scenario of the simulator's config (configs/services/simulator.yaml)
# comes from the smoke suite generated there.
COPY --from=build /usr/local/bin/eco-* /usr/local/bin/
COPY --from=build /opt/eco/configs configs
COPY --from=build /opt/eco/out out
COPY --from=build /opt/eco/deploy deploy
COPY tests/integration/same_results.py tests/integration/same_results.py

# Not root: a system user owning only the health-file and database folders.
RUN useradd --system --uid 10001 --home-dir /opt/eco --shell /usr/sbin/nologin eco \
 && mkdir -p /run/eco /var/lib/eco \
 && chown eco:eco /run/eco /var/lib/eco
USER eco

ENV ECO_NEURALMOVES_DIR=/opt/shared/data/neuralmoves

# The compose file gives each container its service's command.
CMD ["eco-launch", "--help"]
