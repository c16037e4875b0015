#!/usr/bin/env bash
# Benchmark: the training rollout path (SUMO + perception + SPaT + the 3×128 actor sampling every
# AV's action + rewards) against plain `sumo` on the same files with the same options, on
#   (a) the closest peer's network and routes (IntersectionZoo "21", ../shared/data/peer-scenarios),
#       beside the peer's own measured environment speed (its README: 159 / 89 env steps/s);
#   (b) the first scenarios of a generated suite (default: out/scenarios/smoke).
#   tests/bench/rollout_bench.sh BUILD_DIR [CATALOG]
set -euo pipefail
build="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
catalog="${2:-$root/out/scenarios/smoke/catalog.csv}"
peer="$root/../shared/data/peer-scenarios/intersectionzoo-b21"
worker="$build/services/trainer/eco-rollout-worker"
config="$root/configs/training/mrtl-p20.yaml"
episodes="${ECO_BENCH_EPISODES:-3}"

# Plain SUMO: warm-up 25 s + 1000 s like the rollout episodes, the evaluator's fixed options.
plain() {  # net routes → vehicle-updates/s and steps/s over $episodes runs
  python3 - "$1" "$2" "$episodes" <<'PY'
import subprocess, sys, time, tempfile, os, xml.etree.ElementTree as ET
net, routes, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
updates = steps = 0
wall = 0.0
for seed in range(1, n + 1):
    out = tempfile.NamedTemporaryFile(suffix=".xml", delete=False).name
    t = time.time()
    subprocess.run(["sumo", "-n", net, "-r", routes, "--seed", str(seed), "--begin", "0",
                    "--end", "1025", "--step-length", "0.5", "--time-to-teleport", "-1",
                    "--collision.action", "warn", "--collision.check-junctions", "true",
                    "--xml-validation", "never", "--no-step-log", "true", "--no-warnings", "true",
                    "--duration-log.disable", "true", "--summary-output", out], check=True)
    wall += time.time() - t
    for s in ET.parse(out).getroot():
        updates += int(s.get("running")); steps += 1
    os.unlink(out)
print(f"{updates / wall:.0f} {steps / wall:.0f}")
PY
}

report() {  # label net routes av_type [peer_steps_per_s]
  local label="$1" net="$2" routes="$3" av="$4" peer_steps="${5:-}"
  local line
  line="$("$worker" --config "$config" --bench --net "$net" --routes "$routes" --av-type "$av" \
    --episodes "$episodes" | tail -1)"
  read -r plain_updates plain_steps < <(plain "$net" "$routes")
  local steps decisions updates
  steps="$(awk '{print $3}' <<<"$line")"
  decisions="$(awk '{print $6}' <<<"$line")"
  updates="$(awk '{print $8}' <<<"$line")"
  printf '%-22s rollout: %6s env steps/s %7s AV decisions/s %8s vehicle-updates/s | plain sumo: %6s steps/s %8s vehicle-updates/s | rollout/plain %.2f' \
    "$label" "$steps" "$decisions" "$updates" "$plain_steps" "$plain_updates" \
    "$(python3 -c "print($updates / $plain_updates)")"
  [ -n "$peer_steps" ] && printf ' | vs peer (%s env steps/s): %.1fx' "$peer_steps" \
    "$(python3 -c "print($steps / $peer_steps)")"
  printf '\n'
}

echo "rollout bench: $episodes episodes each, 1000 s + 25 s warm-up, actor 3x128 (untrained weights)"
if [ -d "$peer" ]; then
  report "peer b21 p0.2" "$peer/p0.2-seed0/net.net.xml" "$peer/p0.2-seed0/routes.rou.xml" rl 159
  report "peer b21 p1.0" "$peer/p1.0-seed0/net.net.xml" "$peer/p1.0-seed0/routes.rou.xml" rl 89
fi
if [ -f "$catalog" ]; then
  base="$(dirname "$catalog")"
  python3 - "$catalog" <<'PY' | while read -r id net routes; do report "$id" "$base/$net" "$base/$routes" av; done
import csv, sys
for row in list(csv.DictReader(open(sys.argv[1])))[:4]:
    print(row["scenario_id"], row["net_file"], row["route_file"])
PY
fi
