#!/usr/bin/env bash
# The dashboard as a person sees it: a short scenario runs through the real services (eco-spat,
# eco-policy, eco-simulator paced at 15x real time) while Chromium loads the emission monitor's
# page; dashboard_test.mjs checks it (no console errors, the charts advance, AV and human both
# drawn, health and the IDM reference shown, the stored run selectable) and saves a screenshot
# to BUILD/tests/browser/dashboard.png.
#   dashboard_browser.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
bin="$1"
src="$(cd "$2" && pwd)"
out="$bin/tests/browser"
work="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  sleep 0.5
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; for f in "$work"/*.log; do echo "== $f"; tail -8 "$f"; done >&2; exit 1; }

chromium="${ECO_CHROMIUM:-/usr/bin/chromium}"
[ -x "$chromium" ] || fail "$chromium is missing: deploy/eco.sh install sets up Debian's chromium"
[ -d "$src/tests/browser/node_modules/playwright-core" ] ||
  fail "playwright-core is missing: deploy/eco.sh install runs npm ci in tests/browser"

svc="$bin/services"
short="$src/tests/integration/data/short.yaml"
domain=$((1 + $$ % 19))   # its own range of DDS domains (tests/CMakeLists.txt)
mkdir -p "$out"

"$svc/scenarios/eco-scenarios" generate --suite "$src/tests/integration/data/tiny.yaml" \
  --out "$work/suite" --quiet >/dev/null
catalog="$work/suite/catalog.csv"
scenario=a0001-p20
# The IDM baseline of the scenario, for the reference line.
"$svc/eval/eco-eval" --catalog "$catalog" --method idm --config "$short" \
  --filter "scenario_id=$scenario" --out "$work/idm.csv" --quiet >/dev/null

"$svc/emission_monitor/eco-emission-monitor" --config "$src/configs/services/emission_monitor.yaml" \
  --db "$work/emissions.sqlite" --domain "$domain" --http-port 0 --idm-baseline "$work/idm.csv" \
  --quiet >"$work/monitor.log" 2>&1 &
pids+=($!)
url=""
for _ in $(seq 100); do
  url=$(sed -n 's/.*dashboard at \(http[^ ]*\).*/\1/p' "$work/monitor.log" | head -1)
  [ -n "$url" ] && break
  sleep 0.1
done
[ -n "$url" ] || fail "the monitor printed no dashboard address"
echo "dashboard at $url"

"$svc/spat/eco-spat" --config "$src/configs/services/spat.yaml" --domain "$domain" >"$work/spat.log" 2>&1 &
pids+=($!)
"$svc/policy/eco-policy" --config "$src/configs/services/policy.yaml" --evaluation "$short" \
  --domain "$domain" >"$work/policy.log" 2>&1 &
pids+=($!)
"$svc/simulator/eco-simulator" --config "$src/configs/services/simulator.yaml" --evaluation "$short" \
  --catalog "$catalog" --scenario "$scenario" --domain "$domain" --realtime 15 >"$work/sim.log" 2>&1 &
sim_pid=$!
pids+=($sim_pid)

node "$src/tests/browser/dashboard_test.mjs" "$url" "$out/dashboard.png" "$chromium" ||
  fail "the dashboard check failed"
wait "$sim_pid" || fail "the simulator did not finish its episode"
echo "screenshot: $out/dashboard.png"
