#!/usr/bin/python3
"""Eight Find-Fallen environments stepped together with random actions: the
batched loop a learning agent trains in (nothing is trained here).

    PYTHONPATH=build/release/python examples/python/vector_random.py [--envs 8 --resolution 128 --steps 500]

Prints the steps a second (every environment's action counts as one), the
episodes ended and their success rate, and the mean reward per step.
"""
import argparse
import time

import numpy as np

import daf.env


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--envs", type=int, default=8)
    ap.add_argument("--resolution", type=int, default=128, choices=daf.env.VectorEnv.RESOLUTIONS)
    ap.add_argument("--steps", type=int, default=500, help="vector steps (each steps every environment)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--split", default="train", choices=["train", "val", "test"])
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()

    envs = daf.env.VectorEnv(a.envs, split=a.split, resolution=a.resolution, threads=a.threads)
    rng = np.random.default_rng(a.seed)
    obs, info = envs.reset(seed=a.seed)
    ended = succeeded = 0
    rewards = 0.0
    start = time.perf_counter()
    for _ in range(a.steps):
        actions = rng.integers(0, envs.single_action_space.n, size=a.envs)
        obs, reward, terminated, truncated, info = envs.step(actions)
        rewards += float(reward.sum())
        for k in np.flatnonzero(info["_final_info"]):
            ended += 1
            succeeded += info["final_info"][k]["success"]
    seconds = time.perf_counter() - start
    steps = a.steps * a.envs
    print(f"{a.envs} environments at {a.resolution} px on {a.threads} threads: {steps / seconds:.0f} steps a second "
          f"({steps} steps in {seconds:.1f} s)")
    print(f"episodes ended {ended}, SR {succeeded / max(ended, 1):.3f}, mean reward per step {rewards / steps:+.3f}")


if __name__ == "__main__":
    main()
