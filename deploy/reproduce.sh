#!/usr/bin/env bash
# Regenerates every number and figure of the results report from scratch: scenario suites →
# evaluation of every method on them → noise sweeps → safety over the paper suite under the
# strongest control noise → eco-report. Run through
# `deploy/eco.sh report` (which installs and builds first); progress goes to stderr, the time of
# each stage to $results/stages.csv, which the report's cost table shows.
#
#   deploy/reproduce.sh BUILD_DIR
#
# Environment (defaults regenerate the full report into docs/results and README.md):
#   ECO_JOBS             eco-eval worker processes (default: nproc)
#   ECO_REPORT_LIMIT     approaches per suite, a prefix of each suite (default: all; for a quick
#                        end-to-end check, e.g. 6)
#   ECO_NOISE_APPROACHES test approaches of the paper suite in the noise sweeps, each at both
#                        penetrations (default 20: 40 scenarios per level)
#   ECO_EVAL_CONFIG      evaluation config (default configs/eval/default.yaml)
#   ECO_REPORT_WORK      scenarios and results (default out/report)
#   ECO_REPORT_OUT       report folder (default docs/results)
#   ECO_REPORT_README    Markdown file whose results section is rewritten (default README.md;
#                        empty: none)
#   ECO_POLICY_DIR       trained policies (default configs/policies)
#   ECO_REPORT_METHODS   re-evaluate only these methods (e.g. "mrtl" after retraining it),
#                        keeping the other methods' results and stage times of the last run in
#                        $ECO_REPORT_WORK/results; the suites are checked (and rebuilt where out
#                        of date), the report redone
# Learned methods run where their policy files exist, $ECO_POLICY_DIR/<method>-p20/policy.eco
# for 20 % penetration and -p100 for 100 %; a method missing either is skipped, and the report
# says it was not evaluated.
set -euo pipefail

build="$(cd "$1" && pwd)"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${ECO_JOBS:-$(nproc)}"
limit="${ECO_REPORT_LIMIT:-}"
noise_approaches="${ECO_NOISE_APPROACHES:-20}"
config="${ECO_EVAL_CONFIG:-$root/configs/eval/default.yaml}"
work="${ECO_REPORT_WORK:-$root/out/report}"
report_out="${ECO_REPORT_OUT:-$root/docs/results}"
readme="${ECO_REPORT_README-$root/README.md}"
policies="${ECO_POLICY_DIR:-$root/configs/policies}"
results="$work/results"
scen="$build/services/scenarios/eco-scenarios"
eval_="$build/services/eval/eco-eval"
report="$build/services/report/eco-report"

# Noise levels of the sweeps (Figure 4 of the paper: control noise N(0, σ²), bias N(μ, 0.3); and
# SPaT delay in ticks of 0.5 s and message loss).
sigma2_levels=(0.1 0.5 1.0)
bias_levels=(-0.5 -0.25 0.25 0.5)
delay_levels=(2 4 10)
loss_levels=(0.1 0.3 0.6)

redo="${ECO_REPORT_METHODS:-}"
stage_started=0
stage_name=""
begin() {
  stage_name="$1"
  stage_started=$(date +%s.%N)
  echo "== $stage_name" >&2
}
end() {
  local now
  now=$(date +%s.%N)
  awk -v s="$stage_name" -v a="$stage_started" -v b="$now" 'BEGIN { printf "%s,%.1f\n", s, b - a }' \
    >> "$results/stages.csv"
}

policy_of() { echo "$policies/$1-p$2/policy.eco"; }
methods=(idm nominal)
for m in mrtl mtl; do
  if [ -f "$(policy_of "$m" 20)" ] && [ -f "$(policy_of "$m" 100)" ]; then
    methods+=("$m")
  else
    echo "skipping $m: needs $(policy_of "$m" 20) and $(policy_of "$m" 100)" >&2
  fi
done

if [ -z "$redo" ]; then
  rm -rf "$results"
  mkdir -p "$results/noise"
  echo "stage,wall_s" > "$results/stages.csv"
