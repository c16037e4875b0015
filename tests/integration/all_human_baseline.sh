#!/usr/bin/env bash
# deploy/all_human_baseline.sh on two approaches of the suite with the peer's human drivers
# (configs/scenarios/paper-peer-drivers.yaml): IDM at 100 % drives the AVs' own SUMO type
# (SUMO's defaults, 2.6 m/s²), so against the approaches' all-human runs (0.744 m/s²) it emits
# less; a catalog without penetration 0 is refused, naming what is missing.
set -euo pipefail
bin="$1"
src="$2"
# shellcheck source=scratch_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/scratch_lib.sh"

"$bin/services/scenarios/eco-scenarios" generate --suite "$src/configs/scenarios/paper-peer-drivers.yaml" \
  --out "$work/suite" --limit 2 --jobs 2 --quiet >/dev/null
"$bin/services/eval/eco-eval" --catalog "$work/suite/catalog.csv" --method idm \
  --filter penetration=1 --jobs 2 --quiet --out "$work/idm-p100.csv" >/dev/null
ECO_JOBS=2 "$src/deploy/all_human_baseline.sh" "$bin" "$work/suite/catalog.csv" "" \
  "$work/idm-p100.csv" >"$work/out.txt" || { cat "$work/out.txt" >&2; fail "exited non-zero"; }
cat "$work/out.txt"
row="$(grep '^idm ' "$work/out.txt")" || fail "no IDM row"
read -r _ penetration scenarios co2 _ <<<"$row"
{ [ "$penetration" = "100%" ] && [ "$scenarios" = 2 ]; } || fail "not 2 scenarios at 100 %: $row"
python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < -5 else 1)" "$co2" ||
  fail "AVs on SUMO's defaults do not emit less than the all-human fleet: $row"

# The smoke suite has no penetration 0: nothing to compare against.
"$bin/services/scenarios/eco-scenarios" generate --suite "$src/configs/scenarios/smoke.yaml" \
  --out "$work/smoke" --limit 1 --jobs 1 --quiet >/dev/null
if ECO_JOBS=1 "$src/deploy/all_human_baseline.sh" "$bin" "$work/smoke/catalog.csv" "" \
  "$work/idm-p100.csv" >"$work/refused.txt" 2>&1; then
  fail "a catalog without penetration 0 was accepted"
fi
grep -q "penetration 0" "$work/refused.txt" || { cat "$work/refused.txt" >&2; fail "unclear refusal"; }
echo "all-human baseline: compared, and refused without penetration 0"
