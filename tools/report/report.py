#!/usr/bin/python3
"""The landing report: figures (PNG) drawn from the CSV outputs of `pinpoint eval`,
`pinpoint hil` and `pinpoint train`, and one Markdown page with the spec §8 table.

    report.py --out DIR --run LABEL=RUN_DIR [--run ...] [--train [LABEL=]TRAIN_CSV ...] [--frames DIR]

Every run folder holds episodes.csv and summary.json (and trajectories/ when flown with
--trajectories). Figures are written next to the report; each figure's data is the CSV
it was drawn from, named in the report. Uses Debian's python3-matplotlib only.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from atomic_file import save_figure_atomic, write_text_atomic  # noqa: E402

PAPER = {"label": "paper, GRU policy (spec §8)", "pos": (4.5, 1.2, 6.4), "vel": (9.19, 0.7, 10.1), "fuel": 141.1}


def fail(msg):
    print(f"report.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def read_csv(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")


def read_run(label, folder):
    summary_path = os.path.join(folder, "summary.json")
    try:
        with open(summary_path) as f:
            summary = json.load(f)
    except OSError:
        fail(f"{summary_path}: missing (the run did not complete)")
    except json.JSONDecodeError as e:
        fail(f"{summary_path}: not JSON ({e})")
    episodes = read_csv(os.path.join(folder, "episodes.csv"))
    for i, row in enumerate(episodes, start=2):
        for key in ("pos_err_m", "vel_err_ms", "fuel_kg", "success", "failure_axis"):
            if key not in row:
                fail(f"{folder}/episodes.csv:{i}: column '{key}' missing")
    trajectories = {}
    tdir = os.path.join(folder, "trajectories")
    if os.path.isdir(tdir):
        for name in sorted(os.listdir(tdir)):
            if name.endswith(".csv"):
                trajectories[name[:-4]] = read_csv(os.path.join(tdir, name))
    return {"label": label, "folder": folder, "summary": summary, "episodes": episodes, "trajectories": trajectories}


def save(fig, path):
    save_figure_atomic(fig, path)
    plt.close(fig)


def fig_trajectories(run, path, limit=12):
    names = list(run["trajectories"])[:limit]
    if not names:
        return None
    fig = plt.figure(figsize=(13, 9))
    ax3 = fig.add_subplot(2, 2, 1, projection="3d")
    axes = [fig.add_subplot(2, 2, k) for k in (2, 3, 4)]
    planes = [("x_m", "z_m", "downrange x [m]", "elevation z [m]"),
              ("y_m", "z_m", "crossrange y [m]", "elevation z [m]"),
              ("x_m", "y_m", "downrange x [m]", "crossrange y [m]")]
    for name in names:
        rows = run["trajectories"][name]
        x = [float(r["x_m"]) for r in rows]
        y = [float(r["y_m"]) for r in rows]
        z = [float(r["z_m"]) for r in rows]
        ax3.plot(x, y, z, lw=1)
        cols = {"x_m": x, "y_m": y, "z_m": z}
        for ax, (a, b, _, _) in zip(axes, planes):
            ax.plot(cols[a], cols[b], lw=1)
    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("z [m]")
    ax3.set_title(f"{run['label']}: {len(names)} test trajectories")
    for ax, (_, _, la, lb) in zip(axes, planes):
        ax.set_xlabel(la)
        ax.set_ylabel(lb)
        ax.grid(True, alpha=0.3)
        ax.plot([0], [0], "k*", ms=10)
    fig.tight_layout()
    save(fig, path)
    return path


def fig_terminal(runs, path):
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    for run in runs:
        pos = [float(r["pos_err_m"]) for r in run["episodes"]]
        vel = [float(r["vel_err_ms"]) for r in run["episodes"]]
        fail_mask = [int(r["failure_axis"]) >= 0 for r in run["episodes"]]
        axes[0].scatter([p for p, f in zip(pos, fail_mask) if not f], [v for v, f in zip(vel, fail_mask) if not f],
                        s=12, label=f"{run['label']} (no failure)")
        axes[0].scatter([p for p, f in zip(pos, fail_mask) if f], [v for v, f in zip(vel, fail_mask) if f],
                        s=12, marker="x", label=f"{run['label']} (engine failure)")
        axes[1].hist(pos, bins=30, alpha=0.5, label=run["label"])
        axes[2].hist(vel, bins=30, alpha=0.5, label=run["label"])
    axes[0].set_xscale("symlog", linthresh=0.01)
    axes[0].set_yscale("symlog", linthresh=0.01)
    axes[0].axvline(PAPER["pos"][0], color="k", ls=":", lw=1)
    axes[0].axhline(PAPER["vel"][0], color="k", ls=":", lw=1)
    axes[0].set_xlabel("terminal position error [m]")
    axes[0].set_ylabel("terminal velocity error [m/s]")
    axes[0].set_title("Monte Carlo terminal errors (dotted: paper means)")
    axes[0].legend(fontsize=7)
    axes[1].set_xlabel("terminal position error [m]")
    axes[1].set_ylabel("episodes")
    axes[2].set_xlabel("terminal velocity error [m/s]")
    for ax in axes[1:]:
        ax.set_yscale("log")
        ax.legend(fontsize=7)
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    save(fig, path)
    return path


def fig_learning(trains, path):
    """Learning curves (the paper's Figs. 6-7) of one or more training runs: LABEL=train.csv.
    Each run's training-episode means (stochastic policy) are drawn thin; when eval.csv sits
    beside train.csv its deterministic evaluations (policy mean) are drawn as markers."""
    fig, axes = plt.subplots(1, 3, figsize=(15, 4))
    keys = ["pos_err_mean_m", "vel_err_mean_mps", "mean_return"]
    labels = ["terminal position error mean [m]", "terminal velocity error mean [m/s]", "mean episode return"]
    drawn = False
    for n, (label, train_csv) in enumerate(trains):
        rows = read_csv(train_csv)
        if not rows:
            continue
        for k in ["episodes"] + keys:
            if k not in rows[0]:
                fail(f"{train_csv}: column '{k}' missing")
        color = f"C{n}"
        ep = [float(r["episodes"]) for r in rows]
        for ax, key in zip(axes, keys):
            ax.plot(ep, [float(r[key]) for r in rows], color=color, alpha=0.35, lw=0.8,
                    label=f"{label}, training (stochastic)")
        eval_csv = os.path.join(os.path.dirname(train_csv), "eval.csv")
        if os.path.exists(eval_csv):
            ev = read_csv(eval_csv)
            if ev:
                eep = [float(r["episodes"]) for r in ev]
                for ax, key in zip(axes[:2], keys[:2]):
                    ax.plot(eep, [float(r[key]) for r in ev], "o-", color=color, ms=2.5, lw=1.2,
                            label=f"{label}, evaluation (mean action)")
        drawn = True
    if not drawn:
        plt.close(fig)
        return None
    for ax, label in zip(axes, labels):
        ax.set_xlabel("training episodes")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].set_yscale("log")
    axes[1].set_yscale("log")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    save(fig, path)
    return path


def fig_aux(profiles, path):
    """What the image encoder reads from the frames: the position and velocity RMS error of a
    state head against the height above the target (LABEL=aux_profile.csv of `pinpoint
    diagnose`: the training's auxiliary head; or readout_profile.csv of `pinpoint readout`:
    the state read-out the flight module outputs), on log scales."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for n, (label, csv_path) in enumerate(profiles):
        rows = read_csv(csv_path)
        for k in ["z_lo_m", "pos_rmse_m", "vel_rmse_mps"]:
            if rows and k not in rows[0]:
                fail(f"{csv_path}: column '{k}' missing")
        z = [float(r["z_lo_m"]) + 50.0 for r in rows]
        axes[0].plot(z, [float(r["pos_rmse_m"]) for r in rows], "o-", color=f"C{n}", ms=3, label=label)
        axes[1].plot(z, [float(r["vel_rmse_mps"]) for r in rows], "o-", color=f"C{n}", ms=3, label=label)
    for ax, lab in zip(axes, ["state head position RMSE [m]", "state head velocity RMSE [m/s]"]):
        ax.set_xlabel("height above the target z [m] (100 m bins)")
        ax.set_ylabel(lab)
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    save(fig, path)
    return path


def fig_frames(frames_dir, path, limit=10):
    """The image strip (the paper's Fig. 4): the policy's frames, and under them the
    high-resolution companion frames of the same instants when frames_dir/companion/ has them."""
    names = sorted(n for n in os.listdir(frames_dir) if n.endswith(".png"))
    if not names:
        return None
    step = max(1, len(names) // limit)
    chosen = names[::step][:limit]
    comp_dir = os.path.join(frames_dir, "companion")
    rows = [frames_dir] + ([comp_dir] if all(os.path.exists(os.path.join(comp_dir, n)) for n in chosen) else [])
    fig, axes = plt.subplots(len(rows), len(chosen), figsize=(2 * len(chosen), 2.3 * len(rows)), squeeze=False)
    for r, folder in enumerate(rows):
        for c, n in enumerate(chosen):
            ax = axes[r][c]
            ax.imshow(plt.imread(os.path.join(folder, n)), cmap="gray", vmin=0, vmax=1, interpolation="nearest")
            if r == 0:
                ax.set_title(n[:-4], fontsize=7)
            ax.axis("off")
    fig.tight_layout()
    save(fig, path)
    return path


def ratio_on_landings(rows):
    """Mean fuel / fuel optimum over the landed episodes that have an optimum ('' if none)."""
    r = [float(x["fuel_ratio"]) for x in rows if x.get("fuel_ratio") and int(x["success"]) == 1]
    return f"{sum(r) / len(r):.3f}" if r else ""


def table(runs, optimal=None):
    lines = ["| guidance | pos mean | pos std | pos max | vel mean | vel std | vel max | fuel mean | fuel / optimum (landings) | success | N |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    if optimal:
        fuel = [float(r["fuel_opt_kg"]) for r in optimal if r["status"] == "optimal"]
        mean = f"{sum(fuel) / len(fuel):.1f} kg" if fuel else ""
        lines.append(f"| fuel optimum (knows the failure; {len(fuel)}/{len(optimal)} feasible) | | | | | | | {mean} | 1 | | {len(optimal)} |")
    for run in runs:
        s = run["summary"]
        p, v = s["pos_err_m"], s["vel_err_ms"]
        lines.append(f"| {run['label']} | {p['mean']:.2f} m | {p['std']:.2f} m | {p['max']:.2f} m | {v['mean']:.2f} m/s | "
                     f"{v['std']:.2f} m/s | {v['max']:.2f} m/s | {s['fuel_kg']['mean']:.1f} kg | "
                     f"{ratio_on_landings(run['episodes'])} | {100 * s['success_rate']:.0f} % | {s['episodes']} |")
    pp, pv = PAPER["pos"], PAPER["vel"]
    lines.append(f"| {PAPER['label']} | {pp[0]} m | {pp[1]} m | {pp[2]} m | {pv[0]} m/s | {pv[1]} m/s | {pv[2]} m/s | "
                 f"{PAPER['fuel']} kg | | | |")
    return "\n".join(lines)


def split_table(runs):
    """Terminal errors without engine failure and per failed axis, per run."""
    lines = ["| guidance | episodes | pos mean | pos max | vel mean | vel max | fuel / optimum (landings) | success |",
             "|---|---|---|---|---|---|---|---|"]
    groups = (("no failure", lambda r: int(r["failure_axis"]) < 0),
              ("engine failure", lambda r: int(r["failure_axis"]) >= 0),
              ("x-axis failure", lambda r: int(r["failure_axis"]) == 0),
              ("y-axis failure", lambda r: int(r["failure_axis"]) == 1),
              ("vertical (z) axis failure", lambda r: int(r["failure_axis"]) == 2))
    for run in runs:
        for name, keep in groups:
            rows = [r for r in run["episodes"] if keep(r)]
            if not rows:
                continue
            pos = sum(float(r["pos_err_m"]) for r in rows) / len(rows)
            vel = sum(float(r["vel_err_ms"]) for r in rows) / len(rows)
            ok = sum(int(r["success"]) for r in rows) / len(rows)
            pmax = max(float(r["pos_err_m"]) for r in rows)
            vmax = max(float(r["vel_err_ms"]) for r in rows)
            lines.append(f"| {run['label']}, {name} | {len(rows)} | {pos:.2f} m | {pmax:.2f} m | {vel:.2f} m/s | "
                         f"{vmax:.2f} m/s | {ratio_on_landings(rows)} | {100 * ok:.0f} % |")
    return "\n".join(lines)


def assurance_table(runs):
    """The runtime monitor's switches (docs/icd.md §12) of the runs flown with it (their
    episodes.csv has switch_step, -1 or empty without a switch), beside every run's landings."""
    if not any("switch_step" in (run["episodes"][0] if run["episodes"] else {}) for run in runs):
        return None
    lines = ["| guidance | monitor | episodes | switches | reasons | landed after a switch | landed |",
             "|---|---|---|---|---|---|---|"]
    for run in runs:
        rows = run["episodes"]
        landed = sum(int(r["success"]) for r in rows)
        if not rows or "switch_step" not in rows[0]:
            lines.append(f"| {run['label']} | off | {len(rows)} | | | | {100 * landed / max(1, len(rows)):.1f} % |")
            continue
        switched = [r for r in rows if r["switch_step"] not in ("", "-1")]
        reasons = {}
        for r in switched:
            for name in (r["switch_reason"] or "?").split("+"):
                reasons[name] = reasons.get(name, 0) + 1
        why = ", ".join(f"{k} {v}" for k, v in sorted(reasons.items())) or "none"
        after = sum(int(r["success"]) for r in switched)
        lines.append(f"| {run['label']} | on | {len(rows)} | {len(switched)} ({100 * len(switched) / len(rows):.1f} %) | "
                     f"{why} | {after} of {len(switched)} | {100 * landed / len(rows):.1f} % |")
    return "\n".join(lines)


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True, help="report folder (report.md and the PNGs)")
    ap.add_argument("--run", action="append", default=[], help="LABEL=RUN_DIR of a pinpoint eval/hil run")
    ap.add_argument("--train", action="append", default=[],
                    help="[LABEL=]train.csv of a training run (learning curves; eval.csv beside it is drawn too)")
    ap.add_argument("--frames", help="folder of camera frames (PNG) for the image strip")
    ap.add_argument("--aux", action="append", default=[],
                    help="LABEL=aux_profile.csv of `pinpoint diagnose` or readout_profile.csv of `pinpoint readout` "
                         "(state head error against altitude)")
    ap.add_argument("--optimal", help="optimal.csv of pinpoint optimal on the runs' scenarios (the optimum row)")
    ap.add_argument("--title", default="pinpoint landing report")
    ap.add_argument("--note", action="append", default=[], help="a paragraph for the report")
    args = ap.parse_args()
    if not args.run:
        fail("--run: at least one LABEL=RUN_DIR is needed")
    return args


def labelled_files(specs, option, what):
    """LABEL=FILE pairs of a repeated option, each file checked to exist."""
    pairs = []
    for spec in specs:
        if "=" not in spec:
            fail(f"{option}: '{spec}' is not LABEL={what}")
        label, path = spec.split("=", 1)
        if not os.path.exists(path):
            fail(f"{option}: {path}: no such file")
        pairs.append((label, path))
    return pairs


def figures_of(args, runs, out):
    """The report's figures, (caption, PNG path) in the order they appear."""
    figures = []
    for i, run in enumerate(runs):
        if run["trajectories"]:
            p = fig_trajectories(run, os.path.join(out, f"fig_trajectories_{i}.png"))
            figures.append((f"Trajectories, {run['label']} (from {run['folder']}/trajectories/)", p))
    figures.append(("Terminal errors (from the runs' episodes.csv)", fig_terminal(runs, os.path.join(out, "fig_terminal_errors.png"))))
    if args.train:
        trains = [tuple(t.split("=", 1)) if "=" in t else (os.path.basename(os.path.dirname(t)) or "run", t)
                  for t in args.train]
        for _, t in trains:
            if not os.path.exists(t):
                fail(f"--train: {t}: no such file")
        p = fig_learning(trains, os.path.join(out, "fig_learning_curves.png"))
        if p:
            figures.append((f"Learning curves (from {', '.join(t for _, t in trains)})", p))
    if args.aux:
        profiles = labelled_files(args.aux, "--aux", "aux_profile.csv")
        p = fig_aux(profiles, os.path.join(out, "fig_aux_error_vs_altitude.png"))
        figures.append((f"State head error against altitude (from {', '.join(c for _, c in profiles)})", p))
    if args.frames and os.path.isdir(args.frames):
        p = fig_frames(args.frames, os.path.join(out, "fig_image_strip.png"))
        if p:
            figures.append((f"Camera frames (from {args.frames})", p))
    return figures


def report_markdown(args, runs, figures):
    md = [f"# {args.title}", "", "Terminal errors at the z = 0 crossing over the same scenarios (spec §8 layout).", "",
          table(runs, read_csv(args.optimal) if args.optimal else None), "",
          "Fuel / optimum: each landed episode's fuel over the fuel-optimal descent of its scenario (pinpoint optimal: "
          "lossless convexification, knows the failure from the start), averaged.", "",
          "## Without engine failure and per failed axis", "", split_table(runs), ""]
    assurance = assurance_table(runs)
    if assurance:
        md += ["## Runtime assurance", "",
               "The flight executive's monitor and fallback (docs/icd.md §12): how often it took over, why, and "
               "the landings with it and without it on the same scenarios.", "", assurance, ""]
    for n in args.note:
        md += [n, ""]
    md += ["## Figures", ""]
    for caption, p in figures:
        md += [f"### {caption}", "", f"![{caption}]({os.path.basename(p)})", ""]
    md += ["## Runs", ""]
    for run in runs:
        md.append(f"- {run['label']}: `{run['folder']}` (seed {run['summary'].get('seed')}, "
                  f"guidance {run['summary'].get('guidance')}; configuration in config.toml, command in run.json)")
    return md


def main():
    args = parse_args()
    runs = []
    for spec in args.run:
        if "=" not in spec:
            fail(f"--run: '{spec}' is not LABEL=RUN_DIR")
        label, folder = spec.split("=", 1)
        runs.append(read_run(label, folder))
    os.makedirs(args.out, exist_ok=True)
    out = args.out
    md = report_markdown(args, runs, figures_of(args, runs, out))
    path = os.path.join(out, "report.md")
    write_text_atomic(path, "\n".join(md) + "\n")
    print(path)


if __name__ == "__main__":
    main()
