# shellcheck shell=bash
# Shared by the tests that run the deployed services over loopback DDS (sourced): a work folder
# cleaned up with every started process, the tiny suite, and starters for the SPaT and policy
# services on the caller's domain; on exit, any sanitizer report in the services' logs fails the
# test. Expects bin, src and domain set.
# shellcheck source=sanitizer_reports.sh
source "$src/tests/integration/sanitizer_reports.sh"
work="$(mktemp -d)"
pids=()
cleanup() {
  local status=$?
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  sanitizer_reports "$work" || status=1
  if [ -n "${ECO_TEST_KEEP:-}" ]; then echo "work folder kept: $work" >&2; else rm -rf "$work"; fi
  exit "$status"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; for f in "$work"/*.log; do echo "== $f"; tail -8 "$f"; done >&2; exit 1; }

svc="$bin/services"
short="$src/tests/integration/data/short.yaml"

"$svc/scenarios/eco-scenarios" generate --suite "$src/tests/integration/data/tiny.yaml" --out "$work/suite" --quiet >/dev/null
catalog="$work/suite/catalog.csv"

column() {  # file name -> value of that column in the first row
  python3 -c "import csv,sys; print(next(csv.DictReader(open(sys.argv[1])))[sys.argv[2]])" "$1" "$2"
}
wait_for() {  # file pattern seconds [after]: wait until the file has a line matching the
  local i         # pattern (past its first `after` lines: see lines_of)
  for ((i = 0; i < $3 * 10; i++)); do
    tail -n +"$((${4:-0} + 1))" "$1" 2>/dev/null | grep -q "$2" && return 0
    sleep 0.1
  done
  return 1
}
lines_of() { wc -l <"$1"; }  # file -> its line count now, for wait_for's `after`
start_spat() {  # log extra-args...; the SPaT service's pid in last_pid
  local log="$1"; shift
  "$svc/spat/eco-spat" --config "$src/configs/services/spat.yaml" --domain "$domain" "$@" >>"$work/$log.log" 2>&1 &
  pids+=($!); last_pid=$!
}
start_policy() {  # log extra-args...; the policy's pid in last_pid
  local log="$1"; shift
  "$svc/policy/eco-policy" --config "$src/configs/services/policy.yaml" --evaluation "$short" --domain "$domain" "$@" >>"$work/$log.log" 2>&1 &
  pids+=($!); last_pid=$!
}
