# The same bits as the command line: a Python loop flying the flight module (the shipped
# weights) in Env over episodes 0..19 of seed 1 reproduces `pinpoint eval --guidance
# policy --episodes 20 --seed 1` episode for episode, every column of its episodes.csv
# exactly (the CSV prints the shortest text that reads back as the same double); and so
# for the fixed-point twin and for ZEM/ZEV on the true state over a few episodes.
import csv
import pathlib
import subprocess

import numpy as np
import pytest

import pinpoint


# A recorded policy that uses the context (weight format 4): the sun direction must reach
# the flight module from Python's obs as it does from the command line.
CONTEXT_CHECKPOINT = pathlib.Path(__file__).resolve().parents[2] / "docs/results/runs/image_context/best.bin"


def eval_csv(pinpoint_bin, out_dir, guidance, arith, episodes, seed, weights=None):
    out = out_dir / f"eval_{guidance}_{arith}_{episodes}_{seed}_{'w' if weights else 'shipped'}"
    cmd = [pinpoint_bin, "eval", "--guidance", guidance, "--episodes", str(episodes), "--seed", str(seed),
           "--optimal", "none", "--threads", "2", "--out", str(out)]
    if guidance == "policy":
        cmd += ["--arith", arith]
    if weights is not None:
        cmd += ["--weights", str(weights)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(out / "episodes.csv", newline="") as f:
        return list(csv.DictReader(f))


def fly_in_python(guidance, episodes, seed):
    env = pinpoint.Env(seed=seed)
    records = []
    for _ in range(episodes):
        obs, info = env.reset()
        guidance.reset(info["scenario"])
        while True:
            thrust, _ = guidance.step(obs, info if guidance.flies_truth else None)
            obs, _, terminated, truncated, info = env.step(thrust)
            if terminated or truncated:
                break
        records.append(info["record"] | {"scenario": info["scenario"]})
    return records


def assert_same(rows, records):
    assert len(rows) == len(records)
    for row, rec in zip(rows, records):
        s = rec["scenario"]
        assert int(row["id"]) == s["id"] == rec["episode"]
        assert [float(row[k]) for k in ("x", "y", "z")] == list(s["r0_m"])
        assert [float(row[k]) for k in ("vx", "vy", "vz")] == list(s["v0_mps"])
        assert float(row["g_scale"]) == s["g_scale"] and float(row["m0_scale"]) == s["m0_scale"]
        assert int(row["failure_axis"]) == s["failure_axis"] and float(row["failure_factor"]) == s["failure_factor"]
        for column, key in (("pos_err_m", "pos_err_m"), ("vel_err_ms", "vel_err_mps"), ("fuel_kg", "fuel_kg"), ("tf_s", "tf_s")):
            assert float(row[column]) == rec[key], f"episode {s['id']}: {column} {row[column]} != {rec[key]!r}"
        assert int(row["success"]) == int(rec["success"]) and row["violations"] == rec["violations"]


def test_policy_float_reproduces_eval_episode_for_episode(pinpoint_bin, out_dir):
    rows = eval_csv(pinpoint_bin, out_dir, "policy", "float", 20, 1)
    records = fly_in_python(pinpoint.FlightModule(), 20, 1)
    assert_same(rows, records)
    # Not a degenerate agreement: twenty different descents.
    assert len({r["pos_err_m"] for r in records}) == 20


def test_policy_fixed_reproduces_eval(pinpoint_bin, out_dir):
    rows = eval_csv(pinpoint_bin, out_dir, "policy", "fixed", 4, 2)
    assert_same(rows, fly_in_python(pinpoint.FlightModule(arith="fixed"), 4, 2))


def test_context_policy_reproduces_eval(pinpoint_bin, out_dir):
    rows = eval_csv(pinpoint_bin, out_dir, "policy", "float", 4, 1, CONTEXT_CHECKPOINT)
    assert_same(rows, fly_in_python(pinpoint.FlightModule(weights=CONTEXT_CHECKPOINT), 4, 1))


def test_zemzev_reproduces_eval(pinpoint_bin, out_dir):
    rows = eval_csv(pinpoint_bin, out_dir, "zemzev", "float", 4, 3)
    assert_same(rows, fly_in_python(pinpoint.zemzev(), 4, 3))


def test_a_changed_seed_is_seen(pinpoint_bin, out_dir):
    rows = eval_csv(pinpoint_bin, out_dir, "zemzev", "float", 4, 3)
    with pytest.raises(AssertionError):
        assert_same(rows, fly_in_python(pinpoint.zemzev(), 4, 4))
