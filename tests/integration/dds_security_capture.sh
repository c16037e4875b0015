#!/usr/bin/env bash
# What an eavesdropper on the wire sees: the deployment's DDS traffic captured on loopback with
# tshark (capture filter on the domain's RTPS ports), once open and once secure, over the
# loopback profile (UDP on 127.0.0.1). Known plaintext: an AV's id (in its perception,
# the clock's AV list and its commands) and the policy's name "nominal" (in every command); both
# must be in the open capture and nowhere in the secure one, which must hold as much RTPS
# traffic, in SEC_* submessages. Needs root (packet capture) and tshark;
# exits 77 (skipped) otherwise.
set -euo pipefail
if [ "$(id -u)" -ne 0 ] || ! command -v tshark >/dev/null; then
  echo "dds_security_capture: needs root and tshark (deploy/eco.sh install); skipped"
  exit 77
fi
bin="$1"
src="$(cd "$2" && pwd)"
domain=$((80 + $$ % 19))   # its range (tests/CMakeLists.txt); ports 7400 + 250·domain and up: below 32150
# shellcheck source=security_lib.sh
source "$src/tests/integration/security_lib.sh"
ks="$work/keystore"
"$keystore" create "$ks" >/dev/null

# RTPS ports of a domain (DDS-RTPS 9.6.1.1): 7400 + 250·domain + offsets below 250.
first=$((7400 + 250 * domain))
filter="udp portrange $first-$((first + 249))"
# An AV that departs after the warm-up, when control starts.
vehicle="$(python3 -c "
import re, sys
for vid, depart in re.findall(r'id=\"([^\"]+)\" type=\"av\" route=\"[^\"]*\" depart=\"([0-9.]+)\"', open(sys.argv[1]).read()):
    if 40 < float(depart) < 150: print(vid); break" "$work/suite/a0001/p20/routes.rou.xml")"
[ -n "$vehicle" ] || fail "no AV departs between 40 s and 150 s"

capture() {  # mode pcap: one episode, services over UDP only, captured on lo
  local mode="$1" pcap="$2"
  tshark -i lo -f "$filter" -w "$pcap" -q >"$work/tshark-$mode.log" 2>&1 &
  local tshark_pid=$!
  for _ in $(seq 100); do grep -q "Capturing on" "$work/tshark-$mode.log" && break; sleep 0.1; done
  grep -q "Capturing on" "$work/tshark-$mode.log" || fail "tshark did not start capturing"
  start_spat "spat-$mode"
  start_policy "policy-$mode" --spat-wait-ms 600000
  wait_for "$work/policy-$mode.log" "the SPaT service is up" 120 || fail "the $mode policy never matched the SPaT service"
  run_simulator "sim-$mode" "$work/$mode.csv" --deadline-ms 60000 || fail "the $mode simulator failed"
  stop_services
  sleep 0.5
  kill -INT "$tshark_pid"; wait "$tshark_pid" || true
}
occurrences() {  # pcap text -> how often the bytes of text appear in the captured packets
  python3 -c "import sys; print(open(sys.argv[1], 'rb').read().count(sys.argv[2].encode()))" "$1" "$2"
}
# Frames dissected as RTPS, and of those the ones with a secure submessage (SEC_BODY 0x30,
# SEC_PREFIX 0x31, SRTPS_PREFIX 0x33, SEC_POSTFIX 0x32, SRTPS_POSTFIX 0x34).
rtps_frames() { tshark -r "$1" -Y "rtps" -T fields -e frame.number 2>/dev/null | wc -l; }
secure_frames() { tshark -r "$1" -Y "rtps.sm.id == 0x30 || rtps.sm.id == 0x31 || rtps.sm.id == 0x32 || rtps.sm.id == 0x33 || rtps.sm.id == 0x34" -T fields -e frame.number 2>/dev/null | wc -l; }

t0=$(date +%s)
unset ECO_DDS_KEYSTORE
capture open "$work/open.pcapng"
export ECO_DDS_KEYSTORE="$ks"   # the one setting between the two runs
capture secure "$work/secure.pcapng"
unset ECO_DDS_KEYSTORE
echo "captured both runs in $(( $(date +%s) - t0 )) s (filter '$filter', vehicle '$vehicle')"

[ "$(column "$work/open.csv" trajectory_digest)" = "$(column "$work/secure.csv" trajectory_digest)" ] \
  || fail "open and secure runs over UDP differ"
open_hits=$(occurrences "$work/open.pcapng" "$vehicle")
secure_hits=$(occurrences "$work/secure.pcapng" "$vehicle")
name_open=$(occurrences "$work/open.pcapng" "nominal")
name_secure=$(occurrences "$work/secure.pcapng" "nominal")
open_rtps=$(rtps_frames "$work/open.pcapng"); secure_rtps=$(rtps_frames "$work/secure.pcapng")
open_sec=$(secure_frames "$work/open.pcapng"); secure_sec=$(secure_frames "$work/secure.pcapng")
echo "open:   $open_rtps RTPS frames ($open_sec with secure submessages); '$vehicle' $open_hits times, 'nominal' $name_open times"
echo "secure: $secure_rtps RTPS frames ($secure_sec with secure submessages); '$vehicle' $secure_hits times, 'nominal' $name_secure times"
[ "$open_rtps" -gt 1000 ] || fail "the open capture holds too little RTPS traffic"
[ "$secure_rtps" -gt 1000 ] || fail "the secure capture holds too little RTPS traffic"
[ "$open_hits" -gt 0 ] && [ "$name_open" -gt 0 ] || fail "the open capture does not show the plaintext"
[ "$open_sec" -eq 0 ] || fail "secure submessages in the open run"
[ "$secure_sec" -gt 1000 ] || fail "the secure capture has few secure submessages"
[ "$secure_hits" -eq 0 ] && [ "$name_secure" -eq 0 ] || fail "plaintext in the secure capture"
echo "dds security capture: all checks passed"
