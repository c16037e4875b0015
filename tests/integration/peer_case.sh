#!/usr/bin/env bash
# deploy/peer_case.sh on the closest peer's own network (IntersectionZoo b21, ../shared): every
# method drives it, the vehicles the peer inserts upstream of the approach are measured (446 at
# 100 %, its whole route file), the approach's CO2 is a part of the trip's, and the all-human
# baseline drives with the peer's human drivers, not with the AVs' SUMO type.
set -euo pipefail
bin="$1"
src="$2"
peer="$src/../shared/data/peer-scenarios/intersectionzoo-b21"
[ -d "$peer" ] || { echo "SKIP: no peer scenario at $peer"; exit 77; }
# shellcheck source=scratch_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/scratch_lib.sh"

ECO_JOBS=2 "$src/deploy/peer_case.sh" "$bin" "$peer" "$work" >"$work/out.txt" 2>&1 ||
  { cat "$work/out.txt" >&2; fail "peer_case.sh exited non-zero"; }
cat "$work/out.txt"
grep -q "no finished trip" "$work/out.txt" && fail "a method finished no trip"
for method in nominal mrtl mtl; do
  [ "$(grep -c "^$method " "$work/out.txt")" -eq 4 ] ||
    fail "$method: not one row per penetration and baseline"
done
python3 - "$work" <<'PY' || fail "IDM's results on the peer network"
import csv, sys
rows = {r["penetration"]: r for r in csv.DictReader(open(sys.argv[1] + "/idm.csv"))}
assert set(rows) == {"0.2", "1"}, rows.keys()
# Of the 446 vehicles of the 100 % route file, those departing after the 25 s warm-up that
# finish within the 1000 s horizon.
assert 380 <= int(rows["1"]["vehicles_counted"]) <= 446, rows["1"]["vehicles_counted"]
for r in rows.values():
    assert 0 < float(r["approach_co2_g_per_veh"]) < float(r["co2_g_per_veh"]), r
humans = {r["penetration"]: r for r in csv.DictReader(open(sys.argv[1] + "/humans-idm.csv"))}
assert set(humans) == {"0.2", "1"}, humans.keys()
# At 100 % IDM drives the peer's AV type (SUMO's defaults, 2.6 m/s²); its human drivers
# accelerate at about 0.74 m/s², so the same departures take longer.
assert float(humans["1"]["mean_speed_m_s"]) < float(rows["1"]["mean_speed_m_s"]), humans["1"]
assert int(humans["1"]["vehicles_counted"]) > 0, humans["1"]
PY
echo "peer case: every method measured on the peer's network"
