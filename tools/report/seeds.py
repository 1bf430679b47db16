#!/usr/bin/env python3
"""The meta-learning ablation across seeds: for each arm (several eval runs of the same
configuration with different training seeds), the success rate, the mean terminal
errors and the fuel (mean, and the mean ratio to the optimum over the landings when the
eval solved the optimum) per failure group, as the mean and the spread (population std)
over its seeds.

    seeds.py --out ablation.md --arm "GRU=run1,run2,run3" --arm "feed-forward=run4,run5,run6"

Writes the Markdown table to --out (atomically) and prints it.
"""
import argparse
import csv
import os
import statistics
import sys

from atomic_file import write_text_atomic

GROUPS = (("all", lambda a: True), ("no failure", lambda a: a < 0), ("x-axis failure", lambda a: a == 0),
          ("y-axis failure", lambda a: a == 1), ("vertical (z) failure", lambda a: a == 2))


def fail(msg):
    print(f"seeds.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def episodes(folder):
    path = os.path.join(folder, "episodes.csv")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    for i, r in enumerate(rows, start=2):
        for k in ("failure_axis", "success", "pos_err_m", "vel_err_ms", "fuel_kg"):
            if k not in r:
                fail(f"{path}:{i}: column '{k}' missing")
    return rows


def spread(values, fmt):
    m = statistics.fmean(values)
    s = statistics.pstdev(values) if len(values) > 1 else 0.0
    return f"{fmt.format(m)} ± {fmt.format(s)}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--arm", action="append", required=True, help="LABEL=RUN_DIR,RUN_DIR,... (one run per seed)")
    ap.add_argument("--out", required=True, help="Markdown file to write")
    args = ap.parse_args()
    lines = ["| arm | group | seeds | episodes per seed | success | pos mean | vel mean | fuel mean | fuel / optimum (landed) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for spec in args.arm:
        if "=" not in spec:
            fail(f"--arm: '{spec}' is not LABEL=RUN_DIR,...")
        label, folders = spec.split("=", 1)
        runs = [episodes(f) for f in folders.split(",") if f]
        for name, keep in GROUPS:
            succ, pos, vel, fuel, ratio, n = [], [], [], [], [], 0
            for rows in runs:
                sel = [r for r in rows if keep(int(r["failure_axis"]))]
                if not sel:
                    continue
                n = len(sel)
                succ.append(100.0 * sum(int(r["success"]) for r in sel) / len(sel))
                pos.append(statistics.fmean(float(r["pos_err_m"]) for r in sel))
                vel.append(statistics.fmean(float(r["vel_err_ms"]) for r in sel))
                fuel.append(statistics.fmean(float(r["fuel_kg"]) for r in sel))
                landed = [float(r["fuel_ratio"]) for r in sel if r.get("fuel_ratio") not in (None, "", "nan")
                          and int(r["success"]) == 1]
                if landed:
                    ratio.append(statistics.fmean(landed))
            if succ:
                lines.append(f"| {label} | {name} | {len(succ)} | {n} | {spread(succ, '{:.1f}')} % | "
                             f"{spread(pos, '{:.2f}')} m | {spread(vel, '{:.2f}')} m/s | {spread(fuel, '{:.1f}')} kg | "
                             f"{spread(ratio, '{:.3f}') if len(ratio) == len(succ) else 'n/a'} |")
    text = "\n".join(lines) + "\n"
    out_dir = os.path.dirname(os.path.abspath(args.out))
    os.makedirs(out_dir, exist_ok=True)
    write_text_atomic(args.out, text)
    print(text, end="")


if __name__ == "__main__":
    main()
