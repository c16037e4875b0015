#!/usr/bin/env bash
# The trainer and its rollout workers as real processes over loopback DDS:
#   1. a run completes and writes its policy, log, checkpoints and snapshots, and
#      deploy/select_policy.sh picks one of the snapshots;
#   2. a run whose trainer is killed -9 after a checkpoint and then resumed ends with exactly the
#      policy of the uninterrupted run (same seed);
#   3. a rollout worker killed -9 mid-run is replaced, its task reassigned, and training still
#      ends with the same policy (batches do not depend on which worker ran what);
#   4. bad input (a malformed config, a catalog without training scenarios) is refused;
#   5. a run fine-tuning the policy of case 1 (`initial_policy:`), stopped and resumed after that
#      file is gone, ends with the policy of the same run uninterrupted.
set -euo pipefail
build="$1"
src="$2"
trainer="$build/services/trainer/eco-trainer"
work="$(mktemp -d)"
# shellcheck source=sanitizer_reports.sh
source "$src/tests/integration/sanitizer_reports.sh"
cleanup() {
  local status=$?
  pkill -9 -f "eco-rollout-worker --config $work" 2>/dev/null || true
  sanitizer_reports "$work" || status=1
  [ -n "${KEEP:-}" ] || rm -rf "$work"
  exit "$status"
}
trap cleanup EXIT
domain=$((200 + $$ % 16))   # its own range of DDS domains (tests/CMakeLists.txt)
fail() { echo "FAIL: $*" >&2; exit 1; }

"$build/services/scenarios/eco-scenarios" generate --suite "$src/tests/integration/data/tiny.yaml" \
  --out "$work/suite" --jobs 2 --quiet >/dev/null
cp "$src/tests/integration/data/training-tiny.yaml" "$work/tiny.yaml"
sed -i "s|\.\./\.\./\.\./|$src/|" "$work/tiny.yaml"
# Enough iterations that the run in case 2 is still going when a checkpoint from the second on is
# seen: a tiny iteration takes only a tenth of a second on a fast machine.
iterations=10
sed -i "s/^iterations: 3/iterations: $iterations/" "$work/tiny.yaml"
echo "snapshot_every: 5" >> "$work/tiny.yaml"
# `exec` so that `run ... &` leaves $! the trainer itself, not a subshell around it.
run() { exec "$trainer" --config "$work/tiny.yaml" --catalog "$work/suite/catalog.csv" --domain "$domain" "$@"; }
run_with() { exec "$trainer" --catalog "$work/suite/catalog.csv" --domain "$domain" "$@"; }

echo "== 1. uninterrupted run"
(run --out "$work/a") > "$work/a.log" 2>&1 || { cat "$work/a.log"; fail "training run failed"; }
cat "$work/a.log"
[ -s "$work/a/policy.eco" ] || fail "no policy file"
[ "$(grep -c '^iter ' "$work/a.log")" -eq "$iterations" ] || fail "expected $iterations progress lines"
[ "$(wc -l < "$work/a/training_log.csv")" -eq $((iterations + 1)) ] ||
  fail "expected a header and $iterations CSV rows"
[ "$(cat "$work/a/checkpoints/latest")" = "$(printf 'iter-%06d' "$iterations")" ] ||
  fail "latest checkpoint is not $iterations"

[ "$(cd "$work/a/snapshots" && echo *)" = "iter-000005.eco iter-000010.eco" ] ||
  fail "expected the snapshots of iterations 5 and 10"
short="$src/tests/integration/data/short.yaml"

echo "== 1a. the shipped policy chosen among the snapshots on training approaches"
ECO_JOBS=2 "$src/deploy/select_policy.sh" "$build" "$work/a" "$work/suite/catalog.csv" mrtl 0.2 \
  "$short" 2> "$work/select.log" || { cat "$work/select.log"; fail "select_policy failed"; }
cat "$work/select.log"
# Iteration 10 is both the last snapshot and the final policy: evaluated once.
[ "$(cut -d, -f1 "$work/a/selection.csv" | tr '\n' ' ')" = "candidate iter-000005 iter-000010 " ] ||
  { cat "$work/a/selection.csv"; fail "expected one row per snapshot"; }
