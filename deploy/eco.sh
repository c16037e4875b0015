#!/usr/bin/env bash
# One entry point for setting up, building, running and testing the project on Debian bookworm.
#   deploy/eco.sh install   Debian packages the project needs (apt-get; as root or with sudo)
#   deploy/eco.sh install-runtime
#                           only those the services need to run (the container image's)
#   deploy/eco.sh build     configure and build with CMake preset $ECO_PRESET (default release)
#   deploy/eco.sh run       install + build, then the main job: the V2X deployment (simulator,
#                           SPaT, MRTL policy, emission monitor over DDS) on the default
#                           scenario at 20 % AV penetration, with the live emission summary and
#                           the web dashboard (its address is printed first)
#   deploy/eco.sh eval      install + build, then IDM and the nominal controller evaluated on the
#                           default suite, printing their tables
#   deploy/eco.sh test      install + build, then every test (ctest), and in the sanitizer tree
#                           (CMake preset fuzz: clang, ASan, UBSan) every test again, services
#                           included, and the fuzz targets (a bounded, seeded run)
#   deploy/eco.sh fuzz [S]  install, then each fuzz target for S seconds (default 300), new
#                           inputs and any crash kept under out/fuzz/
#   deploy/eco.sh bench     install + build, then the benchmarks (full suite: slow)
#   deploy/eco.sh train     install + build, then the paper suite and the four trained policies
#                           (MRTL and MTL at 20 % and 100 %) into configs/policies/<run>/; a run
#                           with snapshots ships the one chosen by deploy/select_policy.sh
#   deploy/eco.sh report    install + build, then the results report from scratch: suites, every
#                           method evaluated, noise sweeps, docs/results and README's Results
#                           (deploy/reproduce.sh; 25-70 min on 2 cores)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
preset="${ECO_PRESET:-release}"
build="$root/build/$preset"
jobs="${ECO_JOBS:-$(nproc)}"

packages=(
  build-essential cmake ninja-build pkg-config clang-format clang libclang-rt-14-dev
  sumo sumo-tools
  xvfb x11-utils  # sumo-gui on a virtual display: the eco-simulator --gui test
  libfastrtps-dev fastddsgen fastdds-tools
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libsqlite3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  iproute2
  openssl libssl-dev tshark
  libcpp-httplib-dev
  chromium
  python3-matplotlib python3-sklearn
)
# What the services need at run time, and no more: the container image's runtime stage
# (deploy/Dockerfile; `deploy/eco.sh install-runtime`). The shared libraries the programs link
# (readelf -d: NEEDED), SUMO's own, python3 for the image's check (tests/container/image_test.sh)
# and openssl for deploy/keystore.sh.
runtime_packages=(
  sumo libfastrtps2.9 libfastcdr1 libyaml-cpp0.7 libsqlite3-0 libssl3 libcpp-httplib0.11
  python3 openssl
)
# npm runs the browser test's driver: Debian's unless a Node.js with its own npm is installed
# already (NodeSource's nodejs conflicts with Debian's npm).
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

install_packages() {  # package... : those not installed yet, through apt-get
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ "${#missing[@]}" -gt 0 ]; then
    echo "installing: ${missing[*]}"
    as_root apt-get update -qq
    # tshark (the capture test) would ask whether non-root users may capture: they may not.
    echo "wireshark-common wireshark-common/install-setuid boolean false" | as_root debconf-set-selections
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

install() {
  install_packages "${packages[@]}"
  # The browser test's driver (playwright-core, exact version in the lock file), not a browser:
  # it drives Debian's /usr/bin/chromium. Absent where only this script was copied (the image).
  local npm_dir="$root/tests/browser"
  if [ -f "$npm_dir/package-lock.json" ] &&
     { [ ! -f "$npm_dir/node_modules/.package-lock.json" ] ||
       [ "$npm_dir/package-lock.json" -nt "$npm_dir/node_modules/.package-lock.json" ]; }; then
    (cd "$npm_dir" && npm ci --no-audit --no-fund --loglevel=error)
  fi
}

build() {
  cmake --preset "$preset" -S "$root" >/dev/null
  cmake --build "$build" -j "$jobs"
}

smoke_suite() {
  "$build/services/scenarios/eco-scenarios" generate --suite "$root/configs/scenarios/smoke.yaml" \
    --out "$root/out/scenarios/smoke" --jobs "$jobs" --quiet
}

