"""daf.dds: the stack's messages as Python objects on the project's own
runtime. A Python agent plays whole episodes against the C++ simulator
process (daf_sim_bridge), and what it hears and sees on the bus is what the
simulator's library computes offline for the same seed and actions."""
import os
import subprocess
import time

import numpy as np
import pytest

import daf.dds as dds
import daf.sim as sim
from conftest import SIM_BRIDGE, SOURCE

SERVE = os.path.join(SOURCE, "config", "sim", "serve.yaml")
POLICY = [dds.ActionType.MOVE_FORWARD, dds.ActionType.TURN_LEFT, dds.ActionType.MOVE_FORWARD,
          dds.ActionType.TURN_RIGHT, dds.ActionType.MOVE_FORWARD]


def test_messages_round_trip_through_dds(domain):
    node = dds.Node("py_roundtrip")
    assert node.domain == domain
    pub = node.publisher(dds.RgbdFrame, "frames", "latched")
    sub = node.subscriber(dds.RgbdFrame, "frames", "latched")
    assert pub.wait_for_subscribers(1, timeout=10)
    m = dds.RgbdFrame()
    m.header.episode_id, m.header.seq, m.header.frame_id = 42, 3, "camera"
    m.width, m.height = 4, 2
    m.intrinsics.fx = m.intrinsics.fy = 2.0
    m.camera_pose.qw = 1.0
    m.rgb = np.arange(24, dtype=np.uint8)
    m.depth = np.linspace(0.5, 4, 8, dtype=np.float32)
    assert m.validate() == ""
    assert pub.publish(m)
    got = sub.take(timeout=10)
    assert got is not None and got == m
    np.testing.assert_array_equal(got.depth, m.depth)
    assert got.header.frame_id == "camera" and got.TYPE_NAME == "daf_msgs::RgbdFrame"


def test_array_fields_are_views_of_the_message():
    m = dds.BinauralAudio()
    m.samples = np.zeros(6, np.float32)
    view = m.samples
    view[2] = 0.5  # writes into the message: no copy
    assert m.samples[2] == np.float32(0.5) and view.base is not None
    with pytest.raises(TypeError, match="float32, got int64"):
        m.samples = np.zeros(3, np.int64)
    c = dds.SoundInference()
    with pytest.raises(ValueError, match="holds 30 values"):
        c.category_prob = np.zeros(3, np.float32)


def test_bad_endpoints_and_messages_are_named(domain):
    node = dds.Node("py_bad")
    with pytest.raises(TypeError, match="not a message type"):
        node.publisher(int, "x", "latched")
    with pytest.raises(ValueError, match="domain id 999"):
        dds.Node("py_bad2", domain=999)
    with pytest.raises(ValueError, match="prefix"):
        dds.Node("py_bad3", prefix="has space/")
    pub = node.publisher(dds.AgentAction, "action_bad", "command")
    bad = dds.AgentAction()
    bad.header.stamp_ns = -5
    with pytest.raises(ValueError, match="not published"):
        pub.publish(bad)
    with pytest.raises(TypeError):
        pub.publish(dds.Pose2D())


def play(node, episodes, deadline_s=240):
    """A Python agent: answers each step of each episode with the next action of POLICY."""
    rgbd = node.subscriber(dds.RgbdFrame, "rgbd", "latched")
    audio = node.subscriber(dds.BinauralAudio, "audio", "latched")
    status = node.subscriber(dds.EpisodeStatus, "episode_status", "command")
    sim_proc = subprocess.Popen(
        [SIM_BRIDGE, "--config", SERVE, "--set", f"episodes={episodes}", "--set", "seed=8", "--set", "max_steps=12",
         "--set", "step_timeout=30", "--set", "start_timeout=30", "--set", "split=train"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        assert status.wait_for_publishers(1, timeout=30), "the simulator's status writer never matched"
        action = node.publisher(dds.AgentAction, "action", "command")
        assert action.wait_for_subscribers(1, timeout=30)
        answered, actions, sounds, statuses = set(), {}, {}, []
        end = time.monotonic() + deadline_s
        while len(statuses) < episodes and time.monotonic() < end:
            while (s := status.take()) is not None:
                statuses.append(s)
            while (a := audio.take()) is not None:
                sounds[a.header.episode_id] = a
            frame = rgbd.take(timeout=0.2)
            if frame is None or (frame.header.episode_id, frame.header.seq) in answered:
                continue
            e, k = frame.header.episode_id, frame.header.seq
            answered.add((e, k))
            out = dds.AgentAction()
            out.header.episode_id, out.header.seq, out.header.frame_id = e, k, "py_agent"
            out.header.stamp_ns = time.monotonic_ns()
            out.step, out.action = k, POLICY[k % len(POLICY)]
            assert action.publish(out)
            actions.setdefault(e, []).append(out.action)
        assert len(statuses) == episodes, f"{len(statuses)} of {episodes} episodes ended within {deadline_s} s"
        return statuses, actions, sounds
    finally:
        sim_proc.terminate()
        sim_proc.wait(timeout=30)


def test_a_python_agent_plays_episodes_against_the_simulator(domain):
    node = dds.Node("py_agent")
    statuses, actions, sounds = play(node, episodes=2)
    config = sim.EpisodeConfig.load(SERVE)
    config.max_steps, config.split = 12, "train"
    world = sim.EpisodeWorld.load(sim.CONFIG_DIR, config.families)
    for index, st in enumerate(statuses):
        assert st.done and st.reason == "max_steps" and st.steps == 12
        offline = sim.Episode(world, config, 8, index)
        assert st.header.episode_id == offline.episode_id == 8 * 100000 + index + 1
        for a in actions[st.header.episode_id][:12]:
            offline.act(int(a.value))
        r = offline.result
        m = st.metrics
        assert (m.path_length, m.shortest_path, m.actions, m.collisions, m.spl) == \
               (r["path_length"], r["shortest_path"], r["actions"], r["collisions"], r["spl"])
        assert st.scene_id == offline.scene.id
        heard = sounds[st.header.episode_id]
        np.testing.assert_array_equal(np.asarray(heard.samples).reshape(-1, 2), offline.sound)
