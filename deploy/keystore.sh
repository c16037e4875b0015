#!/usr/bin/env bash
# The DDS Security keystore of the deployment (openssl only).
#
#   deploy/keystore.sh create DIR [--days N]   a new keystore in DIR (absent or empty); N days valid (365)
#   deploy/keystore.sh grants                  each enclave's publish and subscribe topics
#
# Layout (after ROS 2's SROS2; every name is fixed, so services find their files by enclave name):
#   DIR/public/identity_ca.cert.pem      signs every participant's identity certificate
#   DIR/public/permissions_ca.cert.pem   signs the governance and every permissions document
#   DIR/private/{identity_ca,permissions_ca}.key.pem   the CAs' keys (mode 600; never commit)
#   DIR/enclaves/governance.{xml,p7s}    domain rules: authenticated participants only, encrypted
#                                        discovery, liveliness and payloads (AES-GCM)
#   DIR/enclaves/NAME/cert.pem, key.pem  the enclave's identity (subject CN=NAME) and its key
#   DIR/enclaves/NAME/permissions.{xml,p7s}               what NAME may publish and subscribe
#   DIR/enclaves/NAME/{identity_ca.cert.pem,permissions_ca.cert.pem,governance.p7s}  links to the
#                                        shared files, so an enclave folder is complete by itself
#
# A participant finds its enclave from its name (eco-spat -> spat, eco-rollout-worker w1 ->
# rollout-worker); ECO_DDS_KEYSTORE=DIR switches the services to secure mode (see README).
set -euo pipefail

