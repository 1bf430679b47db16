#!/usr/bin/env python3
"""Speed of pinpoint.VecEnv against the C++ training collector, in the same run.

Both fly the embedded defaults with the camera at 16x16 (the trainer's world): the
collector's image-mode rollout (bench_train's BM_RolloutImageCamera: a fresh agent's
forward pass on every step) on 1 and 2 worker threads, and VecEnv stepping a batch of
random thrust commands from Python on 1 and 2 C++ threads. The rounds interleave the
four so that a load that comes and goes on the machine touches all of them; medians are
printed. The collector's steps/s are given twice: as measured (environment and its
policy's forward pass) and with its measured inference time taken out (the
environment's share, what VecEnv does).

    PYTHONPATH=build/release/python /usr/bin/python3 tools/bench_python.py [--rounds 5]
"""
import argparse
import statistics
import time

import numpy as np

import pinpoint


def collector_rate(bench, threads, episodes):
    c = bench.collect(episodes)
    env_wall = c["wall_s"] - c["inference_s"] / threads  # the inference runs in the workers
    return c["steps"] / c["wall_s"], c["steps"] / env_wall


def vecenv_rate(venv, actions, steps):
    venv.reset()
    start = time.perf_counter()
    for k in range(steps):
        venv.step(actions[k % len(actions)])
    return venv.num_envs * steps / (time.perf_counter() - start)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--envs", type=int, default=16, help="VecEnv batch size")
    ap.add_argument("--steps", type=int, default=200, help="VecEnv batched steps per measurement")
    ap.add_argument("--episodes", type=int, default=4, help="collector episodes per measurement (per thread)")
    args = ap.parse_args()

    rng = np.random.default_rng(1)
    # Random commands around hover: the descents last, as a learning policy's do.
    actions = rng.uniform(-1.0, 1.0, size=(64, args.envs, 3)) * [1500.0, 1500.0, 1500.0] + [0.0, 0.0, 3000.0]
    threads = (1, 2)
    benches = {t: pinpoint._CollectorBench(t) for t in threads}
    venvs = {t: pinpoint.VecEnv(args.envs, seed=1, threads=t) for t in threads}
    for t in threads:  # warm-up: first frames, caches
        collector_rate(benches[t], t, t)
        vecenv_rate(venvs[t], actions, 20)
    rates = {(name, t): [] for name in ("collector", "collector_env", "vecenv") for t in threads}
    for r in range(args.rounds):
        for t in threads:
            full, env_only = collector_rate(benches[t], t, args.episodes * t)
            rates[("collector", t)].append(full)
            rates[("collector_env", t)].append(env_only)
            rates[("vecenv", t)].append(vecenv_rate(venvs[t], actions, args.steps))
        print(f"round {r + 1}/{args.rounds}: " + ", ".join(f"{k[0]}@{k[1]} {v[-1]:.0f}" for k, v in rates.items()), flush=True)
    med = {k: statistics.median(v) for k, v in rates.items()}
    print("\nmedian env steps/s over", args.rounds, "rounds (camera 16x16, embedded defaults)")
    print(f"{'':34s}{'1 thread':>12s}{'2 threads':>12s}{'2/1':>8s}")
    for name, label in (("collector", "C++ collector (env + policy)"), ("collector_env", "C++ collector, env share"),
                        ("vecenv", f"VecEnv({args.envs}) from Python")):
        a, b = med[(name, 1)], med[(name, 2)]
        print(f"{label:34s}{a:12.0f}{b:12.0f}{b / a:8.2f}")
    for ref, label in (("collector", "collector"), ("collector_env", "collector env share")):
        print(f"VecEnv / {label}: {med[('vecenv', 1)] / med[(ref, 1)]:.2f} on 1 thread, "
              f"{med[('vecenv', 2)] / med[(ref, 2)]:.2f} on 2 threads")
    print(f"VecEnv 2 threads / collector 1 thread: {med[('vecenv', 2)] / med[('collector', 1)]:.2f}")


if __name__ == "__main__":
    main()