run() {
  smoke_suite
  # Secure mode: ECO_DDS_KEYSTORE names the keystore; a missing one is created first.
  if [ -n "${ECO_DDS_KEYSTORE:-}" ] && [ ! -e "$ECO_DDS_KEYSTORE" ]; then
    "$root/deploy/keystore.sh" create "$ECO_DDS_KEYSTORE"
  fi
  local set=(--set "simulator.realtime=${ECO_REALTIME:-10}")
  # The IDM reference line, once `deploy/eco.sh eval` has made it.
  if [ -f "$root/out/results/smoke-idm.csv" ]; then
    set+=(--set "emission-monitor.idm-baseline=out/results/smoke-idm.csv")
  fi
  echo "dashboard: http://127.0.0.1:${ECO_DASHBOARD_PORT:-8787}/ (live while the episode runs)"
  # Paced (ECO_REALTIME times real time) so the live summary can be followed; 0 runs flat out.
  ECO_BUILD_DIR="build/$preset" "$build/services/launch/eco-launch" --file "$root/deploy/compose.yaml" \
    up --exit-with simulator "${set[@]}"
}

evaluate() {
  smoke_suite
  for method in idm nominal; do
    "$build/services/eval/eco-eval" --catalog "$root/out/scenarios/smoke/catalog.csv" \
      --method "$method" --jobs "$jobs" --out "$root/out/results/smoke-$method.csv" --quiet
  done
}

test_all() {
  (cd "$build" && ctest --output-on-failure -j "$jobs" --timeout 900)
  cmake --preset fuzz -S "$root" >/dev/null
  cmake --build "$root/build/fuzz" -j "$jobs"
  (cd "$root/build/fuzz" && ctest --output-on-failure -j "$jobs" --timeout 900)
}
fuzz_targets=(fuzz_config fuzz_policy_file fuzz_dds_samples fuzz_monitor_samples)
fuzz_build() {
  cmake --preset fuzz -S "$root" >/dev/null
  cmake --build "$root/build/fuzz" -j "$jobs" --target fuzz_targets
}
fuzz() {
  fuzz_build
  local t
  for t in "${fuzz_targets[@]}"; do
    mkdir -p "$root/out/fuzz/$t"
    echo "== $t for $1 s"
    "$root/build/fuzz/tests/fuzz/$t" -max_total_time="$1" -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$root/out/fuzz/$t-" "$root/out/fuzz/$t" "$root/build/fuzz/tests/fuzz/corpus/$t"
  done
}

paper_suite() {
  "$build/services/scenarios/eco-scenarios" generate --suite "$root/configs/scenarios/paper.yaml" \
    --out "$root/out/scenarios/paper" --jobs "$jobs" --quiet
}

# Each run resumes where an interrupted one stopped; the result lands beside its config and log.
train() {
  paper_suite
  for run in ${ECO_TRAIN_RUNS:-mrtl-p20 mrtl-p100 mtl-p20 mtl-p100}; do
    "$build/services/trainer/eco-trainer" --config "$root/configs/training/$run.yaml" \
      --catalog "$root/out/scenarios/paper/catalog.csv" --out "$root/out/training/$run" --resume
    local out="$root/out/training/$run" dest="$root/configs/policies/$run"
    mkdir -p "$dest"
    cp "$out/training_log.csv" "$dest/"
    if [ -d "$out/snapshots" ]; then
      # A run with snapshots ships the one that does best on training approaches.
      local config="$root/configs/training/$run.yaml"
      ECO_JOBS="$jobs" "$root/deploy/select_policy.sh" "$build" "$out" \
        "$root/out/scenarios/paper/catalog.csv" "$(sed -n 's/^method: *//p' "$config")" \
        "$(sed -n 's/^penetration: *//p' "$config")"
      cp "$out/selected.eco" "$dest/policy.eco"
      cp "$out/selection.csv" "$dest/"
    else
      cp "$out/policy.eco" "$dest/"
    fi
  done
}

bench() {
  "$root/tests/bench/eval_baseline_bench.sh" "$build" "${ECO_BENCH_SUITE:-$root/configs/scenarios/paper.yaml}"
  "$root/tests/bench/deployment_bench.sh" "$build"
}

report() {
  ECO_JOBS="$jobs" "$root/deploy/reproduce.sh" "$build"
}

case "${1:-}" in
  install) install ;;
  install-runtime) install_packages "${runtime_packages[@]}" ;;
  build) build ;;
  run) install; build; run ;;
  eval) install; build; evaluate ;;
  test) install; build; test_all ;;
  fuzz) install; fuzz "${2:-300}" ;;
  bench) install; build; bench ;;
  train) install; build; train ;;
  report) install; build; report ;;
  *) sed -n '2,24p' "$0" | sed 's/^# \{0,1\}//'; exit 2 ;;
esac
