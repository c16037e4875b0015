#!/usr/bin/env python3
"""The all-human baseline of IntersectionZoo's routes, for deploy/peer_case.sh.

    peer_all_human_routes.py DRIVERS_ROUTES IN_ROUTES OUT_ROUTES

Writes IN_ROUTES with every vehicle given one of the peer's sampled human drivers: the vehicle
types `vType_human_*` of DRIVERS_ROUTES (the peer's 20 % route file, which holds one per human
vehicle), assigned in turn so that the result is the same on every run. Departures, lanes and
routes stay as they are.
"""
import sys
import xml.etree.ElementTree as ET


def main(drivers_file: str, routes_file: str, out_file: str) -> None:
    drivers = [t for t in ET.parse(drivers_file).getroot().findall("vType")
               if t.get("id", "").startswith("vType_human_")]
    if not drivers:
        sys.exit(f"peer_all_human_routes: no vType_human_* in {drivers_file}")
    tree = ET.parse(routes_file)
    root = tree.getroot()
    vehicles = root.findall("vehicle")
    if not vehicles:
        sys.exit(f"peer_all_human_routes: no vehicle in {routes_file}")
    # SUMO wants a vehicle's type defined before it: the new types go ahead of the first vehicle.
    first = list(root).index(vehicles[0])
    for k, vehicle in enumerate(vehicles):
        driver = dict(drivers[k % len(drivers)].attrib, id=f"human_all_{k}")
        root.insert(first + k, ET.Element("vType", driver))
        vehicle.set("type", driver["id"])
    tree.write(out_file)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
