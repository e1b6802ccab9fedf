"""daf.env: the Gymnasium-shaped environment steps the simulator's own
episodes: an episode stepped from Python equals the one `dafctl sim view`
plays with the same actions (its record and its last view, read back with
matplotlib's PNG reader)."""
import json
import os
import subprocess

import matplotlib.image
import numpy as np
import pytest

import daf.env
from conftest import DAFCTL, SOURCE

SERVE = os.path.join(SOURCE, "config", "sim", "serve.yaml")
LETTERS = {"f": daf.env.MOVE_FORWARD, "l": daf.env.TURN_LEFT, "r": daf.env.TURN_RIGHT, "u": daf.env.TORSO_UP,
           "d": daf.env.TORSO_DOWN}


@pytest.fixture(scope="module")
def env():
    return daf.env.FindFallenEnv(config=SERVE)


def test_an_episode_from_python_equals_the_cpp_one(env, tmp_path):
    actions = "ffllfdrfffurlfdd"  # the torso's slides among the moves
    subprocess.run([DAFCTL, "sim", "view", "--config", SERVE, "--seed", "5", "--index", "2", "--actions", actions,
                    "--out", str(tmp_path)], check=True, stdout=subprocess.DEVNULL)
    obs, info = env.reset(seed=5, options={"index": 2})
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(LETTERS[a])
    assert env.episode.record() == json.loads((tmp_path / "episode.json").read_text())
    png = np.rint(matplotlib.image.imread(tmp_path / "rgb.png")[..., :3] * 255).astype(np.uint8)
    np.testing.assert_array_equal(obs["rgb"], png)
    assert info["step"] == len(actions) and info["episode_id"] == 5 * 100000 + 2 + 1


def test_reset_and_step_have_the_gymnasium_shapes(env):
    obs, info = env.reset(seed=3)
    assert set(obs) == {"rgb", "depth", "pose", "camera_height", "audio"}  # no labels unless asked for
    for key in ("rgb", "depth", "pose", "camera_height", "audio"):
        assert env.observation_space[key].contains(obs[key]), key
    assert info["step"] == 0 and info["shortest_path"] > 0 and not info["success"]
    obs, reward, terminated, truncated, info = env.step(daf.env.TURN_LEFT)
    assert "audio" not in obs and reward == pytest.approx(-0.01)  # a turn: Find Fallen's step cost alone
    assert not terminated and not truncated and info["step"] == 1
    first = info["episode_id"]
    env.reset()  # the next episode of the run
    assert env.index == 1 and env.episode.episode_id == first + 1


def test_the_torso_moves_the_camera_and_an_end_ignores_it(env):
    assert env.action_space.n == 6 and env.action_space.names[4:] == ("torso_up", "torso_down")
    obs, _ = env.reset(seed=3)
    torso = env.config.camera["torso"]
    assert obs["camera_height"] == pytest.approx(env.config.camera["mount_height"])
    heights, limits = [], []
    for a in (daf.env.TORSO_UP, daf.env.TORSO_UP, daf.env.TORSO_DOWN):
        obs, reward, _, _, info = env.step(a)
        heights.append(float(obs["camera_height"]))
        limits.append(info["torso_limit"])
        assert reward == pytest.approx(-0.01)  # the base did not move: the step cost alone
    up = min(1.2 + torso["up"], torso["max_height"])
    assert heights == pytest.approx([up, up, up - torso["down"]]) and limits == [False, True, False]
    assert info["height_adjustments"] == 2 and info["torso_limits"] == 1


def test_claims_terminate_and_the_step_limit_truncates(env):
    env.reset(seed=4, options={"index": 0})
    rewards, done = [], None
    for _ in range(2):  # two failed claims far from the target: claims exhausted
        _, r, terminated, truncated, info = env.step(daf.env.FOUND)
        rewards.append(r)
    assert terminated and not truncated and info["reason"] == "claims_exhausted" and not info["success"]
    assert rewards == [pytest.approx(-0.01)] * 2  # failed claims earn the step cost alone
    short = daf.env.FindFallenEnv(config=SERVE)
    short.config.max_steps = 5
    short.reset(seed=4)
    for _ in range(5):
        _, _, terminated, truncated, info = short.step(daf.env.TURN_RIGHT)
    assert truncated and not terminated and info["reason"] == "max_steps"
    with pytest.raises(ValueError, match="the episode is over"):
        short.step(daf.env.TURN_RIGHT)


def test_a_random_agent_plays_whole_episodes():
    env = daf.env.FindFallenEnv(split="train", labels=True)
    rng = np.random.default_rng(0)
    obs, _ = env.reset(seed=11)
    assert env.observation_space["instance"].contains(obs["instance"])
    steps = 0
    while True:
        obs, _, terminated, truncated, info = env.step(env.action_space.sample(rng))
        steps += 1
        if terminated or truncated:
            break
    assert steps == info["step"] <= env.config.max_steps
    assert 0.0 <= info["spl"] <= 1.0


def test_bad_arguments_are_named(env):
    with pytest.raises(ValueError, match="unknown action 6"):
        env.reset(seed=1)
        env.step(6)
    with pytest.raises(ValueError, match="unknown reset options"):
        env.reset(options={"room": 3})
    with pytest.raises(ValueError, match="non-negative integer"):
        env.reset(seed=-2)
    with pytest.raises(ValueError, match="split"):
        daf.env.FindFallenEnv(split="holdout")
