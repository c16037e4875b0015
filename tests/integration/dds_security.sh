#!/usr/bin/env bash
# DDS Security with real processes on loopback (keystore from deploy/keystore.sh, in a temp dir):
#   0. the keystore: fixed file names, key modes, grants in step with libs/dds/topics.hpp, errors;
#      a participant with missing or bad files fails naming the file
#   1. the secure deployment gives the in-process results (trajectory digest, CO2), and a secure
#      training run the open run's policy file, byte for byte
#   2. participants without a valid certificate (another CA, or none) hear nothing
#   3. a valid participant without the permission cannot publish SPaT or weights; with a forged
#      grant it publishes to nobody, and the policy drives exactly as without it (while in the
#      open deployment the same intruder's SPaT is taken)
# The packet capture is dds_security_capture.sh (needs root).
set -euo pipefail
bin="$1"
src="$(cd "$2" && pwd)"
probe="$3"
domain=$((20 + $$ % 25))   # its own range of DDS domains (tests/CMakeLists.txt)
# shellcheck source=security_lib.sh
source "$src/tests/integration/security_lib.sh"
ks="$work/keystore"

echo "== 0. the keystore"
"$keystore" create "$ks" >/dev/null
"$keystore" create "$work/foreign" >/dev/null   # the same layout under other CAs
expected="$(
  printf '%s\n' public/identity_ca.cert.pem public/permissions_ca.cert.pem \
    private/identity_ca.key.pem private/permissions_ca.key.pem enclaves/governance.xml enclaves/governance.p7s
  for e in simulator spat policy emission-monitor trainer rollout-worker; do
    for f in cert.pem key.pem permissions.xml permissions.p7s identity_ca.cert.pem permissions_ca.cert.pem governance.p7s; do
      echo "enclaves/$e/$f"
    done
  done | sort)"
actual="$(cd "$ks" && find . \( -type f -o -type l \) | sed 's|^\./||' | sort)"
[ "$(echo "$expected" | sort)" = "$actual" ] || fail "keystore files differ from the layout: $(diff <(echo "$expected" | sort) <(echo "$actual") || true)"
for k in $(cd "$ks" && find . -name '*key.pem'); do
  [ "$(stat -c %a "$ks/$k")" = 600 ] || fail "$k is readable by others"
