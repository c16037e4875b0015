#!/usr/bin/env bash
# The robustness options of eco-eval on real SUMO: --set turns control noise, bias noise and SPaT
# impairments on; each changes the nominal controller's trajectories, replays exactly from its
# seed, and a bad override or the DDS transport with impairments is refused.
set -euo pipefail
bin="$1"
src="$2"
# shellcheck source=scratch_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/scratch_lib.sh"
eval_="$bin/services/eval/eco-eval"
config="$src/tests/integration/data/short.yaml"

"$bin/services/scenarios/eco-scenarios" generate --suite "$src/tests/integration/data/tiny.yaml" \
  --out "$work/s" --limit 2 --quiet >/dev/null
run() {
  local out="$1"
  shift
  "$eval_" --catalog "$work/s/catalog.csv" --method nominal --config "$config" --jobs 2 \
    --out "$work/$out.csv" --quiet "$@" >/dev/null
  # Everything but the wall time, which differs between runs.
  drop_column wall_s < "$work/$out.csv" > "$work/$out.cut"
}
drop_column() {  # name: the CSV on stdin without that column
  python3 -c "import csv,sys; r=csv.DictReader(sys.stdin); f=[c for c in r.fieldnames if c!=sys.argv[1]]
w=csv.DictWriter(sys.stdout,f,extrasaction='ignore',lineterminator='\n'); w.writeheader(); w.writerows(r)" "$1"
}
digests() {
  python3 -c "import csv,sys; print('\n'.join(r['trajectory_digest'] for r in csv.DictReader(open(sys.argv[1]))))" "$work/$1.cut"
}

run plain
run noise --set control_noise.sigma2=1.0
run noise2 --set control_noise.sigma2=1.0
run bias --set control_noise.bias_mean=-0.5 --set control_noise.bias_variance=0.3
run delay --set spat_impairments.delay_ticks=10
run loss --set spat_impairments.drop_probability=0.9
diff -q "$work/noise.cut" "$work/noise2.cut" >/dev/null || fail "control noise does not replay"
for x in noise bias delay loss; do
  [ "$(digests plain)" != "$(digests "$x")" ] || fail "$x left every trajectory unchanged"
done
if "$eval_" --catalog "$work/s/catalog.csv" --method nominal --config "$config" \
  --set control_noise.sigma=1 --out "$work/x.csv" --quiet 2> "$work/err"; then
  fail "misspelt override accepted"
fi
grep -q "unknown key 'control_noise.sigma'" "$work/err" || { cat "$work/err"; fail "override message"; }
if "$eval_" --catalog "$work/s/catalog.csv" --method nominal --config "$config" --transport dds \
  --set spat_impairments.delay_ticks=2 --out "$work/x.csv" --quiet 2> "$work/err"; then
  fail "impairments through DDS accepted"
fi
grep -q "apply to the in-process evaluation" "$work/err" || { cat "$work/err"; fail "dds message"; }
echo "robustness: ok"
