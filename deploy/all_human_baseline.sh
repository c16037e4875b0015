#!/usr/bin/env bash
# Methods against the all-human baseline: each approach's IDM run at penetration 0 (every vehicle
# a human driver) as the reference for its scenarios at every other penetration. Where a suite
# gives the AVs a SUMO type of their own (`av_driver:`), IDM at 20 % or 100 % drives that type
# and is no longer the human-like baseline; this one is. Runs IDM on the catalog's penetration-0
# scenarios and reads the results of the methods to compare (IDM at other penetrations among
# them, if wanted). Per penetration and method it prints the change in CO2 per vehicle, mean
# speed and throughput against the approach's all-human run: the mean over scenarios, and pooled
# (totals over vehicles, which weighs busy scenarios more).
#
#   deploy/all_human_baseline.sh BUILD_DIR CATALOG FILTER RESULTS.csv [RESULTS.csv ...]
#
# CATALOG: a suite with penetration 0 among its penetrations (configs/scenarios/
# paper-peer-drivers.yaml). FILTER: eco-eval --filter conditions for the baseline, e.g.
# split=test ("" for every approach). An episode without a finished trip is left out, and so is
# a scenario whose approach has no baseline run. ECO_JOBS: eco-eval workers. ECO_BASELINE_OUT:
# where the baseline's results are kept (default: a temporary folder, removed).
set -euo pipefail

[ $# -ge 4 ] || { sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
build="$(cd "$1" && pwd)"
catalog="$2"
filter="$3"
shift 3
jobs="${ECO_JOBS:-$(nproc)}"
eval_="$build/services/eval/eco-eval"
[ -f "$catalog" ] || { echo "all_human_baseline: catalog $catalog does not exist" >&2; exit 2; }
for results in "$@"; do
  [ -f "$results" ] ||
    { echo "all_human_baseline: results file $results does not exist" >&2; exit 2; }
done
out="${ECO_BASELINE_OUT:-}"
if [ -z "$out" ]; then
  out="$(mktemp -d)"
  trap 'rm -rf "$out"' EXIT
fi
mkdir -p "$out"

echo "all_human_baseline: IDM at penetration 0" >&2
"$eval_" --catalog "$catalog" --method idm --jobs "$jobs" --quiet \
  --filter "${filter:+$filter,}penetration=0" --out "$out/all-human.csv" >/dev/null

python3 - "$out/all-human.csv" "$@" <<'PY'
import csv, math, statistics, sys

def read(path):
    # Episodes without a counted trip have no per-vehicle means (eco-eval writes nan): left out.
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if math.isfinite(float(r["co2_g_per_veh"]))]

baseline = {(r["approach_id"], r["seed"]): r for r in read(sys.argv[1])}
if not baseline:
    sys.exit("all_human_baseline: no baseline episode with a finished trip "
             "(does the catalog hold penetration 0?)")

def pooled(rows, column):
    # CO2 and speed per vehicle weighted by the vehicles counted; throughput summed.
    if column == "throughput_veh":
        return sum(float(r[column]) for r in rows)
    n = sum(int(r["vehicles_counted"]) for r in rows)
    return sum(float(r[column]) * int(r["vehicles_counted"]) for r in rows) / n

columns = [("CO2", "co2_g_per_veh"), ("speed", "mean_speed_m_s"), ("throughput", "throughput_veh")]
print(f"against the all-human baseline ({len(baseline)} episodes): "
      "mean over scenarios (pooled)")
print(f"{'method':10s} {'AVs':>5s} {'scenarios':>9s} " +
      " ".join(f"{name:>22s}" for name, _ in columns))
for path in sys.argv[2:]:
    rows = read(path)
    for penetration in sorted({r["penetration"] for r in rows}, key=float):
        paired = [(r, baseline[(r["approach_id"], r["seed"])]) for r in rows
                  if r["penetration"] == penetration and (r["approach_id"], r["seed"]) in baseline]
        if not paired:
            continue
        cells = []
        for _, column in columns:
            changes = [100 * (float(r[column]) / float(b[column]) - 1) for r, b in paired
                       if float(b[column]) > 0]
            mean = statistics.fmean(changes) if changes else float("nan")
            whole = 100 * (pooled([r for r, _ in paired], column) /
                           pooled([b for _, b in paired], column) - 1)
            cells.append(f"{mean:+8.2f} % ({whole:+7.2f} %)")
        print(f"{paired[0][0]['method']:10s} {float(penetration):5.0%} {len(paired):9d} " +
              " ".join(f"{c:>22s}" for c in cells))
PY
