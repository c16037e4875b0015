#!/usr/bin/env bash
# deploy/score_candidates.py, the scorer of deploy/select_policy.sh (which the training test
# runs end to end), on hand-made results: the means, standard errors and paired gaps worked out
# by hand, a scenario where a side counted no vehicle left out, a candidate that emits least but
# holds traffic back passed over, the highest throughput chosen where no candidate keeps IDM's
# flow, and results that lack a column or a scenario refused, naming the file.
set -euo pipefail
src="$1"
# shellcheck source=scratch_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/scratch_lib.sh"
score="$src/deploy/score_candidates.py"

# IDM: 100 g and 10 m/s everywhere, 100 to 130 vehicles. a: CO2 -10, -5, 0, -15 % (mean -7.5,
# sd 6.455: SE 3.2275), throughput +10 % in s1 (mean +2.5); b: -8, -4, -2, -10 % (mean -6, SE
# 1.8257; minus a: 2, 1, -2, 5, mean 1.5, SE 1.4434); c counts no vehicle in s4, so it is scored
# on s1-s3 only (0, 0, +30 %: mean 10, SE 10; minus a there: 10, 5, 30, mean 15, SE 7.6376);
# d emits least (-20 % everywhere; minus a: -10, -15, -20, -5, mean -12.5, SE 3.2275) but carries
# 10 % fewer vehicles, so it does not keep IDM's flow; e: +5 % CO2 and 5 % fewer vehicles.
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
write("d", (80, 80, 80, 80), throughput=(90, 99, 108, 117))
write("e", (105, 105, 105, 105), throughput=(95, 104.5, 114, 123.5))
PY
for name in a b c d e; do echo "$name" >"$res/$name.eco"; done
header="candidate,scenarios,co2_change_pct,co2_change_se_pct,speed_change_pct,throughput_change_pct,co2_minus_selected_pct,co2_minus_selected_se_pct,keeps_idm_flow,selected"
python3 "$score" "$res/work" "$res/run" "$res/a.eco" "$res/b.eco" "$res/c.eco" "$res/d.eco" \
  2>"$res/log" || { cat "$res/log" >&2; fail "the scorer exited non-zero"; }
expected="$header
a,4,-7.5000,3.2275,0.0000,2.5000,0.0000,0.0000,1,1
b,4,-6.0000,1.8257,0.0000,0.0000,1.5000,1.4434,1,0
c,3,10.0000,10.0000,0.0000,0.0000,15.0000,7.6376,1,0
d,4,-20.0000,0.0000,0.0000,-10.0000,-12.5000,3.2275,0,0"
[ "$(cat "$res/run/selection.csv")" = "$expected" ] ||
  fail "scores: $(cat "$res/run/selection.csv") expected $expected"
[ "$(cat "$res/run/selected.eco")" = a ] || fail "selected.eco is not candidate a"
if grep -q "no candidate keeps" "$res/log"; then fail "a candidate kept IDM's flow: $(cat "$res/log")"; fi

# Where none keeps IDM's flow, the one that holds the least traffic back wins, and the log says so.
python3 "$score" "$res/work" "$res/run" "$res/d.eco" "$res/e.eco" 2>"$res/log" ||
  { cat "$res/log" >&2; fail "the scorer exited non-zero"; }
expected="$header
d,4,-20.0000,0.0000,0.0000,-10.0000,-25.0000,0.0000,0,0
e,4,5.0000,0.0000,0.0000,-5.0000,0.0000,0.0000,0,1"
[ "$(cat "$res/run/selection.csv")" = "$expected" ] ||
  fail "scores: $(cat "$res/run/selection.csv") expected $expected"
[ "$(cat "$res/run/selected.eco")" = e ] || fail "selected.eco is not candidate e"
grep -q "no candidate keeps IDM's mean speed and throughput" "$res/log" ||
  fail "the log does not say that no candidate kept IDM's flow: $(cat "$res/log")"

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
echo "score_candidates: hand-worked scores; IDM's flow kept; bad results refused"
