#!/usr/bin/env python3
"""Behaviour cloning in PyTorch against pinpoint.VecEnv, flown by the flight module:
the CNN-GRU of onnx_policy.py learns the ZEM/ZEV guidance's commands from the camera
frames and the altimeter (DAgger: the teacher flies the first rollout, the student the
others, the teacher labels every step), is exported by torch.onnx.export, read into a
checkpoint by `pinpoint import --onnx` and flown by `pinpoint eval --guidance policy
--weights`. Every random draw is seeded by --seed (episodes, initial weights).

    PYTHONPATH=build/release/python python3 examples/python/bc_onnx.py --pinpoint build/release/bin/pinpoint --out out/bc
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys
import time

import numpy as np

try:
    import torch
except ImportError:  # the example needs PyTorch (Debian: python3-torch); 77 = skipped for ctest
    print("bc_onnx: PyTorch is not installed (apt-get install python3-torch); skipped")
    sys.exit(77)

import pinpoint
from onnx_policy import VECTOR, AccelResidual, FlightNet, action_to_thrust, export_onnx, standardise, vector_input


def teacher_inputs(obs, info, i, g0):
    """Environment i's observation and true state as Guidance.step takes them (VecEnv's
    info has no gravity vector: it is (0, 0, -g0 * g_scale) of the episode's scenario)."""
    o = {"frame": obs["frame"][i], "sun_dir": obs["sun_dir"][i], "altimeter": obs["altimeter"][i],
         "altimeter_valid": bool(obs["altimeter_valid"][i]), "t": float(obs["t"][i])}
    state = {"r_m": info["r_m"][i], "v_mps": info["v_mps"][i], "m_kg": float(info["m_kg"][i]),
             "gravity_mps2": np.array([0.0, 0.0, -g0 * info["g_scale"][i]])}
    return o, {"state": state}


class Rollouts:
    """n environments, their ZEM/ZEV teachers and the student's recurrent state."""

    def __init__(self, args):
        self.args, self.n = args, args.envs
        self.venv = pinpoint.VecEnv(args.envs, config=args.config, seed=args.seed, threads=args.threads)
        self.tmax = float(self.venv.single_action_space["high"])
        env = pinpoint.Env(config=args.config, seed=args.seed)
        _, info = env.reset()
        self.g0 = -info["state"]["gravity_mps2"][2] / info["scenario"]["g_scale"]
        self.teachers = [pinpoint.zemzev(config=args.config) for _ in range(self.n)]
        self.obs, self.info = self.venv.reset()
        self.h = np.zeros((self.n, 73), np.float32)
        self.prev = np.zeros((self.n, 3))
        self.accel = [AccelResidual(tmax_n=self.tmax) for _ in range(self.n)]  # the embedded vehicle
        self.fresh = np.ones(self.n, bool)

    def start_episodes(self):
        for i in np.flatnonzero(self.fresh):
            ep = int(self.info["episode"][i])
            scenario = pinpoint.scenarios(1, seed=self.args.seed, config=self.args.config, first=ep)[0]
            self.teachers[i].reset(scenario)
            self.g_scale[i] = scenario["g_scale"]
            self.h[i], self.prev[i] = 0.0, 0.0
            self.accel[i].reset()
        self.info["g_scale"] = self.g_scale

    def collect(self, model, student_flies):
        """args.steps batched steps: standardised frames, vector inputs, keep flags, labels."""
        T, n = self.args.steps, self.n
        frames, vecs = np.zeros((T, n, 1, 16, 16), np.float32), np.zeros((T, n, VECTOR), np.float32)
        keep, labels = np.ones((T, n), np.float32), np.zeros((T, n, 3), np.float32)
        self.g_scale = getattr(self, "g_scale", np.ones(n))
        done = 0
        for t in range(T):
            self.start_episodes()
            keep[t, self.fresh] = 0.0
            teacher = np.zeros((n, 3))
            for i in range(n):
                frames[t, i, 0] = standardise(self.obs["frame"][i])
                residual = self.accel[i].step(self.prev[i], self.obs["altimeter"][i][1], bool(self.obs["altimeter_valid"][i]))
                vecs[t, i] = vector_input(self.obs["altimeter"][i], self.prev[i], self.obs["sun_dir"][i], self.tmax,
                                          residual)
                teacher[i] = self.teachers[i].step(*teacher_inputs(self.obs, self.info, i, self.g0))[0]
            labels[t] = np.clip(teacher / self.tmax, -1.0, 1.0)
            thrust = teacher
            if student_flies:
                with torch.no_grad():
                    a, h = model.sequence(torch.from_numpy(frames[t:t + 1]), torch.from_numpy(vecs[t:t + 1]),
                                          torch.from_numpy(self.h), torch.from_numpy(keep[t:t + 1]))
                self.h = h.numpy()
                thrust = np.stack([action_to_thrust(a[0, i].numpy(), self.tmax) for i in range(n)])
            self.prev = thrust
            self.obs, _, terminated, truncated, self.info = self.venv.step(thrust)
            self.fresh = terminated | truncated
            done += int(self.fresh.sum())
        return frames, vecs, keep, labels, done