done
# Every granted topic is a topic of the code, and every topic of the code is granted to someone.
granted="$("$keystore" grants | sed -n 's/^  \(publishes\|subscribes\): *//p' | tr ' ' '\n' | sort -u)"
declared="$(sed -n 's/.*= "\(eco\/[^"]*\)";/\1/p' "$src/libs/dds/topics.hpp" | sort -u)"
[ "$granted" = "$declared" ] || fail "grants and libs/dds/topics.hpp differ: $(diff <(echo "$granted") <(echo "$declared") || true)"
"$keystore" grants | grep -A1 '^spat$' | grep -q 'publishes:  eco/v2x/spat$' || fail "spat's grant"
[ "$("$keystore" grants | grep -c 'publishes:.*eco/v2x/spat')" -eq 1 ] || fail "SPaT published by more than spat"
[ "$("$keystore" grants | grep -c 'publishes:.*eco/train/weights')" -eq 1 ] || fail "weights published by more than the trainer"
[ "$("$keystore" grants | grep -c 'publishes:.*eco/control/command')" -eq 1 ] || fail "commands published by more than the policy"
[ "$("$keystore" grants | grep -c 'publishes:.*eco/v2x/vehicle_state')" -eq 1 ] || fail "vehicle states published by more than the simulator"

expect_error() {  # expected-text command...
  local want="$1"; shift
  set +e; "$@" >"$work/err.out" 2>&1; local rc=$?; set -e
  [ "$rc" -ne 0 ] || fail "exit 0 for: $*"
  grep -qF -- "$want" "$work/err.out" || { cat "$work/err.out"; fail "message lacks '$want'"; }
}
expect_error "is not empty" "$keystore" create "$ks"
expect_error "not a whole number of days" "$keystore" create "$work/other" --days 0
expect_error "unknown option '--bogus'" "$keystore" create "$work/other" --bogus
expect_error "DDS keystore $work/nowhere is not a folder" \
  env ECO_DDS_KEYSTORE="$work/nowhere" "$svc/spat/eco-spat" --config "$src/configs/services/spat.yaml" --domain "$domain"
# A broken copy: the spat enclave without its key, then with the foreign CA's certificate.
cp -rL "$ks" "$work/broken"
rm "$work/broken/enclaves/spat/key.pem"
expect_error "DDS security file $work/broken/enclaves/spat/key.pem of enclave 'spat' is missing" \
  env ECO_DDS_KEYSTORE="$work/broken" "$svc/spat/eco-spat" --config "$src/configs/services/spat.yaml" --domain "$domain"
cp "$work/foreign/enclaves/spat/key.pem" "$work/foreign/enclaves/spat/cert.pem" "$work/broken/enclaves/spat/"
expect_error "$work/broken/enclaves/spat/cert.pem: is not a valid certificate of the identity CA" \
  env ECO_DDS_KEYSTORE="$work/broken" "$svc/spat/eco-spat" --config "$src/configs/services/spat.yaml" --domain "$domain"
expect_error "has no enclave 'lockstep-bench'" \
  env ECO_DDS_KEYSTORE="$ks" "$probe" --name lockstep-bench --profiles "$src/configs/dds/loopback.xml" --domain "$domain" --action listen --seconds 0
echo "layout, key modes, grants and errors as expected"

echo "== 1. the secure deployment gives the in-process results"
"$svc/eval/eco-eval" --catalog "$catalog" --method nominal --config "$short" --out "$work/in.csv" --quiet --jobs 2 >/dev/null
t0=$(date +%s%N)
ECO_DDS_KEYSTORE="$ks" "$svc/eval/eco-eval" --catalog "$catalog" --method nominal --config "$short" \
  --out "$work/secure.csv" --quiet --transport dds >/dev/null || fail "the secure evaluation failed"
echo "secure --transport dds: $(( ($(date +%s%N) - t0) / 1000000 )) ms for 3 episodes"
python3 "$src/tests/integration/same_results.py" "$work/in.csv" "$work/secure.csv" 3 ||
  fail "in-process and secure DDS results differ"
echo "== 1b. a secure training run (trainer and rollout workers over DDS) gives the open run's policy"
cp "$src/tests/integration/data/training-tiny.yaml" "$work/training.yaml"
sed -i "s|\.\./\.\./\.\./|$src/|; s/^iterations: 3/iterations: 2/" "$work/training.yaml"
for mode in open secure; do
  k=""; [ "$mode" = secure ] && k="$ks"
  ECO_DDS_KEYSTORE="$k" "$svc/trainer/eco-trainer" --config "$work/training.yaml" --catalog "$catalog" \
    --domain "$domain" --out "$work/train-$mode" >"$work/train-$mode.log" 2>&1 || fail "the $mode training run failed"
done
cmp -s "$work/train-open/policy.eco" "$work/train-secure/policy.eco" || fail "secure and open training differ"
echo "policy.eco of 2 iterations identical, open and secure"

baseline="$(python3 -c "
import csv, sys
print(next(r['trajectory_digest'] for r in csv.DictReader(open(sys.argv[1])) if r['scenario_id'] == 'a0001-p20'))" "$work/in.csv")"
tls="$(python3 -c "
import csv, sys
print(next(r['tls_id'] for r in csv.DictReader(open(sys.argv[1])) if r['scenario_id'] == 'a0001-p20'))" "$catalog")"

probe_run() {  # log keystore name action [args...]: the probe, in the background
  local log="$1" k="$2" name="$3" action="$4"; shift 4
  ECO_DDS_KEYSTORE="$k" "$probe" --name "$name" --profiles "$src/configs/dds/loopback.xml" --domain "$domain" \
    --action "$action" "$@" >"$work/$log.log" 2>"$work/$log.stderr.log" &
  pids+=($!); last_pid=$!
}
probe_line() { grep '^probe:' "$work/$1.log" | tail -1; }

echo "== 2. without a valid certificate nothing is heard"
export ECO_DDS_KEYSTORE="$ks"
start_spat spat2
start_policy policy2 --spat-wait-ms 600000
# The policy waits for each tick's SPaT without a bound: it must have authenticated the SPaT
# service before the first tick, or the test would hang instead of failing. Waited for before
# the probes join: on a loaded machine, with the foreign probe's handshakes failing beside it,
# the two once did not authenticate each other within the 120 s.
wait_for "$work/policy2.log" "the SPaT service is up" 120 || fail "the policy never matched the SPaT service"
# The probes listen until the episode is over (SIGTERM ends them with their report).
probe_run foreign "$work/foreign" "eco-emission-monitor:foreign" listen --seconds 600; p_foreign=$last_pid
probe_run open "" "eco-emission-monitor:open" listen --seconds 600; p_open=$last_pid
probe_run genuine "$ks" "eco-emission-monitor:genuine" listen --seconds 600; p_genuine=$last_pid
run_simulator sim2 "$work/secure2.csv" --deadline-ms 60000 --realtime 40 || fail "the secure simulator failed"
kill -TERM "$p_foreign" "$p_open" "$p_genuine"
wait "$p_foreign" "$p_open" "$p_genuine" || fail "a probe failed"
stop_services
echo "another CA:  $(probe_line foreign)"
echo "no security: $(probe_line open)"
echo "genuine:     $(probe_line genuine)"
probe_line foreign | grep -q "heard 0 .* at most 0 writers" || fail "a participant of another CA heard the deployment"
probe_line open | grep -q "heard 0 .* at most 0 writers" || fail "an unauthenticated participant heard the deployment"
probe_line genuine | grep -Eq "heard [1-9][0-9]* " || fail "the genuine monitor heard nothing: the probe proves nothing"

echo "== 3. a valid participant without the permission"
expect_refusal() {  # log topic action [args...]: the monitor's identity may not write the topic
  local log="$1" topic="$2"; shift 2
  probe_run "$log" "$ks" "eco-emission-monitor:rogue" "$@" --seconds 1
  local rc=0
  wait "$last_pid" || rc=$?
  [ "$rc" -ne 0 ] || fail "the monitor's identity created a $topic writer"
  # Exit 3 is the refusal; anything else is shown whole, so that a failure says what happened.
  if [ "$rc" -ne 3 ] || ! grep -q "^probe: writer $topic refused" "$work/$log.log"; then
    echo "the $topic probe exited with $rc:"; cat "$work/$log.log" "$work/$log.stderr.log"
    fail "no refusal of the $topic writer"
  fi
}
expect_refusal deny_spat eco/v2x/spat spat --target "$tls"
expect_refusal deny_weights eco/train/weights weights --target rogue-run
echo "monitor identity: $(probe_line deny_spat | cut -c1-60)...; $(probe_line deny_weights | cut -c1-64)..."
# The same stolen identity with a grant of its own making: the monitor's certificate and key,
# permissions to publish SPaT and weights signed by the intruder's CA (the foreign one), which
# its own participant trusts; the deployment's participants check the grant against theirs.
forged="$work/forged/enclaves/emission-monitor"
mkdir -p "$forged"
cp "$ks/enclaves/emission-monitor/cert.pem" "$ks/enclaves/emission-monitor/key.pem" "$ks/public/identity_ca.cert.pem" "$forged/"
cp "$work/foreign/public/permissions_ca.cert.pem" "$work/foreign/enclaves/governance.p7s" "$forged/"
sed 's|<topic>eco/fleet/emission_report</topic>|&<topic>eco/v2x/spat</topic><topic>eco/train/weights</topic>|' \
  "$ks/enclaves/emission-monitor/permissions.xml" >"$forged/permissions.xml"
openssl smime -sign -text -in "$forged/permissions.xml" -out "$forged/permissions.p7s" \
  -signer "$work/foreign/public/permissions_ca.cert.pem" -inkey "$work/foreign/private/permissions_ca.key.pem"
start_spat spat3
start_policy policy3 --spat-wait-ms 600000
# A policy that follows a training run and serves no AV: does it hear weights?
start_policy follower3 --method mrtl --policy "$src/configs/policies/mrtl-p20/policy.eco" --follow-run rogue-run --vehicle no-such-av
probe_run forged_spat "$work/forged" "eco-emission-monitor:rogue" spat --target "$tls" --seconds 600; p_spat=$last_pid
probe_run forged_weights "$work/forged" "eco-emission-monitor:rogue" weights --target rogue-run --seconds 600; p_weights=$last_pid
wait_for "$work/policy3.log" "the SPaT service is up" 120 || fail "the policy never matched the SPaT service"
sleep 1
run_simulator sim3 "$work/secure3.csv" --deadline-ms 60000 --realtime 40 --policies 2 || fail "the secure simulator failed"
kill -TERM "$p_spat" "$p_weights"
wait "$p_spat" "$p_weights" || fail "a forged probe failed"
stop_services
echo "forged grant: $(probe_line forged_spat); $(probe_line forged_weights)"
probe_line forged_spat | grep -Eq "wrote [1-9][0-9]* .* at most 0 readers" || fail "forged SPaT reached a reader"
probe_line forged_weights | grep -Eq "wrote [1-9][0-9]* .* at most 0 readers" || fail "forged weights reached a reader"
grep -q "rogue-run" "$work/follower3.log" && fail "the policy heard the forged weights"
[ "$(column "$work/secure3.csv" commands_stale_spat)" -eq 0 ] || fail "commands decided on stale SPaT"
[ "$(column "$work/secure3.csv" trajectory_digest)" = "$baseline" ] || fail "the trajectory differs from the in-process run"
echo "secure with intruder: trajectory $baseline as in process, 0 stale SPaT, 0 weights heard"

echo "== 3b. the same intruder in the open deployment (no keystore) is heard and acted on"
unset ECO_DDS_KEYSTORE
start_spat spat4
start_policy policy4   # the configured 40 ms SPaT wait: the deployment's own setting
start_policy follower4 --method mrtl --policy "$src/configs/policies/mrtl-p20/policy.eco" --follow-run rogue-run --vehicle no-such-av
probe_run open_spat "" "eco-emission-monitor:rogue" spat --target "$tls" --seconds 600; p_spat=$last_pid
probe_run open_weights "" "eco-emission-monitor:rogue" weights --target rogue-run --seconds 5; p_weights=$last_pid
sleep 1
# Paced like the secure runs. The probe answers every genuine SPaT frame with forged ones for
# the same tick and the next (dds_probe.cpp): the policy drives on whichever it holds when it
# decides.
run_simulator sim4 "$work/open4.csv" --policies 2 --realtime 40 || fail "the open simulator failed"
wait "$p_weights" || fail "the weights probe failed"
kill -TERM "$p_spat"; wait "$p_spat" || fail "the SPaT probe failed"   # it reports on SIGTERM
stop_services
echo "open: $(probe_line open_spat); $(probe_line open_weights)"
echo "open: stale SPaT $(column "$work/open4.csv" commands_stale_spat), trajectory $(column "$work/open4.csv" trajectory_digest)"
probe_line open_spat | grep -Eq "at most [1-9][0-9]* readers" || fail "the open policy did not match the SPaT writer"
probe_line open_weights | grep -Eq "at most [1-9][0-9]* readers" || fail "the open policy did not match the weights writer"
grep -q "refused version .* of run rogue-run" "$work/follower4.log" || fail "the open policy did not hear the forged weights"
[ "$(column "$work/open4.csv" trajectory_digest)" != "$baseline" ] || fail "the open policy did not act on the forged SPaT"
echo "dds security: all checks passed"
