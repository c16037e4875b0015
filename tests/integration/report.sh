#!/usr/bin/env bash
# eco-report end to end on a tiny synthetic results folder: the tables hold the numbers worked
# out by hand, a method without results is reported as not evaluated, the figures are non-empty
# PNG files, and a results file with missing columns is refused.
set -euo pipefail
bin="$1"
# shellcheck source=scratch_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/scratch_lib.sh"
report="$bin/services/report/eco-report"
res="$work/results"
mkdir -p "$res/noise"

# Twelve scenarios (six approaches at 20 % and 100 %). IDM: CO2 100 g, speed 10 m/s, throughput
# 1000 veh/h everywhere; nominal: CO2 90 at 20 % and 120 at 100 %, speed and throughput as IDM's.
python3 - "$res" <<'PY'
import os, sys
res = sys.argv[1]
head = ("scenario_id,approach_id,method,penetration,seed,split,lane_length_m,inflow_veh_h,"
        "speed_limit_m_s,lanes,green_s,red_s,left_turn,phase_count,co2_g_per_veh,"
        "sumo_co2_g_per_veh,mean_speed_m_s,travel_time_s,stopped_time_s,stops_per_veh,"
        "throughput_veh,throughput_veh_h,vehicles_counted,collisions,emergency_brakes,"
        "av_emergency_brakes,red_light_violations,limited_commands,steps,vehicle_updates,"
        "trajectory_digest,wall_s\n")
turns = ["none", "protected", "unprotected"]
# Safety counts per episode: collisions, emergency brakes, of them by AVs, red-light violations,
# limited commands.
def rows(method, co2, approaches=range(1, 7), safety="0,0,0,0,0"):
    out = head
    for a in approaches:
        for pen in (0.2, 1):
            c = co2(pen)
            split = "test" if a <= 2 else "train"
            out += (f"a{a:04d}-p{int(pen*100)},a{a:04d},{method},{pen},0,{split},{50 + 40 * a},"
                    f"{700 + 10 * a},{10 + a % 4},{1 + a % 3},{25 + a % 5},{26 + a % 4},"
                    f"{turns[a % 3]},1,{c},{2 * c},10,60,10,1,250,1000,200,{safety},2000,100000,"
                    f"0123456789abcdef,0.5\n")
    return out
open(f"{res}/paper-idm.csv", "w").write(rows("idm", lambda p: 100))
open(f"{res}/paper-nominal.csv", "w").write(rows("nominal", lambda p: 90 if p < 0.5 else 120,
                                                 safety="1,3,2,0,5"))
open(f"{res}/noise/nominal-none-0.csv", "w").write(rows("nominal", lambda p: 90, range(1, 3)))
open(f"{res}/noise/nominal-sigma2-0.5.csv", "w").write(rows("nominal", lambda p: 95, range(1, 3)))
os.makedirs(f"{res}/noisy")
open(f"{res}/noisy/paper-nominal-sigma2-1.0.csv", "w").write(rows("nominal", lambda p: 90,
                                                                  safety="0,1,0,0,7"))
PY
printf 'stage,wall_s\nevaluate idm on paper,12.5\n' > "$res/stages.csv"

plots=()
if /usr/bin/python3 -c "import matplotlib, sklearn" 2>/dev/null; then
  echo "plots: matplotlib and scikit-learn found"
else
  echo "SKIP plot checks: /usr/bin/python3 cannot import matplotlib and sklearn (install" \
       "python3-matplotlib python3-sklearn)"
  plots=(--no-plots)
fi

readme="$work/README.md"
printf '# x\n\n<!-- results:begin (written by eco-report) -->\nold\n<!-- results:end -->\ntail\n' > "$readme"
"$report" --results "$res" --out "$work/out" --readme "$readme" --resamples 200 "${plots[@]}" \
  2> "$work/log" || { cat "$work/log"; fail "eco-report failed"; }
grep -q "eco-report: tables" "$work/log" || fail "no progress output"

md="$work/out/table1.md"
grep -q "| Nominal policy | -10.00 % (pooled -10.00 %) | +0.00 % (pooled +0.00 %) | +0.00 % (pooled +0.00 %) | +20.00 % (pooled +20.00 %) |" "$md" \
  || { cat "$md"; fail "nominal row"; }
