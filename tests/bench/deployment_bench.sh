#!/usr/bin/env bash
# Steps per second of the DDS deployment against the in-process evaluation on the same scenarios
# (the nominal controller, full default episodes), then the control-loop latency benchmark.
#   tests/bench/deployment_bench.sh BUILD_DIR [CATALOG] [FILTER]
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
for transport in inprocess dds; do
  "$build/services/eval/eco-eval" --catalog "$catalog" --method nominal --filter "$filter" \
    --transport "$transport" --jobs 1 --quiet --out "$work/$transport.csv" >/dev/null
done
python3 - "$work/inprocess.csv" "$work/dds.csv" <<'PY'
import csv, sys
a = {r["scenario_id"]: r for r in csv.DictReader(open(sys.argv[1]))}
b = {r["scenario_id"]: r for r in csv.DictReader(open(sys.argv[2]))}
print(f"{'scenario':12} {'in-process steps/s':>19} {'dds steps/s':>12} {'ratio':>6}")
total_a = total_b = steps = 0
for sid, x in a.items():
    y = b[sid]
    sa, sb = int(x["steps"]) / float(x["wall_s"]), int(y["steps"]) / float(y["wall_s"])
    total_a += float(x["wall_s"]); total_b += float(y["wall_s"]); steps += int(x["steps"])
    print(f"{sid:12} {sa:19.0f} {sb:12.0f} {sb / sa:6.2f}")
print(f"{'all':12} {steps / total_a:19.0f} {steps / total_b:12.0f} {total_a / total_b:6.2f}")
PY
"$build/tests/bench/lockstep_bench" "$build" "$root" 300
