#!/usr/bin/python3
"""A random agent through daf.env: the Gymnasium loop on Find-Fallen episodes.

    PYTHONPATH=build/release/python examples/python/random_agent.py [--episodes 5 --split val --seed 1]

It claims FOUND only when the target is in view and within 2 m (it reads the
ground-truth labels, labels=True, so it is an oracle-sighted random walker,
not an agent to evaluate): a floor under the learnt agents' success rate.
"""
import argparse

import numpy as np

import daf.env


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=5)
    ap.add_argument("--split", default="val", choices=["train", "val", "test"])
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()

    env = daf.env.FindFallenEnv(split=a.split, labels=True)
    rng = np.random.default_rng(a.seed)
    successes, spl = 0, 0.0
    obs, info = env.reset(seed=a.seed)
    for episode in range(a.episodes):
        if episode:
            obs, info = env.reset()
        total = 0.0
        while True:
            sees_target = (obs["instance"] == 1).any()
            near = sees_target and np.median(obs["depth"][obs["instance"] == 1]) < 1.8
            # Find Fallen's six actions: mostly forward, and now and then the torso down or up.
            walk = [daf.env.MOVE_FORWARD] * 6 + [daf.env.TURN_LEFT, daf.env.TURN_RIGHT] * 2 + [daf.env.TORSO_DOWN, daf.env.TORSO_UP]
            action = daf.env.FOUND if near else int(rng.choice(walk))
            obs, reward, terminated, truncated, info = env.step(action)
            total += reward
            if terminated or truncated:
                break
        successes += info["success"]
        spl += info["spl"]
        print(f"episode {episode} ({info['scene']}): {info['reason']} after {info['step']} actions"
              f" ({info['height_adjustments']} torso slides),"
              f" path {info['path_length']:.2f} m (shortest {info['shortest_path']:.2f} m), return {total:.2f}")
    print(f"SR {successes / a.episodes:.2f}, SPL {spl / a.episodes:.3f} over {a.episodes} episodes")


if __name__ == "__main__":
    main()