def set_normalisation(model, frames, vecs):
    """The input offsets and scales from the first rollout (as the trainer freezes its statistics)."""
    with torch.no_grad():
        model.norm.image_offset.fill_(float(frames.mean()))
        model.norm.image_scale.fill_(float(1.0 / np.sqrt(frames.var() + 1e-8)))
        for k in range(2):
            model.norm.vector_offset[k] = float(vecs[..., k].mean())
            model.norm.vector_scale[k] = float(1.0 / np.sqrt(vecs[..., k].var() + 1e-8))


def train(model, data, epochs, lr):
    opt = torch.optim.Adam(model.parameters(), lr=lr)
    loss = torch.tensor(0.0)
    for _ in range(epochs):
        for frames, vecs, keep, labels in data:
            h0 = torch.zeros(keep.shape[1], 73)
            actions, _ = model.sequence(torch.from_numpy(frames), torch.from_numpy(vecs), h0, torch.from_numpy(keep))
            loss = torch.mean((actions - torch.from_numpy(labels)) ** 2)
            opt.zero_grad()
            loss.backward()
            opt.step()
    return float(loss)


def fly(args, out):
    """The graph through `pinpoint import` into a checkpoint, flown by `pinpoint eval`."""
    config = ["--config", args.config] if args.config else []
    subprocess.run([args.pinpoint, "import", "--onnx", str(out / "policy.onnx"), "--frame-norm", "standardise",
                    "--out", str(out / "policy.bin"), "--overwrite", *config], check=True)
    subprocess.run([args.pinpoint, "eval", "--guidance", "policy", "--weights", str(out / "policy.bin"),
                    "--episodes", str(args.eval_episodes), "--seed", str(args.seed + 1000), "--optimal", "none",
                    "--threads", str(max(args.threads, 1)), "--out", str(out / "eval"), *config], check=True)
    return json.loads((out / "eval" / "summary.json").read_text())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--envs", type=int, default=8, help="environments in the VecEnv")
    ap.add_argument("--iterations", type=int, default=6, help="rollouts (the first flown by the teacher)")
    ap.add_argument("--steps", type=int, default=150, help="batched steps per rollout")
    ap.add_argument("--epochs", type=int, default=15, help="passes over the collected rollouts per iteration")
    ap.add_argument("--lr", type=float, default=3e-3)
    ap.add_argument("--seed", type=int, default=1, help="master seed: episodes and initial weights")
    ap.add_argument("--threads", type=int, default=0, help="C++ threads of the VecEnv (0: all cores)")
    ap.add_argument("--config", default=None, help="configuration TOML (default: the embedded values)")
    ap.add_argument("--eval-episodes", type=int, default=20, help="episodes flown by pinpoint eval")
    ap.add_argument("--pinpoint", default=os.environ.get("PINPOINT_BIN", "pinpoint"), help="the pinpoint command")
    ap.add_argument("--out", default="out/bc_onnx", help="folder for policy.onnx, policy.bin, eval/")
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    torch.manual_seed(args.seed)
    model, roll, data = FlightNet(context=True), Rollouts(args), []
    start = time.perf_counter()
    for it in range(args.iterations):
        frames, vecs, keep, labels, done = roll.collect(model, student_flies=it > 0)
        if it == 0:
            set_normalisation(model, frames, vecs)
        data.append((frames, vecs, keep, labels))
        loss = train(model, data, args.epochs, args.lr)
        print(f"iteration {it}: {'student' if it else 'teacher'} flew, {done} episodes ended, "
              f"imitation loss {loss:.4f} ({time.perf_counter() - start:.0f} s)")
    export_onnx(model, out / "policy.onnx")
    summary = fly(args, out)
    print(f"bc_onnx: {out / 'policy.onnx'} imported and flown by pinpoint eval: {summary['episodes']} episodes, "
          f"success rate {summary['success_rate']:.2f}, miss {summary['pos_err_m']['mean']:.1f} m, "
          f"{summary['vel_err_ms']['mean']:.1f} m/s")


if __name__ == "__main__":
    main()