prog="keystore.sh"
die() { echo "$prog: $*" >&2; exit 1; }
usage() { sed -n '4,5p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }

# The grants: enclave | topics it publishes | topics it subscribes to. The topic names are those
# of libs/dds/topics.hpp (the dds_security test checks that they stay in step); each list is what
# the service's code creates writers and readers for, and nothing else.
grants=(
  "simulator|eco/sim/signal_controller eco/v2x/perception eco/v2x/vehicle_state eco/sim/clock eco/v2x/map eco/sim/episode|eco/control/command"
  "spat|eco/v2x/spat|eco/sim/signal_controller"
  "policy|eco/control/command|eco/v2x/perception eco/v2x/spat eco/train/weights"
  "emission-monitor|eco/fleet/emission_report eco/fleet/trip|eco/sim/episode eco/sim/clock eco/v2x/vehicle_state eco/v2x/spat eco/control/command"
  "trainer|eco/train/weights eco/train/task|eco/train/rollout eco/train/worker_status"
  "rollout-worker|eco/train/rollout eco/train/worker_status|eco/train/weights eco/train/task"
)
# Every DDS domain a service config accepts (dds.domain is 0..232).
domain_min=0
domain_max=232

xml_topics() {  # space-separated topics -> <topic> lines
  local t
  for t in $1; do printf '            <topic>%s</topic>\n' "$t"; done
}

governance_xml() {
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$domain_min</min><max>$domain_max</max></id_range></domains>
      <!-- A participant without a certificate of the identity CA is not matched at all. -->
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <!-- Submessages and payloads are protected per topic below; whole-message protection
           on top would encrypt the same bytes twice. -->
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
}

permissions_xml() {  # name publish subscribe not_before not_after
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$1">
      <subject_name>CN=$1</subject_name>
      <validity><not_before>$4</not_before><not_after>$5</not_after></validity>
      <allow_rule>
        <domains><id_range><min>$domain_min</min><max>$domain_max</max></id_range></domains>
        <publish>
          <topics>
$(xml_topics "$2")
          </topics>
        </publish>
        <subscribe>
          <topics>
$(xml_topics "$3")
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
}

# openssl with its chatter kept back: shown only when it fails, with what was being made.
ossl() {  # what args...
  local what="$1"; shift
  local log
  log="$(openssl "$@" 2>&1)" || { echo "$log" >&2; die "openssl failed making $what"; }
}

new_key() {  # file: an EC P-256 key (Fast DDS's PKI-DH takes ECDSA-SHA256 and RSA-2048)
  ossl "$1" genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1"
  chmod 600 "$1"
}

new_ca() {  # key cert subject days
  new_key "$1"
  ossl "$2" req -x509 -new -key "$1" -out "$2" -days "$4" -sha256 -subj "$3" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature"
}

sign_smime() {  # in out ca_cert ca_key
  ossl "$2" smime -sign -text -in "$1" -out "$2" -signer "$3" -inkey "$4"
}

create() {
  local dir="" days=365
  while [ $# -gt 0 ]; do
    case "$1" in
      --days)
        [ $# -ge 2 ] || die "--days needs a number of days"
        [[ "$2" =~ ^[1-9][0-9]{0,4}$ ]] || die "--days: '$2' is not a whole number of days (1..99999)"
        days="$2"; shift 2 ;;
      -*) die "unknown option '$1'" ;;
      *) [ -z "$dir" ] || die "one keystore folder only (got '$dir' and '$1')"; dir="$1"; shift ;;
    esac
  done
  [ -n "$dir" ] || usage
  command -v openssl >/dev/null || die "openssl is not installed (apt-get install openssl)"
  if [ -e "$dir" ]; then
    [ -d "$dir" ] || die "$dir exists and is not a folder"
    [ -z "$(ls -A "$dir")" ] || die "$dir is not empty: a keystore is only created in a new or empty folder"
  fi
  mkdir -p "$dir" || die "cannot create $dir"
  [ -w "$dir" ] || die "$dir is not writable"
  dir="$(cd "$dir" && pwd)"
  # Build beside the target and move into place, so a failure leaves no half-made keystore.
  local stage
  stage="$(mktemp -d "$dir/.staging.XXXXXX")"
  trap 'rm -rf "$stage"' EXIT
  umask 077
  mkdir -p "$stage/public" "$stage/private" "$stage/enclaves"

  new_ca "$stage/private/identity_ca.key.pem" "$stage/public/identity_ca.cert.pem" "/CN=eco-mrtl identity CA" "$days"
  new_ca "$stage/private/permissions_ca.key.pem" "$stage/public/permissions_ca.cert.pem" "/CN=eco-mrtl permissions CA" "$days"
  local pca="$stage/public/permissions_ca.cert.pem" pkey="$stage/private/permissions_ca.key.pem"
  local ica="$stage/public/identity_ca.cert.pem" ikey="$stage/private/identity_ca.key.pem"

  governance_xml >"$stage/enclaves/governance.xml"
  sign_smime "$stage/enclaves/governance.xml" "$stage/enclaves/governance.p7s" "$pca" "$pkey"

  # The permissions' validity is the certificates': from now for `days` days (UTC).
  local not_before not_after serial=1
  not_before="$(date -u +%Y-%m-%dT%H:%M:%S)"
  not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
  local g name pub sub e
  for g in "${grants[@]}"; do
    IFS='|' read -r name pub sub <<<"$g"
    e="$stage/enclaves/$name"
    mkdir -p "$e"
    new_key "$e/key.pem"
    ossl "$e/cert.pem" req -new -key "$e/key.pem" -subj "/CN=$name" -out "$e/cert.csr"
    serial=$((serial + 1))
    ossl "$e/cert.pem" x509 -req -in "$e/cert.csr" -CA "$ica" -CAkey "$ikey" -set_serial "$serial" \
      -days "$days" -sha256 -out "$e/cert.pem"
    rm -f "$e/cert.csr"
    permissions_xml "$name" "$pub" "$sub" "$not_before" "$not_after" >"$e/permissions.xml"
    sign_smime "$e/permissions.xml" "$e/permissions.p7s" "$pca" "$pkey"
    ln -s ../../public/identity_ca.cert.pem "$e/identity_ca.cert.pem"
    ln -s ../../public/permissions_ca.cert.pem "$e/permissions_ca.cert.pem"
    ln -s ../governance.p7s "$e/governance.p7s"
  done
  # Certificates and signed documents may be read by anyone; keys only by the owner.
  chmod -R go+rX "$stage/public" "$stage/enclaves"
  find "$stage" -name '*.key.pem' -o -name key.pem | xargs chmod 600
  chmod 700 "$stage/private"
  mv "$stage"/* "$dir"/
  rmdir "$stage"
  trap - EXIT
  echo "$prog: keystore in $dir: enclaves $(for g in "${grants[@]}"; do printf '%s ' "${g%%|*}"; done)(valid $days days)"
}

list_grants() {
  local g name pub sub
  for g in "${grants[@]}"; do
    IFS='|' read -r name pub sub <<<"$g"
    printf '%s\n  publishes:  %s\n  subscribes: %s\n' "$name" "$pub" "$sub"
  done
}

case "${1:-}" in
  create) shift; create "$@" ;;
  grants) list_grants ;;
  *) usage ;;
esac
