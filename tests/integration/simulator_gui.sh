#!/usr/bin/env bash
# eco-simulator --gui: the same episode through sumo-gui (libtraci, on a virtual X display) as in
# process (libsumo), with the nominal policy over loopback DDS: the window opens, the results
# are identical, and a missing display is a clear error. Skipped (77) without sumo-gui or Xvfb.
set -euo pipefail
bin="$1"
src="$(cd "$2" && pwd)"
command -v sumo-gui >/dev/null && command -v Xvfb >/dev/null && command -v xwininfo >/dev/null ||
  { echo "SKIP: needs sumo-gui, Xvfb and xwininfo"; exit 77; }
domain=$((180 + $$ % 20))   # its own range of DDS domains (tests/CMakeLists.txt)
# shellcheck source=services_lib.sh
source "$src/tests/integration/services_lib.sh"
sim="$svc/simulator/eco-simulator"
episode() {  # name extra-args...: one nominal episode of a0001-p20 against fresh SPaT and policy
  local name="$1"; shift
  start_spat "spat-$name"
  start_policy "policy-$name"
  "$sim" --config "$src/configs/services/simulator.yaml" --evaluation "$short" --catalog "$catalog" \
    --scenario a0001-p20 --domain "$domain" --out "$work/$name.csv" --method-label nominal "$@" \
    >"$work/sim-$name.log" 2>&1 || fail "the $name episode failed"
  kill "${pids[@]}" 2>/dev/null || true; wait 2>/dev/null || true; pids=()
}

# Both episodes must see the same inputs to give the same results: an episode whose SPaT came
# late at some tick (a loaded machine; the services tolerate it, tests/integration/
# dds_deployment.sh covers how) is run again, up to 3 times.
fresh() { grep -q "stale SPaT 0," "$work/sim-$1.log"; }

echo "== the episode in process"
for _ in 1 2 3; do
  episode in_process
  fresh in_process && break
  echo "stale SPaT in the episode: again"
done
fresh in_process || fail "the in-process episode saw stale SPaT three times"

echo "== the same episode in sumo-gui"
# A virtual X display of its own: Xvfb picks a free display number and writes it to fd 3.
Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp 3>"$work/display" 2>"$work/xvfb.log" &
xvfb_pid=$!
pids+=("$xvfb_pid")
wait_for "$work/display" "[0-9]" 10 || fail "Xvfb did not start"
export DISPLAY=":$(cat "$work/display")"
for _ in 1 2 3; do
  rm -f "$work/window.txt"
  start_spat spat-gui
  start_policy policy-gui
  "$sim" --config "$src/configs/services/simulator.yaml" --evaluation "$short" --catalog "$catalog" \
    --scenario a0001-p20 --domain "$domain" --out "$work/gui.csv" --method-label nominal --gui \
    >"$work/sim-gui.log" 2>&1 &
  sim_pid=$!
  for _ in $(seq 1 300); do
    # sumo-gui's main window is titled "<network file> - SUMO <version>".
    xwininfo -root -tree 2>/dev/null | grep ' - SUMO [0-9]' >"$work/window.txt" && break
    sleep 0.1
  done
  wait "$sim_pid" || fail "the sumo-gui episode failed"
  # The services of this try stop before the next starts its own; the display stays.
  for pid in "${pids[@]}"; do
    [ "$pid" = "$xvfb_pid" ] && continue
    kill "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  pids=("$xvfb_pid")
  [ -s "$work/window.txt" ] || fail "no sumo-gui window appeared"
  fresh gui && break
  echo "stale SPaT in the episode: again"
done
kill "${pids[@]}" 2>/dev/null || true; wait 2>/dev/null || true; pids=()
fresh gui || fail "the sumo-gui episode saw stale SPaT three times"
echo "window: $(sed 's/^ *//' "$work/window.txt")"
python3 "$src/tests/integration/same_results.py" "$work/in_process.csv" "$work/gui.csv" 1 ||
  fail "sumo-gui and in-process results differ"
pgrep -f "sumo-gui.*$work" >/dev/null && fail "sumo-gui outlived the episode"

echo "== --gui without a display: a clear error"
set +e
env -u DISPLAY "$sim" --config "$src/configs/services/simulator.yaml" --catalog "$catalog" \
  --scenario a0001-p20 --domain "$domain" --evaluation "$short" --gui >"$work/err.log" 2>&1
rc=$?
set -e
[ "$rc" -ne 0 ] || fail "exit 0 without a display"
grep -q "needs an X display" "$work/err.log" || { cat "$work/err.log"; fail "no clear error"; }
echo "PASS"
