#!/usr/bin/env bash
# What the signal costs, and how much of it a method recovers. Runs IDM on the catalog's
# scenarios twice, under the planned signals and under the signal-free reference
# (`episode.signals: approach_green`: the studied approach held green, every other link red), and
# reads any other method's results on the same scenarios. Per penetration it prints each one's
# CO2 per vehicle and travel time, the reference's headroom against IDM, and the share of that
# headroom each method recovers. It also prints how CO2 follows travel time, scenario by
# scenario: the least-squares slope (g per s) and offset of the change in CO2 per vehicle against
# the change in travel time, with R² (the reference against IDM, and each method against IDM).
#
#   deploy/headroom.sh BUILD_DIR CATALOG [FILTER [RESULTS.csv ...]]
#
# FILTER: eco-eval --filter conditions, e.g. split=test ("" for every scenario). RESULTS: eco-eval
# outputs of other methods on those scenarios; an episode without a finished trip is left out,
# and the number compared is printed where it differs. ECO_JOBS: eco-eval workers.
# ECO_HEADROOM_OUT: where the two IDM results are kept (default: a temporary folder, removed).
set -euo pipefail

[ $# -ge 2 ] || { sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
build="$(cd "$1" && pwd)"
catalog="$2"
filter="${3:-}"
shift $(($# < 3 ? $# : 3))
jobs="${ECO_JOBS:-$(nproc)}"
eval_="$build/services/eval/eco-eval"
[ -f "$catalog" ] || { echo "headroom: catalog $catalog does not exist" >&2; exit 2; }
for results in "$@"; do
  [ -f "$results" ] || { echo "headroom: results file $results does not exist" >&2; exit 2; }
done
out="${ECO_HEADROOM_OUT:-}"
if [ -z "$out" ]; then
  out="$(mktemp -d)"
  trap 'rm -rf "$out"' EXIT
fi
mkdir -p "$out"

for signals in planned approach_green; do
  echo "headroom: IDM, signals $signals" >&2
  "$eval_" --catalog "$catalog" --method idm --jobs "$jobs" --quiet ${filter:+--filter "$filter"} \
    --set "episode.signals=$signals" --out "$out/idm-$signals.csv" >/dev/null
done

python3 - "$out/idm-planned.csv" "$out/idm-approach_green.csv" "$@" <<'PY'
import csv, math, statistics, sys

def read(path):
    # Episodes without a counted trip have no per-vehicle means (eco-eval writes nan): left out.
    with open(path, newline="") as f:
        return {(r["scenario_id"], r["seed"]): r for r in csv.DictReader(f)
                if math.isfinite(float(r["co2_g_per_veh"]))}

idm, reference = read(sys.argv[1]), read(sys.argv[2])
methods = [("signal-free reference", reference)]
for path in sys.argv[3:]:
    rows = read(path)
    methods.append((next(iter(rows.values()))["method"] if rows else path, rows))

def fit(keys, rows, column_y="co2_g_per_veh", column_x="travel_time_s"):
    x = [float(rows[k][column_x]) - float(idm[k][column_x]) for k in keys]
    y = [float(rows[k][column_y]) - float(idm[k][column_y]) for k in keys]
    if len(keys) < 3 or statistics.pvariance(x) == 0:
        return None
    line = statistics.linear_regression(x, y)
    return line.slope, line.intercept, statistics.correlation(x, y) ** 2

def mean(keys, rows, column):
    return statistics.fmean(float(rows[k][column]) for k in keys)

for pen in sorted({float(r["penetration"]) for r in idm.values()}):
    keys = sorted(k for k, r in idm.items() if float(r["penetration"]) == pen and k in reference)
    if not keys:
        continue
    base, free = mean(keys, idm, "co2_g_per_veh"), mean(keys, reference, "co2_g_per_veh")
    print(f"penetration {pen:g}: {len(keys)} episodes")
    print(f"  {'IDM':<24} CO2 {base:7.2f} g/veh  travel {mean(keys, idm, 'travel_time_s'):6.1f} s")
    for name, rows in methods:
        common = [k for k in keys if k in rows]
        if not common:
            print(f"  {name:<24} no episode of these scenarios")
            continue
        base_c, free_c = mean(common, idm, "co2_g_per_veh"), mean(common, reference, "co2_g_per_veh")
        co2 = mean(common, rows, "co2_g_per_veh")
        line = fit(common, rows)
        slope = (f"  dCO2 = {line[0]:.3f} g/s x dtravel {line[1]:+.2f} g (R2 {line[2]:.3f})"
                 if line else "")
        print(f"  {name:<24} CO2 {co2:7.2f} g/veh  travel {mean(common, rows, 'travel_time_s'):6.1f} s"
              f"  vs IDM {100 * (co2 / base_c - 1):+6.2f} %  headroom recovered"
              f" {100 * (base_c - co2) / (base_c - free_c):6.2f} %{slope}"
              + (f"  ({len(common)} episodes)" if len(common) != len(keys) else ""))
PY
