#!/usr/bin/env bash
# deploy/select_policy.sh and its scorer. On a training run folder of two shipped policies, over
# the smoke suite's training approaches: the winner is the candidate with the lowest CO2 change,
# copied byte for byte. On hand-made results: the means, standard errors and paired gaps worked
# out by hand, a scenario where a side counted no vehicle left out, and results that lack a
# column or a scenario refused, naming the file.
set -euo pipefail
bin="$1"
src="$2"
# shellcheck source=scratch_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/scratch_lib.sh"
score="$src/deploy/score_candidates.py"

# --- The whole selection, with real episodes (200 s, to keep the test short).
"$bin/services/scenarios/eco-scenarios" generate --suite "$src/configs/scenarios/smoke.yaml" \
  --out "$work/suite" --jobs 2 --quiet >/dev/null
sed -e 's/^  horizon_s: 1000 /  horizon_s: 200 /' \
  -e "s#fleet: ../emissions/fleet.yaml#fleet: $src/configs/emissions/fleet.yaml#" \
  "$src/configs/eval/default.yaml" >"$work/eval.yaml"
grep -q '^  horizon_s: 200 ' "$work/eval.yaml" || fail "the test's eval config kept its horizon"
run="$work/run"
mkdir -p "$run/snapshots"
cp "$src/configs/policies/mrtl-p20/policy.eco" "$run/snapshots/iter-000080.eco"
cp "$src/configs/policies/mrtl-p100/policy.eco" "$run/snapshots/iter-000160.eco"
# The final policy is the last snapshot's iteration (both files are iteration 240): not run twice.
cp "$src/configs/policies/mrtl-p100/policy.eco" "$run/policy.eco"
ECO_JOBS=2 "$src/deploy/select_policy.sh" "$bin" "$run" "$work/suite/catalog.csv" mrtl 1 \
  "$work/eval.yaml" 2>"$work/select.log" || { cat "$work/select.log" >&2; fail "exited non-zero"; }
cat "$work/select.log"
python3 - "$run" <<'PY' || fail "the selection's winner is not its lowest CO2 change"
import csv, filecmp, sys
run = sys.argv[1]
rows = list(csv.DictReader(open(f"{run}/selection.csv")))
assert [r["candidate"] for r in rows] == ["iter-000080", "iter-000160"], rows
assert sum(int(r["selected"]) for r in rows) == 1, rows
best = min(rows, key=lambda r: float(r["co2_change_pct"]))
assert best["selected"] == "1", rows
assert float(best["co2_minus_selected_pct"]) == 0.0, best
assert all(int(r["scenarios"]) > 0 for r in rows), rows
assert filecmp.cmp(f"{run}/selected.eco", f"{run}/snapshots/{best['candidate']}.eco", shallow=False)
PY
[ "$(grep -c 'evaluating' "$work/select.log")" = 2 ] || fail "not two candidates evaluated"

# --- The scorer on results worked out by hand. IDM: 100 g and 10 m/s everywhere, 100 to 130
# vehicles. a: CO2 -10, -5, 0, -15 % (mean -7.5, sd 6.455: SE 3.2275), throughput +10 % in s1
# (mean +2.5); b: -8, -4, -2, -10 % (mean -6, SE 1.8257; minus a: 2, 1, -2, 5, mean 1.5, SE
# 1.4434); c counts no vehicle in s4, so it is scored on s1-s3 only (0, 0, +30 %: mean 10, SE
# 10; minus a there: 10, 5, 30, mean 15, SE 7.6376).
res="$work/scores"
mkdir -p "$res/work" "$res/run"
python3 - "$res/work" <<'PY'
import sys
work = sys.argv[1]
def write(name, co2, counted=(10, 10, 10, 10), throughput=(100, 110, 120, 130)):
    with open(f"{work}/{name}.csv", "w") as f:
        f.write("scenario_id,seed,vehicles_counted,co2_g_per_veh,mean_speed_m_s,throughput_veh\n")
        for i, (c, n, t) in enumerate(zip(co2, counted, throughput)):
            f.write(f"s{i + 1},0,{n},{c},10,{t}\n")
write("idm", (100, 100, 100, 100))
write("a", (90, 95, 100, 85), throughput=(110, 110, 120, 130))
write("b", (92, 96, 98, 90))
write("c", (100, 100, 130, 80), counted=(10, 10, 10, 0))
PY
for name in a b c; do echo "$name" >"$res/$name.eco"; done
python3 "$score" "$res/work" "$res/run" "$res/a.eco" "$res/b.eco" "$res/c.eco" 2>"$res/log" ||
  { cat "$res/log" >&2; fail "the scorer exited non-zero"; }
expected="candidate,scenarios,co2_change_pct,co2_change_se_pct,speed_change_pct,throughput_change_pct,co2_minus_selected_pct,co2_minus_selected_se_pct,selected
a,4,-7.5000,3.2275,0.0000,2.5000,0.0000,0.0000,1
b,4,-6.0000,1.8257,0.0000,0.0000,1.5000,1.4434,0
c,3,10.0000,10.0000,0.0000,0.0000,15.0000,7.6376,0"
[ "$(cat "$res/run/selection.csv")" = "$expected" ] ||
  fail "scores: $(cat "$res/run/selection.csv") expected $expected"
[ "$(cat "$res/run/selected.eco")" = a ] || fail "selected.eco is not candidate a"

# Results that are not of the same scenarios, or lack a column, are refused, naming the file.
sed -i '$d' "$res/work/b.csv"
if python3 "$score" "$res/work" "$res/run" "$res/a.eco" "$res/b.eco" 2>"$res/log"; then
  fail "results missing a scenario were scored"
fi
grep -q "b.csv: not the scenarios of .*idm.csv (0 extra, 1 missing)" "$res/log" ||
  fail "unclear refusal: $(cat "$res/log")"
cut -d, -f1-5 "$res/work/a.csv" >"$res/work/b.csv"
if python3 "$score" "$res/work" "$res/run" "$res/b.eco" 2>"$res/log"; then
  fail "results without throughput were scored"
fi
grep -q "b.csv: no column throughput_veh" "$res/log" || fail "unclear refusal: $(cat "$res/log")"
echo "select_policy: the lowest CO2 change selected; hand-worked scores; bad results refused"
