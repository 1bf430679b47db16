#!/usr/bin/env python3
"""Where along the descent a flown law parts from the law shadowing it: the student's
commands against its teacher's, on the student's own states (what DAgger labels).

Reads the OUT folder of `pinpoint eval --guidance policy ... --shadow TEACHER --out OUT`
(episodes.csv, trajectories/episode_<id>.csv, shadow/episode_<id>.csv) and bins every
guidance step by the height above the target. Per group of episodes (no failure, lateral
failure, vertical failure landed, vertical failure missed) and height band it gives the
mean signed vertical gap (flown minus shadow, N: negative = the student thrusts up less
than its teacher would), its mean magnitude and the mean horizontal gap. Writes
imitation_gap.csv and imitation_gap.png into OUT (or --to DIR), atomically, and prints
the table.

  /usr/bin/python3 tools/report/imitation_gap.py OUT [--to DIR]
"""
import argparse
import csv
import math
import os
import sys

from atomic_file import save_figure_atomic, write_atomic

EDGES = [0.0, 5.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 2000.0, math.inf]
GROUPS = ["no failure", "lateral failure", "vertical, landed", "vertical, missed"]


def fail(msg):
    sys.exit(f"imitation_gap: {msg}")


def read_csv(path, columns):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    for k in columns:
        if rows and k not in rows[0]:
            fail(f"{path}:1: column '{k}' missing")
    return rows


def group_of(e):
    axis = e["failure_axis"]
    if axis == "-1":
        return "no failure"
    if axis in ("0", "1"):
        return "lateral failure"
    return "vertical, landed" if e["success"] == "1" else "vertical, missed"


def band_of(z):
    for k in range(len(EDGES) - 1):
        if z < EDGES[k + 1]:
            return k
    return len(EDGES) - 2


def episode_steps(out, eid):
    """(z, dz, dh) per guidance step: flown minus shadow command, N."""
    traj = read_csv(os.path.join(out, "trajectories", f"episode_{eid}.csv"), ["t_s", "z_m", "tcmd_x_n"])
    path = os.path.join(out, "shadow", f"episode_{eid}.csv")
    if not os.path.exists(path):
        fail(f"{path} is missing: run pinpoint eval with --shadow")
    shadow = read_csv(path, ["t_s", "shadow_x_n", "shadow_y_n", "shadow_z_n"])
    if len(shadow) + 1 != len(traj):
        fail(f"{path}: {len(shadow)} rows, but the trajectory has {len(traj)} (one more, the terminal state, expected)")
    steps = []
    for k, (t, s) in enumerate(zip(traj, shadow)):
        if abs(float(t["t_s"]) - float(s["t_s"])) > 1e-6:
            fail(f"{path}:{k + 2}: t_s {s['t_s']} is not the trajectory's {t['t_s']}")
        dx = float(t["tcmd_x_n"]) - float(s["shadow_x_n"])
        dy = float(t["tcmd_y_n"]) - float(s["shadow_y_n"])
        dz = float(t["tcmd_z_n"]) - float(s["shadow_z_n"])
        steps.append((float(t["z_m"]), dz, math.hypot(dx, dy)))
    return steps


def table(out):
    eps = read_csv(os.path.join(out, "episodes.csv"), ["id", "failure_axis", "success"])
    acc = {}  # (group, band) -> [episodes set, steps, sum dz, sum |dz|, sum dh]
    for e in eps:
        g = group_of(e)
        for z, dz, dh in episode_steps(out, e["id"]):
            a = acc.setdefault((g, band_of(z)), [set(), 0, 0.0, 0.0, 0.0])
            a[0].add(e["id"])
            a[1] += 1
            a[2] += dz
            a[3] += abs(dz)
            a[4] += dh
    rows = []
    for g in GROUPS:
        for b in range(len(EDGES) - 2, -1, -1):
            if (g, b) in acc:
                a = acc[(g, b)]
                rows.append([g, EDGES[b], EDGES[b + 1], len(a[0]), a[1], a[2] / a[1], a[3] / a[1], a[4] / a[1]])
    return rows


def write_csv(rows, path):
    def w(tmp):
        with open(tmp, "w", newline="") as f:
            c = csv.writer(f)
            c.writerow(["group", "z_lo_m", "z_hi_m", "episodes", "steps", "z_gap_mean_n", "z_gap_abs_mean_n",
                        "h_gap_mean_n"])
            for r in rows:
                c.writerow(r[:5] + [f"{x:.2f}" for x in r[5:]])
    write_atomic(path, w)


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    for g in GROUPS:
        rs = [r for r in rows if r[0] == g]
        if not rs:
            continue
        mid = [math.sqrt(max(r[1], 1.0) * (r[2] if math.isfinite(r[2]) else 2 * r[1])) for r in rs]
        a1.semilogx(mid, [r[5] for r in rs], "o-", label=g, lw=1)
        a2.semilogx(mid, [r[7] for r in rs], "o-", label=g, lw=1)
    a1.axhline(0.0, color="k", lw=0.5)
    a1.set(xlabel="height above the target (m)", ylabel="vertical command, flown - shadow (N)",
           title="signed vertical gap")
    a2.set(xlabel="height above the target (m)", ylabel="|horizontal gap| (N)", title="horizontal gap")
    for a in (a1, a2):
        a.invert_xaxis()
        a.grid(alpha=0.3)
    a1.legend(fontsize=8)
    fig.tight_layout()
    save_figure_atomic(fig, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out", help="the OUT folder of pinpoint eval --shadow")
    ap.add_argument("--to", help="folder for imitation_gap.csv and .png (default: OUT)")
    a = ap.parse_args()
    rows = table(a.out)
    to = a.to or a.out
    os.makedirs(to, exist_ok=True)
    write_csv(rows, os.path.join(to, "imitation_gap.csv"))
    plot(rows, os.path.join(to, "imitation_gap.png"))
    print(f"flown - shadow, {a.out}:")
    print(f"  {'group':<17} {'height (m)':>12} {'ep':>4} {'steps':>6} {'dz mean':>8} {'|dz|':>7} {'|dh|':>7}")
    for r in rows:
        hi = "inf" if not math.isfinite(r[2]) else f"{r[2]:g}"
        print(f"  {r[0]:<17} {r[1]:>5g}-{hi:<6} {r[3]:>4} {r[4]:>6} {r[5]:>8.1f} {r[6]:>7.1f} {r[7]:>7.1f}")
    print(f"imitation_gap: wrote {os.path.join(to, 'imitation_gap.csv')} and imitation_gap.png")


if __name__ == "__main__":
    main()
