#!/usr/bin/env bash
# Training across hosts: the trainer in one network namespace, two rollout workers in another,
# joined only by a veth pair, over the UDP profile (configs/dds/udp.xml); the workers find the
# trainer through Fast DDS's multicast discovery. The run must complete and give exactly the
# policy of the same run with local workers. Needs root (ip netns); exits 77 (skipped) otherwise.
set -euo pipefail
build="$1"
src="$2"
if [ "$(id -u)" -ne 0 ] || ! command -v ip > /dev/null; then
  echo "training_netns: needs root and iproute2 (ip netns); skipped"
  exit 77
fi
trainer="$build/services/trainer/eco-trainer"
worker="$build/services/trainer/eco-rollout-worker"
work="$(mktemp -d)"
tag="eco$$"
ns_t="${tag}t"
ns_w="${tag}w"
cleanup() {
  ip netns pids "$ns_w" 2> /dev/null | xargs -r kill -9 2> /dev/null || true
  ip netns pids "$ns_t" 2> /dev/null | xargs -r kill -9 2> /dev/null || true
  ip netns del "$ns_t" 2> /dev/null || true
  ip netns del "$ns_w" 2> /dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

ip netns add "$ns_t"
ip netns add "$ns_w"
ip link add "${tag}a" type veth peer name "${tag}b"
ip link set "${tag}a" netns "$ns_t"
ip link set "${tag}b" netns "$ns_w"
ip -n "$ns_t" addr add 10.213.7.1/24 dev "${tag}a"
ip -n "$ns_w" addr add 10.213.7.2/24 dev "${tag}b"
for ns in "$ns_t" "$ns_w"; do ip -n "$ns" link set lo up; done
ip -n "$ns_t" link set "${tag}a" up
ip -n "$ns_w" link set "${tag}b" up
# Discovery is multicast: route it over the veth.
ip -n "$ns_t" route add 224.0.0.0/4 dev "${tag}a"
ip -n "$ns_w" route add 224.0.0.0/4 dev "${tag}b"

"$build/services/scenarios/eco-scenarios" generate --suite "$src/tests/integration/data/tiny.yaml" \
  --out "$work/suite" --jobs 2 --quiet > /dev/null
sed "s|\.\./\.\./\.\./|$src/|" "$src/tests/integration/data/training-tiny.yaml" > "$work/tiny.yaml"
udp="$src/configs/dds/udp.xml"

echo "== reference: the same run with local workers on loopback"
"$trainer" --config "$work/tiny.yaml" --catalog "$work/suite/catalog.csv" --out "$work/local" \
  --domain $((216 + $$ % 16)) > "$work/local.log" 2>&1 || { cat "$work/local.log"; fail "local run"; }

echo "== trainer in $ns_t, two workers in $ns_w, UDP only"
for i in 0 1; do
  ip netns exec "$ns_w" "$worker" --config "$work/tiny.yaml" --worker-id "remote-$i" \
    --profiles "$udp" --domain 7 > "$work/worker-$i.log" 2>&1 &
done
timeout 120 ip netns exec "$ns_t" "$trainer" --config "$work/tiny.yaml" \
  --catalog "$work/suite/catalog.csv" --out "$work/remote" --local-workers 0 --profiles "$udp" \
  --domain 7 > "$work/remote.log" 2>&1 || { cat "$work/remote.log" "$work"/worker-*.log; fail "remote run"; }
cat "$work/remote.log"
grep -q 'worker remote-0 joined' "$work/remote.log" || grep -q 'worker remote-1 joined' "$work/remote.log" ||
  fail "no remote worker joined"
grep -q 'started local worker' "$work/remote.log" && fail "the trainer started local workers"
cmp "$work/local/policy.eco" "$work/remote/policy.eco" || fail "remote workers changed the result"
echo "training_netns: trainer and workers in separate namespaces, same policy as local"
