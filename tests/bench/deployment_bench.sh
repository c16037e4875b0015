#!/usr/bin/env bash
# Steps per second of the DDS deployment against the in-process evaluation on the same scenarios
# (the nominal controller, full default episodes), then the control-loop latency benchmark.
#   [ECO_BENCH_ROUNDS=N] tests/bench/deployment_bench.sh BUILD_DIR [CATALOG] [FILTER]
set -euo pipefail
build="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
catalog="${2:-}"
if [ -z "$catalog" ]; then
  "$build/services/scenarios/eco-scenarios" generate --suite "$root/configs/scenarios/smoke.yaml" --out "$work/smoke" --quiet >/dev/null
  catalog="$work/smoke/catalog.csv"
fi
filter="${3:-approach_id<=a0003}"
# The two halves of a run alternate, ECO_BENCH_ROUNDS times (default 2): this machine's speed
# drifts within minutes, and alternating keeps a drift from landing on one side only.
rounds="${ECO_BENCH_ROUNDS:-2}"
for ((r = 1; r <= rounds; r++)); do
  for transport in inprocess dds; do
    "$build/services/eval/eco-eval" --catalog "$catalog" --method nominal --filter "$filter" \
      --transport "$transport" --jobs 1 --quiet --out "$work/$transport-$r.csv" >/dev/null
  done
done
python3 - "$work" "$rounds" <<'PY'
import csv, statistics, sys
work, rounds = sys.argv[1], int(sys.argv[2])
def load(transport, r):
    return {x["scenario_id"]: x for x in csv.DictReader(open(f"{work}/{transport}-{r}.csv"))}
runs = [(load("inprocess", r), load("dds", r)) for r in range(1, rounds + 1)]
print(f"{'scenario':12} {'in-process steps/s':>19} {'dds steps/s':>12} {'ratio':>6}")
wall = {"inprocess": 0.0, "dds": 0.0}
steps = 0
ratios = []
for sid in runs[0][0]:
    w = {"inprocess": 0.0, "dds": 0.0}
    n = 0
    for a, b in runs:
        w["inprocess"] += float(a[sid]["wall_s"]); w["dds"] += float(b[sid]["wall_s"])
        n += int(a[sid]["steps"])
    for k in w: wall[k] += w[k]
    steps += n
    ratios.append(w['inprocess'] / w['dds'])
    print(f"{sid:12} {n / w['inprocess']:19.0f} {n / w['dds']:12.0f} {ratios[-1]:6.2f}")
for r, (a, b) in enumerate(runs, 1):
    wa = sum(float(x["wall_s"]) for x in a.values()); wb = sum(float(x["wall_s"]) for x in b.values())
    print(f"{'round ' + str(r):12} {'':19} {'':12} {wa / wb:6.2f}")
print(f"{'all':12} {steps / wall['inprocess']:19.0f} {steps / wall['dds']:12.0f} {wall['inprocess'] / wall['dds']:6.2f}")
# "all" weighs the scenarios by their wall time; per scenario, the quick ones (few vehicles,
# where a tick's two loopback hops outlast the step itself) count as much as the busy ones.
ratios = sorted(ratios)
print(f"per scenario: median {statistics.median(ratios):.2f}, range {ratios[0]:.2f}-{ratios[-1]:.2f}, "
      f"{sum(r >= 0.5 for r in ratios)} of {len(ratios)} at 0.5 or more")
PY
"$build/tests/bench/lockstep_bench" "$build" "$root" 300
