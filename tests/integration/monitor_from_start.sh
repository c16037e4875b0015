#!/usr/bin/env bash
# The emission monitor, SPaT, policy and simulator started at the same moment, the simulator
# running flat out (as deploy/compose.yaml starts it, once the others are up): with --monitors 1
# its first tick waits for the monitor's readers of vehicle states and clock, so the monitor
# observes the episode from its first tick and records it as observed from the start. (Without
# the wait, the first ticks' volatile samples go out before discovery has matched the monitor:
# in a container run of the compose file the monitor first heard of the episode at tick 867 of
# 2,050.)
set -euo pipefail
bin="$1"
src="$(cd "$2" && pwd)"
domain=$((70 + $$ % 10))   # its own range of DDS domains (tests/CMakeLists.txt)
# shellcheck source=services_lib.sh
source "$src/tests/integration/services_lib.sh"
db="$work/monitor.sqlite"

"$svc/emission_monitor/eco-emission-monitor" --config "$src/configs/services/emission_monitor.yaml" \
  --db "$db" --domain "$domain" --http-port 0 --quiet >>"$work/monitor.log" 2>&1 &
pids+=($!)
start_spat spat
start_policy policy
"$svc/simulator/eco-simulator" --config "$src/configs/services/simulator.yaml" --evaluation "$short" \
  --catalog "$catalog" --scenario a0001-p20 --domain "$domain" --monitors 1 \
  --out "$work/run.csv" >"$work/sim.log" 2>&1 || fail "the simulator failed"

episode() {  # -> status, observed_from_start and first_tick of the monitor's one episode
  python3 - "$db" <<'PY'
import sqlite3, sys
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
rows = db.execute("SELECT status, observed_from_start, first_tick, last_tick FROM episodes").fetchall()
print(*(rows[0] if len(rows) == 1 else (f"{len(rows)} episodes",)))
PY
}
for _ in $(seq 100); do   # the monitor writes the episode's end within a second or so
  [ -f "$db" ] && [ "$(episode 2>/dev/null | cut -d' ' -f1)" = finished ] && break
  sleep 0.1
done
read -r status from_start first_tick last_tick <<< "$(episode)"
# The episode's clocks: one per step of the horizon (tests/integration/data/short.yaml), ticks from 0.
final_tick=$(python3 -c 'import sys, yaml; e = yaml.safe_load(open(sys.argv[1]))["episode"]
print(round(e["horizon_s"] / e["step_s"]) - 1)' "$short")
[ "$status" = finished ] || fail "the monitor's episode is '$status', not finished"
[ "$from_start" = 1 ] || fail "the monitor first heard of the episode at tick $first_tick"
[ "$first_tick" = 0 ] || fail "the monitor's episode starts at tick $first_tick"
# The end event names the last tick, so the monitor closes the episode only once it has it.
[ "$last_tick" = "$final_tick" ] || fail "the monitor's episode ends at tick $last_tick, not $final_tick"
echo "monitor from start: episode finished, observed from tick 0 to $final_tick"
