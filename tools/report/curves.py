#!/usr/bin/env python3
"""Learning curves of several training runs side by side: the success rate and the mean
terminal position error of every deterministic evaluation (OUT/eval.csv of pinpoint
train) against the update, one line per run, coloured by arm.

    curves.py --out DIR/curves --run "GRU s1=runs/a/eval.csv" --run "feed-forward s1=runs/b/eval.csv"

Writes DIR/curves.csv (long form: run, arm, update, success_rate, pos_err_mean_m) and
DIR/curves.png, both atomically. The arm is the run label without its last word.
"""
import argparse
import csv
import os
import sys

from atomic_file import save_figure_atomic, write_atomic


def fail(msg):
    print(f"curves.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def read_eval(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    for k in ("update", "success_rate", "pos_err_mean_m"):
        if rows and k not in rows[0]:
            fail(f"{path}:1: column '{k}' missing")
    if not rows:
        fail(f"{path}: no evaluation rows")
    return [(int(r["update"]), float(r["success_rate"]), float(r["pos_err_mean_m"])) for r in rows]


def plot(runs, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    arms = sorted({label.rsplit(" ", 1)[0] for label, _ in runs})
    colours = {a: c for a, c in zip(arms, ("tab:blue", "tab:orange", "tab:green", "tab:red"))}
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    for label, rows in runs:
        c = colours[label.rsplit(" ", 1)[0]]
        style = "-" if label.endswith("1") else "--"
        a1.plot([r[0] for r in rows], [100 * r[1] for r in rows], style, color=c, label=label, lw=1)
        a2.semilogy([r[0] for r in rows], [max(r[2], 1e-2) for r in rows], style, color=c, label=label, lw=1)
    a1.set(xlabel="update", ylabel="landed (%), trainer's eval", title="success")
    a2.set(xlabel="update", ylabel="position error mean (m)", title="terminal position")
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3)
    a2.grid(alpha=0.3)
    fig.tight_layout()
    save_figure_atomic(fig, png)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", action="append", required=True, help="'ARM SEED=EVAL_CSV'")
    ap.add_argument("--out", required=True, help="output prefix (writes PREFIX.csv and PREFIX.png)")
    args = ap.parse_args()
    runs = []
    for spec in args.run:
        if "=" not in spec:
            fail(f"--run: '{spec}' is not LABEL=EVAL_CSV")
        label, path = spec.split("=", 1)
        runs.append((label, read_eval(path)))

    def write_csv(tmp):
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["run", "arm", "update", "success_rate", "pos_err_mean_m"])
            for label, rows in runs:
                for u, s, p in rows:
                    w.writerow([label, label.rsplit(" ", 1)[0], u, s, p])
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    write_atomic(args.out + ".csv", write_csv)
    plot(runs, args.out + ".png")
    print(f"curves.py: wrote {args.out}.csv and {args.out}.png ({len(runs)} runs)")


if __name__ == "__main__":
    main()