[ "$(grep -c ',1$' "$work/a/selection.csv")" -eq 1 ] || fail "not exactly one candidate selected"
chosen="$(grep ',1$' "$work/a/selection.csv" | cut -d, -f1)"
# The lowest CO2 among those that keep IDM's flow (column 9), else the highest throughput.
if grep -q ',1,[01]$' "$work/a/selection.csv"; then
  expected="$(grep ',1,[01]$' "$work/a/selection.csv" | sort -t, -k3,3g | head -1 | cut -d, -f1)"
else
  expected="$(tail -n +2 "$work/a/selection.csv" | sort -t, -k6,6gr | head -1 | cut -d, -f1)"
fi
[ "$chosen" = "$expected" ] || { cat "$work/a/selection.csv"; fail "$chosen selected, not $expected"; }
cmp "$work/a/selected.eco" "$work/a/snapshots/$chosen.eco" || fail "selected.eco is not $chosen"
if "$src/deploy/select_policy.sh" "$build" "$work/a" "$work/suite/catalog.csv" mrtl 0.5 "$short" \
  2> "$work/select-bad.log"; then
  fail "a penetration without training scenarios was accepted"
fi
grep -q "no training scenario at penetration 0.5" "$work/select-bad.log" || { cat "$work/select-bad.log"; fail "unclear error"; }

echo "== 1b. the trained policy drives the same in process and through eco-policy over DDS"
for t in inprocess dds; do
  "$build/services/eval/eco-eval" --catalog "$work/suite/catalog.csv" --method mrtl \
    --policy "$work/a/policy.eco" --config "$short" --filter scenario_id=a0001-p20 \
    --transport "$t" --out "$work/eval-$t.csv" --quiet > /dev/null
done
python3 - "$work/eval-inprocess.csv" "$work/eval-dds.csv" <<'PY' || fail "MRTL in process and over DDS differ"
import csv, sys
a, b = (next(csv.DictReader(open(f))) for f in sys.argv[1:3])
assert a["method"] == "mrtl" and int(a["vehicles_counted"]) > 0, a
for k in ("trajectory_digest", "vehicles_counted", "throughput_veh"):
    assert a[k] == b[k], (k, a[k], b[k])
assert abs(float(a["co2_g_per_veh"]) - float(b["co2_g_per_veh"])) <= 1e-9 * float(a["co2_g_per_veh"])
PY
if "$build/services/eval/eco-eval" --catalog "$work/suite/catalog.csv" --method mtl \
  --policy "$work/a/policy.eco" --config "$short" --out "$work/x.csv" --quiet > "$work/x.log" 2>&1; then
  fail "an MRTL policy file was accepted for --method mtl"
fi
grep -q 'holds a mrtl policy' "$work/x.log" || { cat "$work/x.log"; fail "unclear refusal"; }

