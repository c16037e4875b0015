#!/usr/bin/env bash
# End to end from the command line: generate a 3-scenario suite, evaluate IDM on it in worker
# processes, and check determinism, up-to-date skipping, SUMO's own outputs kept for tracing and
# the refusal of bad input.
set -euo pipefail
bin="$1"
src="$2"
# shellcheck source=scratch_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/scratch_lib.sh"

scen="$bin/services/scenarios/eco-scenarios"
eval_="$bin/services/eval/eco-eval"
suite="$src/tests/integration/data/tiny.yaml"
config="$src/tests/integration/data/short.yaml"

"$scen" generate --suite "$suite" --out "$work/a" --jobs 2 --quiet | tee "$work/gen1.log"
grep -q "3 scenarios from 3 approaches (3 built, 0 up to date)" "$work/gen1.log" || fail "first generation"
[ "$(tail -n +2 "$work/a/catalog.csv" | wc -l)" -eq 3 ] || fail "catalog rows"
head -1 "$work/a/catalog.csv" | grep -q "scenario_id,approach_id,lane_length_m,inflow_veh_h,speed_limit_m_s,lanes,green_s,red_s,left_turn,penetration,split" \
  || fail "catalog columns"

# A re-run skips what is up to date; another folder gets byte-identical files.
"$scen" generate --suite "$suite" --out "$work/a" --quiet | grep -q "(0 built, 3 up to date)" || fail "re-run did not skip"
"$scen" generate --suite "$suite" --out "$work/b" --jobs 1 --quiet >/dev/null
diff -r "$work/a" "$work/b" || fail "same seed gave different files"

"$eval_" --catalog "$work/a/catalog.csv" --method idm --jobs 2 --config "$config" \
  --out "$work/r1.csv" --quiet | tee "$work/eval.log"
grep -q "^idm " "$work/eval.log" || fail "no summary table"
[ "$(tail -n +2 "$work/r1.csv" | wc -l)" -eq 3 ] || fail "result rows"
python3 - "$work/r1.csv" <<'PY' || fail "result values"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
need = ["scenario_id", "method", "penetration", "seed", "co2_g_per_veh", "sumo_co2_g_per_veh",
        "approach_co2_g_per_veh", "mean_speed_m_s", "travel_time_s", "throughput_veh", "stopped_time_s", "lane_length_m",
        "left_turn", "split"]
for r in rows:
    for k in need:
        assert k in r, k
    assert r["method"] == "idm"
    assert int(r["vehicles_counted"]) > 10, r
    assert 0.5 < float(r["co2_g_per_veh"]) < 500, r
    # The approach is part of the trip: the signal's queue and most of the CO2 are on it.
    assert 0.3 * float(r["co2_g_per_veh"]) < float(r["approach_co2_g_per_veh"]) < float(r["co2_g_per_veh"]), r
    assert 0.5 < float(r["mean_speed_m_s"]) < 20, r
    assert int(r["throughput_veh"]) > 10, r
PY

# Same seed, same results (the wall-time column aside), whatever the worker count.
"$eval_" --catalog "$work/a/catalog.csv" --method idm --jobs 1 --config "$config" \
  --out "$work/r2.csv" --quiet >/dev/null
cut -d, -f1-27 "$work/r1.csv" > "$work/r1.cut"
cut -d, -f1-27 "$work/r2.csv" > "$work/r2.cut"
diff "$work/r1.cut" "$work/r2.cut" || fail "evaluation is not deterministic"

# Another seed and a filter.
"$eval_" --catalog "$work/a/catalog.csv" --method idm --seeds 2 --filter "approach_id=a0001" \
  --config "$config" --out "$work/r3.csv" --quiet >/dev/null
[ "$(tail -n +2 "$work/r3.csv" | wc -l)" -eq 2 ] || fail "seeds x filter rows"
[ "$(cut -d, -f1-27 "$work/r3.csv" | sed -n 2p)" = "$(sed -n 2p "$work/r1.cut")" ] || fail "seed 0 differs"
[ "$(cut -d, -f15 "$work/r3.csv" | sed -n 2p)" != "$(cut -d, -f15 "$work/r3.csv" | sed -n 3p)" ] || fail "seed 1 equals seed 0"

# SUMO's own outputs for tracing, per episode and at 6 decimals; they change no result.
"$eval_" --catalog "$work/a/catalog.csv" --method idm --filter "approach_id=a0001" \
  --config "$config" --sumo-outputs "$work/trace" --out "$work/r4.csv" --quiet >/dev/null
[ "$(cut -d, -f1-27 "$work/r4.csv" | sed -n 2p)" = "$(sed -n 2p "$work/r1.cut")" ] \
  || fail "SUMO's outputs changed the results"
trace="$work/trace/$(cut -d, -f1 "$work/r4.csv" | sed -n 2p)-s0"
grep -q "</collisions>" "$trace/collisions.xml" || fail "no complete collision output"
grep -q "</fcd-export>" "$trace/fcd.xml" || fail "no complete FCD output"
grep -Eq '<vehicle id="W[^"]*" x="[0-9]+\.[0-9]{6}".* acceleration=' "$trace/fcd.xml" \
  || fail "FCD output lacks approach vehicles at 6 decimals with accelerations"
grep -q "<link " "$trace/links.xml" || fail "no link output"

# Bad input: clear error, non-zero exit, nothing half-written.
expect_error() {  # expected-text command...
  local want="$1"; shift
  set +e; "$@" >"$work/err.log" 2>&1; local rc=$?; set -e
  [ "$rc" -ne 0 ] || fail "exit 0 for: $*"
  grep -q -- "$want" "$work/err.log" || { cat "$work/err.log"; fail "message lacks '$want'"; }
}
sed 's/max: 400}/max: 9000}/' "$suite" > "$work/bad.yaml"
expect_error "context.lane_length_m.max" "$scen" generate --suite "$work/bad.yaml" --out "$work/c"
[ ! -e "$work/c/catalog.csv" ] || fail "a refused suite wrote a catalog"
expect_error "method 'warp' is not available" "$eval_" --catalog "$work/a/catalog.csv" --method warp --out "$work/x.csv"
expect_error "filter column 'colour'" "$eval_" --catalog "$work/a/catalog.csv" --filter "colour=red" --out "$work/x.csv"
expect_error "no scenario of the catalog matches" "$eval_" --catalog "$work/a/catalog.csv" --filter "lanes>9" --out "$work/x.csv"
printf 'scenario_id,approach_id\nx,y\n' > "$work/cat.csv"
expect_error "missing column" "$eval_" --catalog "$work/cat.csv" --out "$work/x.csv"
expect_error "applies to the in-process evaluation" "$eval_" --catalog "$work/a/catalog.csv" \
  --transport dds --sumo-outputs "$work/t" --out "$work/x.csv"
[ ! -e "$work/x.csv" ] || fail "a refused evaluation wrote results"
echo "cli end-to-end: all checks passed"
