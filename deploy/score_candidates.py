#!/usr/bin/env python3
"""Scores a training run's candidate policies for deploy/select_policy.sh.

    deploy/score_candidates.py WORK_DIR RUN_DIR POLICY...

WORK_DIR holds eco-eval's results on the selection scenarios: idm.csv, and NAME.csv for each
POLICY (NAME.eco). Per candidate: the mean over scenarios of the change in CO2 per vehicle, mean
speed and throughput against IDM on the same scenario (scenarios where either counted no vehicle
left out), with the standard error of the CO2 mean; and its CO2 change minus the winner's,
paired scenario by scenario, with that difference's standard error, which says whether the
winner is ahead by more than the scenarios' noise.

The winner is the candidate with the lowest mean CO2 change among those that keep IDM's flow:
mean speed and throughput changes not below zero, as the trained policies must show on the test
split. CO2 per vehicle counts the vehicles that finished, so a policy that holds traffic back has
its few, clean finishers counted and looks cleaner for it; ranked by CO2 alone such a policy wins.
Where no candidate keeps IDM's flow, the one with the highest throughput wins (the least traffic
held back), and the log says so. Writes RUN_DIR/selection.csv and copies the winner to
RUN_DIR/selected.eco.
"""
import csv
import math
import os
import shutil
import statistics
import sys

COLUMNS = ("scenario_id", "seed", "vehicles_counted", "co2_g_per_veh", "mean_speed_m_s",
           "throughput_veh")


def fail(message):
    sys.exit(f"score_candidates: {message}")


def load(path):
    """eco-eval's rows by (scenario, seed), refusing a file that lacks a column or repeats a row."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
            if missing:
                fail(f"{path}: no column {', '.join(missing)}")
            rows = {}
            for line, r in enumerate(reader, start=2):
                key = (r["scenario_id"], r["seed"])
                if key in rows:
                    fail(f"{path}:{line}: {key[0]} seed {key[1]} a second time")
                try:
                    rows[key] = {c: float(r[c]) for c in COLUMNS[2:]}
                except ValueError:
                    fail(f"{path}:{line}: a value of {', '.join(COLUMNS[2:])} is not a number")
            return rows
    except OSError as e:
        fail(f"{path}: {e.strerror}")


def standard_error(values):
    return statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else math.nan


def keeps_idm_flow(candidate):
    return candidate["speed"] >= 0 and candidate["throughput"] >= 0


def choose(candidates):
    """The winner (module docstring)."""
    keeping = [c for c in candidates if keeps_idm_flow(c)]
    if keeping:
        return min(keeping, key=lambda c: c["co2_mean"])
    return max(candidates, key=lambda c: c["throughput"])


def main(argv):
    if len(argv) < 3:
        fail("usage: score_candidates.py WORK_DIR RUN_DIR POLICY...")
    work, run_dir, policies = argv[0], argv[1], argv[2:]
    idm_file = os.path.join(work, "idm.csv")
    idm = load(idm_file)
    if not idm:
        fail(f"{idm_file}: no scenario")
    candidates = []
    for policy in policies:
        name = os.path.basename(policy)[: -len(".eco")]
        path = os.path.join(work, name + ".csv")
        rows = load(path)
        if rows.keys() != idm.keys():
            fail(f"{path}: not the scenarios of {idm_file} "
                 f"({len(rows.keys() - idm.keys())} extra, {len(idm.keys() - rows.keys())} missing)")
        kept = [k for k in idm if idm[k]["vehicles_counted"] > 0 and rows[k]["vehicles_counted"] > 0]
        if not kept:
            fail(f"{path}: no scenario where both it and IDM counted a vehicle")

        change = {column: {k: 100 * (rows[k][column] / idm[k][column] - 1) for k in kept}
                  for column in COLUMNS[3:]}
        co2 = change["co2_g_per_veh"]
        candidates.append({
            "name": name, "policy": policy, "co2": co2,
            "co2_mean": statistics.fmean(co2.values()),
            "co2_se": standard_error(list(co2.values())),
            "speed": statistics.fmean(change["mean_speed_m_s"].values()),
            "throughput": statistics.fmean(change["throughput_veh"].values()),
        })
    best = choose(candidates)
    if not keeps_idm_flow(best):
        print("select_policy: no candidate keeps IDM's mean speed and throughput; the one with the "
              "highest throughput wins", file=sys.stderr)
    with open(os.path.join(run_dir, "selection.csv"), "w") as f:
        f.write("candidate,scenarios,co2_change_pct,co2_change_se_pct,speed_change_pct,"
                "throughput_change_pct,co2_minus_selected_pct,co2_minus_selected_se_pct,"
                "keeps_idm_flow,selected\n")
        for c in candidates:
            both = [k for k in c["co2"] if k in best["co2"]]
            gap = [c["co2"][k] - best["co2"][k] for k in both]
            gap_mean = statistics.fmean(gap) if gap else math.nan
            gap_se = standard_error(gap) if gap else math.nan
            f.write(f"{c['name']},{len(c['co2'])},{c['co2_mean']:.4f},{c['co2_se']:.4f},"
                    f"{c['speed']:.4f},{c['throughput']:.4f},{gap_mean:.4f},{gap_se:.4f},"
                    f"{int(keeps_idm_flow(c))},{int(c is best)}\n")
            print(f"select_policy: {c['name']:12s} CO2 {c['co2_mean']:+.2f} ± {c['co2_se']:.2f} %  "
                  f"speed {c['speed']:+.2f} %  throughput {c['throughput']:+.2f} % vs IDM;  "
                  f"CO2 {gap_mean:+.2f} ± {gap_se:.2f} points vs {best['name']}", file=sys.stderr)
    shutil.copyfile(best["policy"], os.path.join(run_dir, "selected.eco"))
    print(f"select_policy: {best['name']} selected -> {os.path.join(run_dir, 'selected.eco')}",
          file=sys.stderr)


if __name__ == "__main__":
    main(sys.argv[1:])
