#!/usr/bin/python3
"""A Python agent on the DDS bus: it hears the fall (daf.model's belief),
walks towards the belief's point and claims FOUND there, against any
simulator that serves the contract (docs/simulator-contract.md).

    build/release/bin/dafctl sim serve --config config/sim/serve.yaml --episodes 3 &
    PYTHONPATH=build/release/python examples/python/dds_agent.py --episodes 3

Both take the domain and prefix from --domain/--prefix or DAF_DOMAIN_ID and
DAF_TOPIC_PREFIX. A walker without a map: it turns away from what it bumps
into. The stack's own agent (agent/) plans on maps and is far better.
"""
import argparse
import math
import time

import numpy as np

import daf
import daf.dds as dds
import daf.model

A = dds.ActionType


def wrap(angle):
    return math.atan2(math.sin(angle), math.cos(angle))


class Walker:
    """Turns towards the goal, walks, claims within reach; turns left after a bump."""

    def __init__(self, goal):
        self.goal, self.last = goal, None

    def act(self, pose):
        bumped = self.last is not None and self.last[0] == A.MOVE_FORWARD and \
            math.hypot(pose.x - self.last[1], pose.y - self.last[2]) < 1e-6
        dx, dy = self.goal[0] - pose.x, self.goal[1] - pose.y
        turn = wrap(math.atan2(dy, dx) - pose.yaw)
        if math.hypot(dx, dy) < 1.0:
            action = A.FOUND
        elif bumped:
            action = A.TURN_LEFT
        elif abs(turn) > math.radians(20):
            action = A.TURN_LEFT if turn > 0 else A.TURN_RIGHT
        else:
            action = A.MOVE_FORWARD
        self.last = (action, pose.x, pose.y)
        return action


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=3)
    ap.add_argument("--model", default=f"{daf.SOURCE_DIR}/models/daf")
    ap.add_argument("--domain", type=int)
    ap.add_argument("--prefix")
    a = ap.parse_args()

    model = daf.model.Model(a.model, threads=1)
    node = dds.Node("py_dds_agent", domain=a.domain, prefix=a.prefix)
    poses = node.subscriber(dds.Pose2D, "pose", "latched")
    audio = node.subscriber(dds.BinauralAudio, "audio", "latched")
    status = node.subscriber(dds.EpisodeStatus, "episode_status", "command")
    print(f"waiting for a simulator on domain {node.domain}, topics {node.resolve('pose')}, ...")
    status.wait_for_publishers(1, timeout=600)
    actions = node.publisher(dds.AgentAction, "action", "command")
    actions.wait_for_subscribers(1, timeout=60)

    walkers, answered, done = {}, set(), 0
    while done < a.episodes:
        while (s := status.take()) is not None:
            done += 1
            print(f"episode {s.header.episode_id} in {s.scene_id}: {s.reason}, {'success' if s.success else 'failure'},"
                  f" {s.steps} actions, SPL {s.metrics.spl:.3f}")
        while (sound := audio.take()) is not None:
            clip = np.asarray(sound.samples).reshape(-1, 2)
            belief = model.analyse(clip, sample_rate=sound.sample_rate,
                                   pose=(sound.listener_x, sound.listener_y, sound.listener_yaw))["belief"]
            walkers[sound.header.episode_id] = Walker(belief["point_world"])
        pose = poses.take(timeout=0.1)
        if pose is None or pose.header.episode_id not in walkers:
            continue
        key = (pose.header.episode_id, pose.header.seq)
        if key in answered:
            continue
        answered.add(key)
        out = dds.AgentAction()
        out.header.episode_id, out.header.seq, out.header.frame_id = key[0], key[1], "py_dds_agent"
        out.header.stamp_ns = time.monotonic_ns()
        out.step, out.action = key[1], walkers[key[0]].act(pose)
        actions.publish(out)


if __name__ == "__main__":
    main()
