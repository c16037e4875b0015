#!/usr/bin/env bash
# Chaos: one paced episode of the deployment (simulator, SPaT, nominal policy, emission monitor
# with its dashboard) during which the monitor, then the policy, then the SPaT service are
# killed with SIGKILL and restarted. Checks that the episode completes; that the AVs fell back
# while their policy was gone and drove without a glide on stale timing while SPaT was gone,
# with no more collisions than the undisturbed in-process run; that every trip the monitor had
# recorded before its death is still there, unchanged, and the restarted monitor goes on
# recording; and that each fault shows in the logs of the services that depend on the dead one.
# (The trainer and a rollout worker are killed and resumed in training.sh, cases 2 and 3.)
set -euo pipefail
bin="$1"
src="$(cd "$2" && pwd)"
domain=$((45 + $$ % 25))   # its own range of DDS domains (tests/CMakeLists.txt)
# shellcheck source=services_lib.sh
source "$src/tests/integration/services_lib.sh"
db="$work/monitor.sqlite"

start_monitor() {  # log; the monitor's pid in last_pid
  "$svc/emission_monitor/eco-emission-monitor" --config "$src/configs/services/emission_monitor.yaml" \
    --db "$db" --domain "$domain" --http-port 0 --quiet >>"$work/$1.log" 2>&1 &
  pids+=($!); last_pid=$!
}
trips() {  # -> one line per recorded trip: vehicle, arrival, CO2, partial
  { python3 - "$db" <<'PY'
import sqlite3, sys
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
for row in db.execute("SELECT vehicle_id, arrival_s, co2_g, partial FROM trips ORDER BY vehicle_id"):
    print(*row)
PY
  } | LC_ALL=C sort
}

"$svc/eval/eco-eval" --catalog "$catalog" --method nominal --config "$short" --filter "scenario_id=a0001-p20" \
  --out "$work/undisturbed.csv" --quiet >/dev/null
baseline_collisions=$(column "$work/undisturbed.csv" collisions)

start_monitor monitor; monitor_pid=$last_pid
start_spat spat; spat_pid=$last_pid
start_policy policy; policy_pid=$last_pid
"$svc/simulator/eco-simulator" --config "$src/configs/services/simulator.yaml" --evaluation "$short" \
  --catalog "$catalog" --scenario a0001-p20 --domain "$domain" --out "$work/chaos.csv" \
  --method-label nominal --realtime 4 >"$work/sim.log" 2>&1 &   # 325 simulated s in about 80 s
sim_pid=$!
# Its first usable SPaT: "received", or "is back" where tick 0 came before SPaT was discovered.
wait_for "$work/policy.log" "SPaT of intersection .* \\(received\\|is back\\)" 20 ||
  fail "the policy never received SPaT"
wait_for "$work/sim.log" "the policy service is up" 30 || fail "the simulator never saw the policy alive"
sleep 3   # well into the episode

# The monitor first: restarted early, it has the rest of the episode to go on recording trips.
echo "== the emission monitor killed"
for _ in $(seq 300); do   # until the monitor has recorded some trips, or the check proves little
  trips >"$work/before.txt"
  [ "$(wc -l <"$work/before.txt")" -ge 5 ] && break
  sleep 0.1
done
[ "$(wc -l <"$work/before.txt")" -ge 5 ] ||
  fail "the monitor had recorded under 5 trips before its death: the check proves little"
kill -9 "$monitor_pid"
sleep 1
start_monitor monitor-b

echo "== the policy killed"
# A late first command may have made the simulator fall back and resume already: only what it
# logs from now on counts.
mark=$(lines_of "$work/sim.log")
kill -9 "$policy_pid"
wait_for "$work/sim.log" "falling back to idm" 30 "$mark" || fail "the simulator did not fall back"
start_policy policy-b
wait_for "$work/sim.log" "commands resumed" 30 "$mark" || fail "commands did not resume after the restart"
wait_for "$work/sim.log" "lost the policy service" 30 "$mark" || fail "the simulator did not log the lost policy"

echo "== the SPaT service killed"
wait_for "$work/policy-b.log" "the SPaT service is up" 30 || fail "the restarted policy never saw the SPaT service"
kill -9 "$spat_pid"
wait_for "$work/policy-b.log" "lost the SPaT service" 30 || fail "the policy did not notice the lost SPaT service"
# Stale once an AV needs it (at 20 % a minute of simulated time may pass without one).
wait_for "$work/policy-b.log" "SPaT of intersection .* is stale .*drive without it" 25 ||
  fail "the policy did not stop acting on the dead service's SPaT"
# The simulator sees its SPaT reader's participant expire on its own schedule: a replacement
# started before that could take the dead one's place between two of its ticks, unseen.
wait_for "$work/sim.log" "lost the SPaT service" 30 || fail "the simulator did not log the lost SPaT service"
start_spat spat-b
wait_for "$work/policy-b.log" "SPaT of intersection .* is back" 25 || fail "SPaT did not come back"

wait "$sim_pid" || fail "the simulator did not finish the episode"
kill -TERM "${pids[@]}" 2>/dev/null || true; wait 2>/dev/null || true; pids=()
trips >"$work/after.txt"

missed=$(column "$work/chaos.csv" commands_missed)
collisions=$(column "$work/chaos.csv" collisions)
[ "$missed" -gt 0 ] || fail "no command was missed while the policy was dead"
[ "$collisions" -le "$baseline_collisions" ] ||
  fail "$collisions collisions, the undisturbed run had $baseline_collisions"
grep -q "lost the SPaT service" "$work/sim.log" || fail "the simulator did not log the lost SPaT service"
without=$(grep "eco-policy: sent" "$work/policy-b.log" | sed 's/.* \([0-9]*\) without SPaT.*/\1/')
[ "${without:-0}" -gt 0 ] || fail "no command was computed without SPaT while it was gone"
lost=$(LC_ALL=C comm -23 "$work/before.txt" "$work/after.txt" | wc -l)
[ "$lost" -eq 0 ] || fail "$lost trips recorded before the monitor's death are gone or changed"
grep -q "(run 2)" "$work/monitor-b.log" || fail "the restarted monitor did not open its run"
new=$(( $(wc -l <"$work/after.txt") - $(wc -l <"$work/before.txt") ))
[ "$new" -gt 0 ] || fail "the restarted monitor recorded no trip"
echo "episode completed: $(column "$work/chaos.csv" commands_applied) commands applied, $missed fell back," \
  "$without decided without SPaT, $collisions collisions (undisturbed: $baseline_collisions);" \
  "$(wc -l <"$work/before.txt") trips kept across the monitor's death, $new recorded after it"
echo "chaos: all checks passed"
