#!/usr/bin/env bash
# By hand, not in ctest: the emission monitor frozen (SIGSTOP) for PAUSE seconds at a random
# moment of the short test episode, the simulator paced at 100x real time with --monitors 1, RUNS
# times. Each run must end with the simulator's exit 0 and the monitor's episode finished with
# every tick (0 to the last) and no sample refused. A run whose simulator has not ended after
# 100 s counts as a hang: the backtraces of the simulator and the monitor (gdb) and the logs are
# kept in the work folder named at the end. Not in ctest because a rare failure would make CI
# red by chance (README, The V2X deployment: the counts measured).
#   tests/integration/paused_monitor.sh BUILD_DIR [RUNS] [PAUSE]
# Uses monitor_from_start's DDS domains (tests/CMakeLists.txt): not beside a ctest run.
set -uo pipefail
bin="$(cd "$1" && pwd)"
runs="${2:-20}"
pause="${3:-1}"
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
domain=$((70 + $$ % 10))
# shellcheck source=services_lib.sh
source "$src/tests/integration/services_lib.sh"
kept="$(mktemp -d)"
final_tick=$(python3 -c 'import sys, yaml; e = yaml.safe_load(open(sys.argv[1]))["episode"]
print(round(e["horizon_s"] / e["step_s"]) - 1)' "$short")

one_run() {  # run number -> "ok", "fail: why" or "hang"
  local dir="$work/run$1"
  mkdir -p "$dir"
  pids=()
  "$svc/emission_monitor/eco-emission-monitor" --config "$src/configs/services/emission_monitor.yaml" \
    --db "$dir/monitor.sqlite" --domain "$domain" --http-port 0 --quiet >"$dir/monitor.log" 2>&1 &
  local monitor=$!; pids+=("$monitor")
  work="$dir" start_spat spat
  work="$dir" start_policy policy
  "$svc/simulator/eco-simulator" --config "$src/configs/services/simulator.yaml" --evaluation "$short" \
    --catalog "$catalog" --scenario a0001-p20 --domain "$domain" --monitors 1 --realtime 100 \
    --out "$dir/run.csv" >"$dir/sim.log" 2>&1 &
  local simulator=$!; pids+=("$simulator")
  # The short episode lasts about 3.3 s at 100x: the pause starts anywhere in its first 3 s.
  sleep "$(printf '0.%02d' $((RANDOM % 100)))"; sleep $((RANDOM % 3))
  kill -STOP "$monitor"; sleep "$pause"; kill -CONT "$monitor"
  local i
  for ((i = 0; i < 1000; i++)); do kill -0 "$simulator" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$simulator" 2>/dev/null; then
    for p in "$simulator" "$monitor"; do gdb -p "$p" -batch -ex "thread apply all bt" >"$dir/bt-$p.txt" 2>&1; done
    cp -r "$dir" "$kept/"
    echo hang
  elif ! wait "$simulator"; then
    cp -r "$dir" "$kept/"; echo "fail: the simulator failed"
  else
    local episode=""
    for ((i = 0; i < 100; i++)); do
      episode=$(python3 - "$dir/monitor.sqlite" 2>/dev/null <<'PY'
import sqlite3, sys
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
print(*db.execute("SELECT status, first_tick, last_tick FROM episodes").fetchone())
PY
)
      [ "${episode%% *}" = finished ] && break
      sleep 0.1
    done
    if [ "$episode" != "finished 0 $final_tick" ]; then
      cp -r "$dir" "$kept/"; echo "fail: the monitor's episode is '$episode'"
    elif grep -q -i "refused" "$dir/monitor.log"; then
      cp -r "$dir" "$kept/"; echo "fail: the monitor refused samples"
    else
      echo ok
    fi
  fi
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; wait "$p" 2>/dev/null; done
}

ok=0
for ((r = 1; r <= runs; r++)); do
  result=$(one_run "$r")
  echo "run $r: $result"
  [ "$result" = ok ] && ok=$((ok + 1))
done
echo "paused monitor: $ok of $runs runs recorded every tick (pause $pause s)"
if [ "$ok" -lt "$runs" ]; then echo "the failed runs' folders: $kept"; exit 1; fi
rmdir "$kept"
