# shellcheck shell=bash
# Shared by dds_security.sh and dds_security_capture.sh (sourced): services_lib.sh plus the
# keystore command and the secure simulator config. Expects bin, src and domain set.
# shellcheck source=services_lib.sh
source "$src/tests/integration/services_lib.sh"
keystore="$src/deploy/keystore.sh"

# The services take their keystore from the environment (ECO_DDS_KEYSTORE): each call site sets
# it, so open and secure runs differ in that one setting only.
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