else
  [ -f "$results/stages.csv" ] || { echo "ECO_REPORT_METHODS: $results holds no earlier run" >&2; exit 2; }
  read -r -a methods_redone <<< "$redo"
  for m in "${methods_redone[@]}"; do
    [[ " ${methods[*]} " == *" $m "* ]] || { echo "ECO_REPORT_METHODS: no method '$m' to evaluate" >&2; exit 2; }
    rm -f "$results"/*-"$m".csv "$results"/noise/"$m"-*.csv "$results"/noisy/paper-"$m"-*.csv
  done
  # The stages about to be redone leave the cost table; the others keep their measured times
  # (the suites too: here they are only checked, which is not what generating them costs).
  awk -F, -v redo=" $redo " 'NR == 1 { print; next }
    { n = split($1, w, " "); again = ($1 == "report")
      for (i = 1; i <= n; i++) if (index(redo, " " w[i] " ")) again = 1
      if (!again) print }' "$results/stages.csv" > "$results/stages.csv.tmp"
  mv "$results/stages.csv.tmp" "$results/stages.csv"
  methods=("${methods_redone[@]}")
fi

# evaluate METHOD CATALOG OUT [eco-eval options...]: learned methods run once per penetration
# with that penetration's policy, into one results file.
evaluate() {
  local method="$1" catalog="$2" out="$3"
  shift 3
  local filter="" args=()
  while [ $# -gt 0 ]; do
    if [ "$1" = "--filter" ]; then filter="$2,"; shift 2; else args+=("$1"); shift; fi
  done
  if [ "$method" = idm ] || [ "$method" = nominal ]; then
    "$eval_" --catalog "$catalog" --method "$method" --config "$config" --jobs "$jobs" \
      ${filter:+--filter "${filter%,}"} --out "$out" "${args[@]+"${args[@]}"}" >/dev/null
    return
  fi
  local parts=()
  for p in 20 100; do
    local pen=0.2
    [ "$p" = 100 ] && pen=1
    "$eval_" --catalog "$catalog" --method "$method" --policy "$(policy_of "$method" "$p")" \
      --config "$config" --jobs "$jobs" --filter "${filter}penetration=$pen" \
      --out "$out.p$p" "${args[@]+"${args[@]}"}" >/dev/null
    parts+=("$out.p$p")
  done
  { cat "${parts[0]}"; tail -n +2 "${parts[1]}"; } > "$out"
  rm -f "${parts[@]}"
}

for suite in paper wide; do
  begin "generate $suite suite"
  "$scen" generate --suite "$root/configs/scenarios/$suite.yaml" --out "$work/scenarios/$suite" \
    --jobs "$jobs" ${limit:+--limit "$limit"} --quiet >&2
  [ -n "$redo" ] || end
done

for suite in paper wide; do
  for m in "${methods[@]}"; do
    begin "evaluate $m on $suite"
    evaluate "$m" "$work/scenarios/$suite/catalog.csv" "$results/$suite-$m.csv"
    end
  done
done

# The sweeps' scenarios: the first $noise_approaches test approaches of the paper suite, as a
# filter on approach ids (catalog order is approach order).
catalog="$work/scenarios/paper/catalog.csv"
last=$(awk -F, -v n="$noise_approaches" '
  NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "split") s = i; if ($i == "approach_id") a = i }; next }
  $s == "test" && !seen[$a]++ { if (++k == n) { print $a; exit } last = $a }
  END { if (k < n) print last }' "$catalog")
sweep_filter="split=test,approach_id<=$last"
[ -n "$last" ] || echo "skipping the noise sweeps: the paper suite has no test approach" >&2
for m in "${methods[@]}"; do
  [ -n "$last" ] || break
  [ "$m" = nominal ] || [ "$m" = mrtl ] || continue
  begin "noise sweeps of $m"
  echo "   on $sweep_filter" >&2
  evaluate "$m" "$catalog" "$results/noise/$m-none-0.csv" --filter "$sweep_filter"
  for x in "${sigma2_levels[@]}"; do
    evaluate "$m" "$catalog" "$results/noise/$m-sigma2-$x.csv" --filter "$sweep_filter" \
      --set "control_noise.sigma2=$x"
  done
  for x in "${bias_levels[@]}"; do
    evaluate "$m" "$catalog" "$results/noise/$m-bias_mean-$x.csv" --filter "$sweep_filter" \
      --set "control_noise.bias_mean=$x" --set control_noise.bias_variance=0.3
  done
  for x in "${delay_levels[@]}"; do
    evaluate "$m" "$catalog" "$results/noise/$m-spat_delay-$x.csv" --filter "$sweep_filter" \
      --set "spat_impairments.delay_ticks=$x"
  done
  for x in "${loss_levels[@]}"; do
    evaluate "$m" "$catalog" "$results/noise/$m-spat_loss-$x.csv" --filter "$sweep_filter" \
      --set "spat_impairments.drop_probability=$x"
  done
  end
done

# Safety under noise: the whole paper suite once more under the sweeps' strongest control noise,
# for every method that commands AVs (IDM has no commands to disturb).
strongest="${sigma2_levels[-1]}"
mkdir -p "$results/noisy"
for m in "${methods[@]}"; do
  [ "$m" != idm ] || continue
  begin "safety under noise of $m"
  evaluate "$m" "$catalog" "$results/noisy/paper-$m-sigma2-$strongest.csv" \
    --set "control_noise.sigma2=$strongest"
  end
done

# Stages in the order of a full run (a partial one appended its own after the kept ones).
{
  head -n 1 "$results/stages.csv"
  tail -n +2 "$results/stages.csv" | awk -F, '
    BEGIN { rank["idm"] = 0; rank["nominal"] = 1; rank["mrtl"] = 2; rank["mtl"] = 3 }
    { n = split($1, w, " "); key = 99
      if (w[1] == "generate") key = (w[2] == "wide")
      if (w[1] == "evaluate") key = 10 + 10 * (w[4] == "wide") + rank[w[2]]
      if (w[1] == "noise") key = 30 + rank[w[4]]
      if (w[1] == "safety") key = 40 + rank[w[5]]
      printf "%d\t%d\t%s\n", key, NR, $0 }' | sort -t "$(printf '\t')" -k1,1n -k2,2n | cut -f3-
} > "$results/stages.csv.tmp"
mv "$results/stages.csv.tmp" "$results/stages.csv"

begin "report"
"$report" --results "$results" --out "$report_out" ${readme:+--readme "$readme"}
end
# The report's own stage ends after it wrote its cost table; run the table once more so that it
# includes the report stage too (tables only: the figures are already there).
"$report" --results "$results" --out "$report_out" ${readme:+--readme "$readme"} --no-plots 2>/dev/null
echo "report: $report_out" >&2
