#!/usr/bin/python3
"""A simulator written in Python that serves the simulator contract
(docs/simulator-contract.md) with daf.dds: the pattern for wrapping another
simulator. Its episodes come from daf.sim.Episode; put another engine's
views, poses and sounds in their place.

    PYTHONPATH=build/release/python examples/python/python_simulator.py --episodes 2 &
    build/release/bin/dafctl launch config/launch/agent_side.yaml       # the stack's agent side plays it

It follows the lockstep protocol: EpisodeStart, then each step's Pose2D and
RgbdFrame (latched; sent again every --repeat-period while unanswered), the
sound once per episode, one AgentAction per step (duplicates, stale and
future steps and other episodes' actions ignored and counted), and the
EpisodeStatus at the end.
"""
import argparse
import json
import time

import numpy as np

import daf.dds as dds
import daf.sim as sim


class Simulator:
    def __init__(self, a):
        self.a = a
        self.config = sim.EpisodeConfig.load(a.config)
        if a.max_steps:
            self.config.max_steps = a.max_steps
        if a.split:
            self.config.split = a.split
        self.world = sim.EpisodeWorld.load(sim.CONFIG_DIR, self.config.families)
        self.node = dds.Node("python_simulator")
        self.start_out = self.node.publisher(dds.EpisodeStart, "episode_start", "latched")
        self.pose_out = self.node.publisher(dds.Pose2D, "pose", "latched")
        self.audio_out = self.node.publisher(dds.BinauralAudio, "audio", "latched")
        self.rgbd_out = self.node.publisher(dds.RgbdFrame, "rgbd", "latched")
        self.status_out = self.node.publisher(dds.EpisodeStatus, "episode_status", "command")
        self.actions = self.node.subscriber(dds.AgentAction, "action", "command")

    def header(self, m, ep, seq, frame):
        m.header.stamp_ns, m.header.frame_id = time.monotonic_ns(), frame
        m.header.episode_id, m.header.seq = ep.episode_id, seq

    def publish_step(self, ep):
        pose = dds.Pose2D()
        self.header(pose, ep, ep.step, "world")
        p = ep.pose
        pose.x, pose.y, pose.yaw = p["x"], p["y"], p["yaw"]
        view, cam = ep.view, self.config.camera
        f = dds.RgbdFrame()
        self.header(f, ep, ep.step, "head_camera")
        f.height, f.width = view["depth"].shape
        f.intrinsics.fx = f.intrinsics.fy = cam["fx"]
        f.intrinsics.cx, f.intrinsics.cy = cam["cx"], cam["cy"]
        (x, y, z), (qw, qx, qy, qz) = ep.camera_pose
        c = f.camera_pose
        c.x, c.y, c.z, c.qw, c.qx, c.qy, c.qz = x, y, z, qw, qx, qy, qz
        f.rgb, f.depth = view["rgb"].reshape(-1), view["depth"].reshape(-1)
        if self.a.labels:
            f.category, f.instance = view["category"].reshape(-1), view["instance"].reshape(-1)
        self.pose_out.publish(pose)
        self.rgbd_out.publish(f)

    def wait_for_action(self, ep, timeout):
        """The valid answer to the current step, or None after TIMEOUT s; the others are counted."""
        deadline, step = time.monotonic() + timeout, ep.step
        repeat = time.monotonic() + self.a.repeat_period
        while time.monotonic() < deadline:
            if self.a.repeat_period > 0 and time.monotonic() >= repeat:
                self.publish_step(ep)  # a late joiner may have missed the latched step
                repeat = time.monotonic() + self.a.repeat_period
            m = self.actions.take(timeout=0.1)
            if m is None:
                continue
            if m.header.episode_id != ep.episode_id:
                kind = "stale_episode"
            elif step > 0 and m.step == step - 1:
                kind = "duplicate"
            elif m.step < step:
                kind = "stale_step"
            elif m.step > step:
                kind = "future_step"
            else:
                return int(m.action.value)
            ep.count_ignored(kind)
            print(f"ignored an action ({kind}): episode {m.header.episode_id} step {m.step}"
                  f" while at episode {ep.episode_id} step {step}", flush=True)
        return None

    def play(self, index):
        ep = sim.Episode(self.world, self.config, self.a.seed, index)
        rejected = self.actions.rejected
        start = dds.EpisodeStart()
        self.header(start, ep, index, "world")
        start.scene_id, start.room_family, start.seed = ep.scene.id, ep.scene.family, self.a.seed
        start.max_steps, start.max_found_claims = self.config.max_steps, self.config.max_found_claims
        self.start_out.publish(start)
        self.publish_step(ep)  # the pose first: the sound is heard there
        audio = dds.BinauralAudio()
        self.header(audio, ep, 0, "agent_head")
        audio.sample_rate, audio.channels = ep.sample_rate, 2
        audio.samples = ep.sound.reshape(-1)
        p = ep.pose
        audio.listener_valid, audio.listener_x, audio.listener_y, audio.listener_yaw = True, p["x"], p["y"], p["yaw"]
        self.audio_out.publish(audio)
        while not ep.done:
            timeout = self.a.start_timeout if ep.step == 0 else self.a.step_timeout
            action = self.wait_for_action(ep, timeout)
            if action is None:
                ep.abort(f"timeout: no action for step {ep.step} within {timeout:g} s")
                break
            ep.act(action)
            if not ep.done:
                self.publish_step(ep)
        for _ in range(self.actions.rejected - rejected):  # bytes that failed validation
            ep.count_ignored("invalid")
        self.publish_status(ep)
        return ep

    def publish_status(self, ep):
        r = ep.result
        s = dds.EpisodeStatus()
        self.header(s, ep, r["actions"], "world")
        s.scene_id, s.room_family, s.seed = ep.scene.id, ep.scene.family, self.a.seed
        s.steps, s.done, s.success, s.reason = r["actions"], True, r["success"], r["reason"]
        m = s.metrics
        m.spl, m.sna, m.spl_toolkit, m.sna_toolkit = r["spl"], r["sna"], r["spl_toolkit"], r["sna_toolkit"]
        m.path_length, m.shortest_path, m.actions = r["path_length"], r["shortest_path"], r["actions"]
        m.min_actions, m.collisions = max(r["min_actions"], 0), r["collisions"]
        m.found_claims, m.final_distance = r["found_claims"], r["final_distance"]
        self.status_out.publish(s)

    def run(self):
        print(f"python_simulator: domain {self.node.domain}, waiting for an agent on {self.node.resolve('action')}",
              flush=True)
        if not self.actions.wait_for_publishers(1, timeout=self.a.wait_for_agent):
            raise SystemExit(f"no agent wrote on {self.node.resolve('action')} within {self.a.wait_for_agent} s")
        records = open(self.a.records, "a") if self.a.records else None
        successes, spl = 0, 0.0
        for index in range(self.a.episodes):
            ep = self.play(index)
            r = ep.result
            successes, spl = successes + r["success"], spl + r["spl"]
            print(f"episode {index} ({ep.episode_id}) in {ep.scene.id}: {r['reason']} after {r['actions']} actions,"
                  f" SPL {r['spl']:.3f}", flush=True)
            if records:
                records.write(json.dumps(ep.record()) + "\n")
                records.flush()
        print(f"python_simulator: {self.a.episodes} episodes, SR {successes / self.a.episodes:.3f},"
              f" SPL {spl / self.a.episodes:.3f}", flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=f"{sim.CONFIG_DIR}/serve.yaml")
    ap.add_argument("--episodes", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--max-steps", type=int, default=0, help="0: the config's")
    ap.add_argument("--split", default="", help="train | val | test; '': the config's")
    ap.add_argument("--records", default="", help="append each episode's record (JSON lines) here")
    ap.add_argument("--labels", action=argparse.BooleanOptionalAction, default=True)
    ap.add_argument("--start-timeout", type=float, default=60.0)
    ap.add_argument("--step-timeout", type=float, default=10.0)
    ap.add_argument("--repeat-period", type=float, default=2.0)
    ap.add_argument("--wait-for-agent", type=float, default=60.0)
    Simulator(ap.parse_args()).run()


if __name__ == "__main__":
    np.seterr(all="raise")
    main()
