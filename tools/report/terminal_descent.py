#!/usr/bin/env python3
"""The last metres of a batch of landings: how long and how much propellant below a
height, and the vertical speed at the crossing.

Reads the OUT folder of `pinpoint eval ... --trajectories --out OUT` (episodes.csv and
trajectories/episode_<id>.csv) and prints one line per group of episodes (all, without
a failure, vertical failures): medians and means of the time and propellant spent below
--below metres (default 5, where the reward field and the terminal hold switch) and of
the vertical speed at the z = 0 crossing.

  /usr/bin/python3 tools/report/terminal_descent.py OUT [--below 5]
"""
import argparse
import csv
import os
import statistics
import sys


def last_metres(path, below):
    """(seconds below, kg below, vz at the end) of one trajectory file."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no rows")
    start = next((r for r in rows if float(r["z_m"]) < below), rows[-1])
    end = rows[-1]
    return (float(end["t_s"]) - float(start["t_s"]), float(start["m_kg"]) - float(end["m_kg"]), float(end["vz_mps"]))


def summary(name, rows):
    if not rows:
        return f"{name}: no episodes"
    cols = list(zip(*rows))
    med = [statistics.median(c) for c in cols]
    mean = [statistics.mean(c) for c in cols]
    return (f"{name} ({len(rows)}): below the height {med[0]:.1f} s median / {mean[0]:.1f} s mean, "
            f"{med[1]:.2f} kg / {mean[1]:.2f} kg; vz at the crossing {med[2]:.2f} m/s median / {mean[2]:.2f} m/s mean")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out", help="the OUT folder of pinpoint eval --trajectories")
    ap.add_argument("--below", type=float, default=5.0, help="height above the target, m (default 5)")
    a = ap.parse_args()
    episodes = os.path.join(a.out, "episodes.csv")
    try:
        with open(episodes, newline="") as f:
            eps = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"terminal_descent: {episodes}: {e.strerror}")
    groups = {"all": [], "no failure": [], "vertical failure": []}
    for e in eps:
        path = os.path.join(a.out, "trajectories", f"episode_{e['id']}.csv")
        if not os.path.exists(path):
            sys.exit(f"terminal_descent: {path} is missing: run pinpoint eval with --trajectories")
        x = last_metres(path, a.below)
        groups["all"].append(x)
        if e["failure_axis"] == "-1":
            groups["no failure"].append(x)
        elif e["failure_axis"] == "2":
            groups["vertical failure"].append(x)
    print(f"below {a.below:g} m, {a.out}:")
    for name, rows in groups.items():
        print("  " + summary(name, rows))


if __name__ == "__main__":
    main()