echo "== 2. trainer killed -9 after its second checkpoint or later, then resumed"
run --out "$work/b" > "$work/b1.log" 2>&1 &
pid=$!
# Any checkpoint from the second on: a poll may step over one.
checkpoint=0
for _ in $(seq 1 1500); do
  latest="$(cat "$work/b/checkpoints/latest" 2>/dev/null || true)"
  [[ "$latest" =~ ^iter-([0-9]+)$ ]] && checkpoint=$((10#${BASH_REMATCH[1]}))
  [ "$checkpoint" -ge 2 ] && break
  sleep 0.02
done
[ "$checkpoint" -ge 2 ] || { cat "$work/b1.log"; fail "no second checkpoint within 30 s"; }
kill -9 "$pid" 2>/dev/null || fail "the run finished before it could be killed"
wait "$pid" 2>/dev/null || true
[ -f "$work/b/policy.eco" ] && fail "the killed run finished before it was killed"
grep -q "^iter    0/$iterations" "$work/b1.log" || fail "the killed run did not train"
(run --out "$work/b" --resume) > "$work/b2.log" 2>&1 || { cat "$work/b2.log"; fail "resume failed"; }
cat "$work/b2.log"
grep -q 'resumed tiny from' "$work/b2.log" || fail "did not resume from the checkpoint"
grep -q "^iter    0/$iterations" "$work/b2.log" && fail "the resumed run repeated iteration 0"
cmp "$work/a/policy.eco" "$work/b/policy.eco" || fail "resumed policy differs from the uninterrupted one"
[ "$(wc -l < "$work/b/training_log.csv")" -eq $((iterations + 1)) ] ||
  fail "resumed CSV does not read as one run"

echo "== 3. a rollout worker killed -9 mid-run"
run --out "$work/c" > "$work/c.log" 2>&1 &
pid=$!
# The first local worker, killed as soon as it exists: the tiny run lasts a second or two, so
# waiting for it to join as well could find it already gone on a loaded machine.
victim=""
for _ in $(seq 1 600); do
  victim="$(pgrep -f "worker-id tiny-local-0" | head -n 1 || true)"
  [ -n "$victim" ] && break
  sleep 0.02
done
[ -n "$victim" ] || fail "no local worker to kill"
kill -9 "$victim"
wait "$pid" || { cat "$work/c.log"; fail "training did not survive a worker's death"; }
cat "$work/c.log"
grep -q 'local worker tiny-local-0 exited (signal 9); starting a replacement' "$work/c.log" ||
  fail "the worker's death was not reported"
cmp "$work/a/policy.eco" "$work/c/policy.eco" || fail "a worker's death changed the result"

echo "== 4. bad input"
printf 'run_id: x\nmethod: ppo\n' > "$work/bad.yaml"
if (run_with --config "$work/bad.yaml" --out "$work/d") > "$work/d.log" 2>&1; then fail "bad config accepted"; fi
grep -q "key 'method'" "$work/d.log" || { cat "$work/d.log"; fail "the error does not name the key"; }
sed 's/^penetration: 0.2/penetration: 1.0/' "$work/tiny.yaml" > "$work/p100.yaml"
if (run_with --config "$work/p100.yaml" --out "$work/e") > "$work/e.log" 2>&1; then fail "empty training split accepted"; fi
grep -q 'no training scenario at penetration 1' "$work/e.log" || { cat "$work/e.log"; fail "unclear error"; }
echo "== 5. fine-tuning case 1's policy, stopped, resumed without the file it started from"
cp "$work/a/policy.eco" "$work/start.eco"
sed -e 's/^run_id: tiny$/run_id: tiny-ft/' -e "s/^iterations: $iterations$/iterations: 4/" \
  "$work/tiny.yaml" > "$work/ft.yaml"
echo "initial_policy: start.eco" >> "$work/ft.yaml"   # beside the config
(run_with --config "$work/ft.yaml" --out "$work/f") > "$work/f.log" 2>&1 || { cat "$work/f.log"; fail "fine-tuning failed"; }
grep -q "starting from $work/start.eco" "$work/f.log" || { cat "$work/f.log"; fail "did not start from start.eco"; }
# Iteration 0 (critic only) explores with the starting policy's noise: case 1's learned log-std,
# not the config's initial one that case 1 began with.
entropy_at_0() { sed -n 2p "$1/training_log.csv" | cut -d, -f10; }
[ "$(entropy_at_0 "$work/f")" != "$(entropy_at_0 "$work/a")" ] ||
  fail "iteration 0 of the fine-tuning run explored as fresh networks do"
(run_with --config "$work/ft.yaml" --out "$work/g" --stop-after 2) > "$work/g1.log" 2>&1 || { cat "$work/g1.log"; fail "the first part failed"; }
rm "$work/start.eco"
(run_with --config "$work/ft.yaml" --out "$work/g" --resume) > "$work/g2.log" 2>&1 || { cat "$work/g2.log"; fail "resume without the initial policy failed"; }
cmp "$work/f/policy.eco" "$work/g/policy.eco" || fail "the resumed fine-tuning differs from the uninterrupted one"
echo "training: all checks passed"