grep -q "| Nominal policy (paper) | +13.13 % |" "$md" || fail "paper row"
grep -q "MRTL: not evaluated — no results file" "$md" || fail "missing MRTL not reported"
grep -q "^all,neuralmoves,mrtl,0.2,co2,not_evaluated" "$work/out/table1.csv" || fail "csv status"
grep -q "^test,neuralmoves,nominal,0.2,co2,ok,2,-10," "$work/out/table1.csv" || fail "test split"
grep -q "^all,hbefa,nominal,1,co2,ok,6,20," "$work/out/table1.csv" || fail "hbefa table"
# These results predate the approach-only CO2: its tables are there, with no scenario in them.
grep -q "^all,neuralmoves-approach,nominal,0.2,co2,ok,0," "$work/out/table1.csv" ||
  fail "approach-only table"
grep -q "### IntersectionZoo's accounting" "$work/out/README.md" || fail "approach-only section"
grep -q "^sigma2,0.5,nominal,4,95,100,-5," "$work/out/noise-control.csv" || fail "noise csv"
grep -q "evaluate idm on paper | 12 s" "$work/out/README.md" || fail "cost table"
grep -q "| IDM | 20 % | 6 | 0 | 0 | 0 | 0 | 0 | 0 |" "$work/out/README.md" || fail "IDM safety row"
grep -q "| Nominal policy | 100 % | 6 | 6 | 6 | 18 | 12 | 0 | 30 |" "$work/out/README.md" ||
  fail "nominal safety row"
grep -q "^paper,Nominal policy,0.2,6,6,6,18,12,0,30$" "$work/out/safety.csv" || fail "safety csv"
grep -q "| Nominal policy | 100 % | 6 | 0 | 0 | 6 | 0 | 0 | 42 |" "$work/out/README.md" ||
  fail "nominal safety row under control noise"
grep -q "^paper:sigma2=1.0,Nominal policy,1,6,0,0,6,0,0,42$" "$work/out/safety.csv" ||
  fail "safety csv under control noise"
grep -q "Out-of-range set" "$work/out/README.md" || fail "report sections"
# Without MRTL's results the residual's section says so, and its CSV holds the header alone.
grep -q "Needs both MRTL's and the nominal controller's results" "$work/out/README.md" ||
  fail "residual section without MRTL"
[ "$(wc -l < "$work/out/residual.csv")" -eq 1 ] || fail "residual csv without MRTL"
grep -q "](out/figure3-profiles.png)" "$readme" || fail "README links"
grep -q "^tail$" "$readme" && ! grep -q "^old$" "$readme" || fail "README splice"

if [ "${#plots[@]}" -eq 0 ]; then
  for f in figure3-profiles figure4-noise figure4-spat; do
    [ -s "$work/out/$f.png" ] || fail "$f.png missing or empty"
    [ "$(head -c 8 "$work/out/$f.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] \
      || fail "$f.png is not a PNG"
  done
fi

# Refusals: a file of noisy/ named for no method and level, a file with a missing column, and one covering other scenarios than IDM's.
touch "$res/noisy/paper-nominal.csv"
if "$report" --results "$res" --out "$work/out2" --no-plots 2> "$work/err"; then fail "misnamed file accepted"; fi
grep -q "paper-nominal.csv: a file of noisy/ is named paper-METHOD-sigma2-LEVEL.csv" "$work/err" \
  || { cat "$work/err"; fail "misnamed file message"; }
rm "$res/noisy/paper-nominal.csv"
cut -d, -f1-21,23- "$res/paper-nominal.csv" > "$work/cut.csv" && mv "$work/cut.csv" "$res/paper-nominal.csv"
if "$report" --results "$res" --out "$work/out2" --no-plots 2> "$work/err"; then fail "missing column accepted"; fi
grep -q "paper-nominal.csv: not an eco-eval results file: missing column(s) throughput_veh_h" "$work/err" \
  || { cat "$work/err"; fail "missing column message"; }
head -n -1 "$res/paper-idm.csv" > "$res/paper-nominal.csv"
sed -i 's/,idm,/,nominal,/' "$res/paper-nominal.csv"
if "$report" --results "$res" --out "$work/out2" --no-plots 2> "$work/err"; then fail "mismatch accepted"; fi
grep -q "cover different scenarios: 1 only in the second (a0006-p100)" "$work/err" \
  || { cat "$work/err"; fail "mismatch message"; }
echo "report: ok"
