#!/usr/bin/env bash
# Benchmark: the IDM baseline over a whole suite through eco-eval, side by side with plain `sumo`
# simulating the same scenario files with the same options and the same number of processes.
# Prints wall times, vehicle-updates/s and the ratio eco-eval / plain SUMO.
#   tests/bench/eval_baseline_bench.sh BUILD_DIR SUITE.yaml [OUT_DIR]
set -euo pipefail
build="$1"
suite="$2"
out="${3:-$(dirname "$build")/../out/bench}"
jobs="${ECO_JOBS:-$(nproc)}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
config="$root/configs/eval/default.yaml"
name="$(basename "$suite" .yaml)"
mkdir -p "$out"

now() { date +%s.%N; }

t0=$(now)
"$build/services/scenarios/eco-scenarios" generate --suite "$suite" --out "$out/$name" --jobs "$jobs" --quiet
t1=$(now)
catalog="$out/$name/catalog.csv"
scenarios=$(($(wc -l < "$catalog") - 1))

"$build/services/eval/eco-eval" --catalog "$catalog" --method idm --jobs "$jobs" --quiet \
  --out "$out/$name-idm.csv" > "$out/$name-idm.log"
t2=$(now)

# Plain SUMO: each scenario's .sumocfg (the evaluator's fixed options), seed 0, same end time.
end=$(python3 -c "import yaml,sys; e=yaml.safe_load(open('$config'))['episode']; print(e['warmup_s']+e['horizon_s'])" 2>/dev/null || echo 1025)
tail -n +2 "$catalog" | python3 -c "
import csv, sys
cols = open('$catalog').readline().strip().split(',')
i = cols.index('sumocfg_file')
for row in csv.reader(sys.stdin): print('$out/$name/' + row[i])" > "$out/$name-sumocfgs.txt"
t3=$(now)
xargs -P "$jobs" -I{} sumo -c {} --seed 0 --begin 0 --end "$end" --no-step-log true \
  --no-warnings true --duration-log.disable true < "$out/$name-sumocfgs.txt"
t4=$(now)

python3 - "$out/$name-idm.csv" "$t0" "$t1" "$t2" "$t3" "$t4" "$scenarios" "$jobs" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
t0, t1, t2, t3, t4 = map(float, sys.argv[2:7])
n, jobs = int(sys.argv[7]), int(sys.argv[8])
updates = sum(int(r["vehicle_updates"]) for r in rows)
eco, plain = t2 - t1, t4 - t3
print(f"suite: {n} scenarios, {len(rows)} episodes evaluated, {jobs} processes")
print(f"generation (or up-to-date check): {t1 - t0:.1f} s")
print(f"eco-eval idm:  {eco:.1f} s wall, {updates / eco:,.0f} vehicle-updates/s")
print(f"plain sumo:    {plain:.1f} s wall, {updates / plain:,.0f} vehicle-updates/s")
print(f"ratio eco-eval / plain sumo speed: {plain / eco:.2f}")
PY
