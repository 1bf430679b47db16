#!/usr/bin/env python3
"""Draws the figure of a `pinpoint sweep`: SWEEP.csv -> PNG.

Two swept parameters: three heat maps (landed share, mean position error, mean velocity
error), each cell annotated with its value. One parameter: the same three as curves.
Several sweeps (e.g. the policy and the TRN baseline over the same grid) side by side:
  sweep.py A/sweep.csv [B/sweep.csv ...] OUT.png [--labels "policy,TRN"]
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from atomic_file import save_figure_atomic  # noqa: E402

METRICS = [
    ("success_rate", "landed (r < 5 m, v < 2 m/s)", "RdYlGn", (0.0, 1.0)),
    ("pos_err_mean_m", "position error, mean [m]", "viridis_r", None),
    ("vel_err_mean_mps", "velocity error, mean [m/s]", "viridis_r", None),
]


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"sweep.py: {path}: no cells")
    return rows


def values(rows, k):
    seen = []
    for r in rows:
        if r[f"value_{k}"] not in seen:
            seen.append(r[f"value_{k}"])
    return seen


def heat(ax, rows, metric, cmap, vrange):
    xs, ys = values(rows, 2), values(rows, 1)
    grid = [[float("nan")] * len(xs) for _ in ys]
    for r in rows:
        grid[ys.index(r["value_1"])][xs.index(r["value_2"])] = float(r[metric])
    finite = [v for row in grid for v in row if v == v]
    lo, hi = vrange if vrange else (0.0, max(finite + [1e-9]))
    # Errors span decades (centimetres to kilometres): a log scale keeps both readable.
    norm = None
    if not vrange and min(finite) > 0 and hi / max(min(finite), 1e-9) > 100:
        norm = matplotlib.colors.LogNorm(vmin=min(finite), vmax=hi)
    im = ax.imshow(grid, cmap=cmap, origin="lower", aspect="auto", norm=norm,
                   vmin=None if norm else lo, vmax=None if norm else hi)
    for i, row in enumerate(grid):
        for j, v in enumerate(row):
            text = f"{100 * v:.0f}%" if metric == "success_rate" else (f"{v:.2g}" if v < 10 else f"{v:.0f}")
            ax.text(j, i, text, ha="center", va="center", fontsize=8, color="black")
    ax.set_xticks(range(len(xs)), xs)
    ax.set_yticks(range(len(ys)), ys)
    ax.set_xlabel(rows[0]["param_2"])
    ax.set_ylabel(rows[0]["param_1"])
    plt.colorbar(im, ax=ax, fraction=0.046)


def curve(ax, rows, metric, label):
    xs = [float(r["value_1"]) for r in rows]
    ax.plot(xs, [float(r[metric]) for r in rows], "o-", label=label)
    ax.set_xlabel(rows[0]["param_1"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("files", nargs="+", help="sweep.csv files, then the output PNG")
    ap.add_argument("--labels", default="", help="comma-separated labels of the sweeps")
    a = ap.parse_args()
    if len(a.files) < 2:
        sys.exit("sweep.py: give SWEEP.csv [...] OUT.png")
    sweeps, out = [read(p) for p in a.files[:-1]], a.files[-1]
    labels = a.labels.split(",") if a.labels else [p for p in a.files[:-1]]
    two_d = "param_2" in sweeps[0][0]
    if two_d:
        fig, axes = plt.subplots(len(sweeps), 3, figsize=(16, 4.2 * len(sweeps)), squeeze=False)
        for s, (rows, label) in enumerate(zip(sweeps, labels)):
            for m, (metric, title, cmap, vrange) in enumerate(METRICS):
                heat(axes[s][m], rows, metric, cmap, vrange)
                axes[s][m].set_title(f"{label}: {title}", fontsize=9)
    else:
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.2), squeeze=False)
        for rows, label in zip(sweeps, labels):
            for m, (metric, title, _, _) in enumerate(METRICS):
                curve(axes[0][m], rows, metric, label)
                axes[0][m].set_title(title, fontsize=9)
        for m in (1, 2):
            axes[0][m].set_yscale("log")
        axes[0][0].set_ylim(-0.02, 1.02)
        axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    save_figure_atomic(fig, out)
    print(f"sweep.py: wrote {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
