#!/usr/bin/env bash
# Chooses the policy a training run ships, among its snapshots (`snapshot_every` of the training
# config) and its final policy: each is evaluated on every third approach of the catalog's
# training split at the run's penetration, beside IDM on the same scenarios; among those whose
# mean speed and throughput are not below IDM's, the one with the lowest mean per-scenario change
# in CO2 per vehicle wins, and where none keeps IDM's flow, the one with the highest throughput
# (deploy/score_candidates.py, which also gives each its standard error and its paired gap to the
# winner). Only training approaches are used, so the test split stays unseen. Writes
# RUN_DIR/selection.csv (one row per candidate) and copies the winner to RUN_DIR/selected.eco.
#
#   deploy/select_policy.sh BUILD_DIR RUN_DIR CATALOG METHOD PENETRATION [EVAL_CONFIG]
#
# METHOD: mrtl | mtl; PENETRATION as the catalog writes it (0.2, 1). EVAL_CONFIG: the evaluation
# config (default configs/eval/default.yaml: 1000 s episodes). ECO_JOBS: eco-eval workers.
set -euo pipefail

[ $# -ge 5 ] || { sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
build="$(cd "$1" && pwd)"
run_dir="$2"
catalog="$3"
method="$4"
penetration="$5"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
config="${6:-$root/configs/eval/default.yaml}"
jobs="${ECO_JOBS:-$(nproc)}"
eval_="$build/services/eval/eco-eval"

[ -f "$catalog" ] || { echo "select_policy: catalog $catalog does not exist" >&2; exit 2; }
[ -f "$run_dir/policy.eco" ] || { echo "select_policy: $run_dir has no policy.eco (an unfinished run?)" >&2; exit 2; }
candidates=()
for snapshot in "$run_dir"/snapshots/iter-*.eco; do
  [ -e "$snapshot" ] && candidates+=("$snapshot")
done
# A policy file's iteration, from its header line (libs/learn/policy_file.hpp).
version_of() { head -c 4096 "$1" | sed -n 2p | grep -o '"policy_version":[0-9]*'; }
# The final policy, unless the last snapshot is that same iteration.
if [ ${#candidates[@]} -eq 0 ] ||
  [ "$(version_of "${candidates[${#candidates[@]}-1]}")" != "$(version_of "$run_dir/policy.eco")" ]; then
  candidates+=("$run_dir/policy.eco")
fi

# The catalog's paths are relative to its folder: the subset sits beside it.
subset="$(dirname "$catalog")/selection-$(basename "$run_dir").csv"
python3 - "$catalog" "$subset" "$penetration" <<'PY'
import csv, sys
source, subset = sys.argv[1], sys.argv[2]
try:
    penetration = float(sys.argv[3])
except ValueError:
    sys.exit(f"select_policy: penetration '{sys.argv[3]}' is not a number (e.g. 0.2 or 1)")
with open(source, newline="") as f:
    reader = csv.DictReader(f)
    rows = [r for r in reader if r["split"] == "train" and float(r["penetration"]) == penetration]
    fields = reader.fieldnames
approaches = sorted({r["approach_id"] for r in rows})
kept = set(approaches[::3])
rows = [r for r in rows if r["approach_id"] in kept]
if not rows:
    sys.exit(f"select_policy: {source} has no training scenario at penetration {penetration:g}")
with open(subset, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=fields)
    w.writeheader()
    w.writerows(rows)
print(f"select_policy: {len(rows)} training scenarios at penetration {penetration:g}", file=sys.stderr)
PY

work="$run_dir/selection"
mkdir -p "$work"
"$eval_" --catalog "$subset" --method idm --config "$config" --jobs "$jobs" --quiet \
  --out "$work/idm.csv" >/dev/null
for policy in "${candidates[@]}"; do
  name="$(basename "$policy" .eco)"
  echo "select_policy: evaluating $name" >&2
  "$eval_" --catalog "$subset" --method "$method" --policy "$policy" --config "$config" \
    --jobs "$jobs" --quiet --out "$work/$name.csv" >/dev/null
done

"$root/deploy/score_candidates.py" "$work" "$run_dir" "${candidates[@]}"
