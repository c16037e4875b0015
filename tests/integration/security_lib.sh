# Shared by dds_security.sh and dds_security_capture.sh (sourced): a work folder, the tiny suite,
# the services on a domain of the caller's, and result columns. Expects bin, src and domain set.
work="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; for f in "$work"/*.log; do echo "== $f"; tail -8 "$f"; done >&2; exit 1; }

svc="$bin/services"
short="$src/tests/integration/data/short.yaml"
keystore="$src/deploy/keystore.sh"

"$svc/scenarios/eco-scenarios" generate --suite "$src/tests/integration/data/tiny.yaml" --out "$work/suite" --quiet >/dev/null
catalog="$work/suite/catalog.csv"

column() {  # file name -> value of that column in the first row
  python3 -c "import csv,sys; print(next(csv.DictReader(open(sys.argv[1])))[sys.argv[2]])" "$1" "$2"
}
# The services take their keystore from the environment (ECO_DDS_KEYSTORE): each call site sets
# it, so open and secure runs differ in that one setting only.
start_spat() {  # log extra-args...
  local log="$1"; shift
  "$svc/spat/eco-spat" --config "$src/configs/services/spat.yaml" --domain "$domain" "$@" >>"$work/$log.log" 2>&1 &
  pids+=($!)
}
start_policy() {  # log extra-args...
  local log="$1"; shift
  "$svc/policy/eco-policy" --config "$src/configs/services/policy.yaml" --evaluation "$short" --domain "$domain" "$@" >>"$work/$log.log" 2>&1 &
  pids+=($!)
}
# The deployment's simulator config, but patient at the start: with DDS Security every pair of
# participants authenticates before it matches, which on a loaded host can take longer than the
# configured 10 s, and a tick sent before its readers match is lost to them.
cat >"$work/simulator.yaml" <<EOF
dds: {profiles: $src/configs/dds/loopback.xml}
evaluation: $src/configs/eval/default.yaml
wait_for_policy_s: 120
EOF
run_simulator() {  # log out extra-args...: one episode of a0001-p20
  local log="$1" out="$2"; shift 2
  "$svc/simulator/eco-simulator" --config "$work/simulator.yaml" --evaluation "$short" \
    --catalog "$catalog" --scenario a0001-p20 --domain "$domain" --out "$out" --method-label nominal "$@" \
    >"$work/$log.log" 2>&1
}
stop_services() {
  kill "${pids[@]}" 2>/dev/null || true
  wait "${pids[@]}" 2>/dev/null || true
  pids=()
}
