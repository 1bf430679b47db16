#!/usr/bin/env python3
"""A random-policy rollout with pinpoint.VecEnv: n descents stepped together in C++
threads, random thrust commands, the finished episodes' records collected from info.

    PYTHONPATH=build/release/python python3 examples/python/random_rollout.py --envs 8 --steps 2000
"""
import argparse
import time

import numpy as np

import pinpoint


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--envs", type=int, default=8, help="environments in the batch")
    ap.add_argument("--steps", type=int, default=2000, help="batched steps")
    ap.add_argument("--threads", type=int, default=0, help="C++ threads (0: all cores)")
    ap.add_argument("--seed", type=int, default=1, help="master seed of the episodes and of the actions")
    ap.add_argument("--config", default=None, help="configuration TOML (default: the embedded values)")
    args = ap.parse_args()

    venv = pinpoint.VecEnv(args.envs, config=args.config, seed=args.seed, threads=args.threads)
    space = venv.single_action_space
    rng = np.random.default_rng(args.seed)  # the actions' own generator, seeded by the caller
    obs, info = venv.reset()
    finished, returns = [], np.zeros(args.envs)
    start = time.perf_counter()
    for _ in range(args.steps):
        # Mostly upward thrust around hover with random lateral components.
        actions = rng.uniform(space["low"], space["high"], size=(args.envs, 3)) * [0.3, 0.3, 0.5]
        actions[:, 2] += 0.5 * space["high"]
        obs, reward, terminated, truncated, info = venv.step(actions)
        returns += reward
        for i in np.flatnonzero(terminated | truncated):
            finished.append((int(info["final_episode"][i]), float(info["final_pos_err_m"][i]),
                             float(info["final_vel_err_mps"][i]), bool(info["final_success"][i]), returns[i]))
            returns[i] = 0.0
    wall = time.perf_counter() - start
    for episode, pos, vel, success, ret in sorted(finished)[:10]:
        print(f"episode {episode:4d}: miss {pos:8.1f} m, {vel:6.1f} m/s, landed {success}, return {ret:9.2f}")
    print(f"{len(finished)} episodes finished; frames {obs['frame'].shape} {obs['frame'].dtype}; "
          f"{args.envs * args.steps / wall:.0f} env steps/s on {venv.threads} threads")


if __name__ == "__main__":
    main()
