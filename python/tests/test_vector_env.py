"""daf.env.VectorEnv: environment k plays the episodes of the single
FindFallenEnv seeded daf.sim.vector_env_seed(seed, k), action for action
(views, poses, Find Fallen's reward by the C++ step, same-step autoreset);
the bytes do not depend on the number of environments or threads; the
observations are read-only views of the C++ buffers; bad input is named
and steps nothing."""
import os

import numpy as np
import pytest

import daf.env
import daf.sim


def actions_at(t, n):
    """A fixed pseudo-random action per environment and step."""
    return np.array([(7 * t + 3 * k + (t * k) % 5) % 4 for k in range(n)], dtype=np.int64)


def test_environment_k_is_the_single_env_of_its_seed():
    n, seed = 3, 4
    envs = daf.env.VectorEnv(n, split="train", seed=seed, resolution=64, threads=2)
    singles = [daf.env.FindFallenEnv(split="train", seed=daf.sim.vector_env_seed(seed, k), resolution=64) for k in range(n)]
    obs, info = envs.reset()
    firsts = [s.reset()[0] for s in singles]
    for k in range(n):
        np.testing.assert_array_equal(obs["rgb"][k], firsts[k]["rgb"])
        frames = obs["audio_frames"][k]
        np.testing.assert_array_equal(obs["audio"][k, :frames], firsts[k]["audio"])
        assert not obs["audio"][k, frames:].any()
    ended = 0
    for t in range(30):
        a = actions_at(t, n)
        obs, reward, terminated, truncated, info = envs.step(a)
        for k, single in enumerate(singles):
            o, r, te, tr, i = single.step(int(a[k]))
            assert reward[k] == pytest.approx(r, abs=1e-6) and terminated[k] == te and truncated[k] == tr
            if te or tr:
                ended += 1
                assert info["_final_observation"][k]
                np.testing.assert_array_equal(info["final_observation"][k]["rgb"], o["rgb"])
                assert info["final_info"][k]["success"] == i["success"]
                assert info["final_info"][k]["episode_id"] == i["episode_id"]
                o, _ = single.reset()
            else:
                assert info["final_info"][k] is None
            np.testing.assert_array_equal(obs["rgb"][k], o["rgb"])
            np.testing.assert_array_equal(obs["depth"][k], o["depth"])
            np.testing.assert_array_equal(obs["pose"][k], o["pose"])
            assert info["episode_id"][k] == single.episode.episode_id
    assert ended >= 3


def test_the_bytes_do_not_depend_on_the_number_of_envs_or_threads():
    runs = []
    for n, threads in ((1, 1), (3, 2), (4, 1)):
        envs = daf.env.VectorEnv(n, split="val", seed=9, resolution=64, threads=threads)
        envs.reset()
        rgb, rewards = [], []
        for t in range(20):
            obs, reward, *_ = envs.step(actions_at(t, n))
            rgb.append(obs["rgb"][0].copy())
            rewards.append(reward[0])
        runs.append((np.stack(rgb), np.array(rewards)))
    for rgb, rewards in runs[1:]:
        np.testing.assert_array_equal(rgb, runs[0][0])
        np.testing.assert_array_equal(rewards, runs[0][1])


def test_observations_are_read_only_views_rewritten_in_place():
    envs = daf.env.VectorEnv(2, resolution=64)
    obs, _ = envs.reset(seed=1)
    before = obs["rgb"]
    assert envs.single_observation_space["rgb"].contains(obs["rgb"][0])
    after, *_ = envs.step(np.array([1, 1]))
    assert after["rgb"] is before  # the same buffer, no copy
    with pytest.raises(ValueError, match="read-only"):
        obs["rgb"][0, 0, 0, 0] = 1
    assert obs["camera_height"][0] == pytest.approx(envs.config.camera["mount_height"])


def test_bad_input_is_named_and_steps_nothing():
    with pytest.raises(ValueError, match="num_envs"):
        daf.env.VectorEnv(0)
    with pytest.raises(ValueError, match="num_envs"):
        daf.env.VectorEnv(daf.env.VectorEnv.MAX_ENVS + 1)
    with pytest.raises(ValueError, match="resolution 100"):
        daf.env.VectorEnv(2, resolution=100)
    envs = daf.env.VectorEnv(2, resolution=64)
    with pytest.raises(RuntimeError, match="reset"):
        envs.step(np.array([0, 0]))
    obs, _ = envs.reset(seed=2)
    steps = obs["episode_step"].copy()
    with pytest.raises(TypeError, match="integers"):
        envs.step(np.array([0.0, 1.0]))
    with pytest.raises(TypeError, match="integers"):
        envs.step([True, False])
    with pytest.raises(ValueError, match=r"shape \(2,\)"):
        envs.step(np.array([0, 1, 2]))
    with pytest.raises(ValueError, match="action 6 of environment 1"):
        envs.step(np.array([0, 6]))
    with pytest.raises(ValueError, match="reward terms"):
        daf.env.VectorEnv(2, reward={"bonus": 1})
    np.testing.assert_array_equal(obs["episode_step"], steps)


@pytest.mark.parametrize("side_by_side", [False, True])
def test_the_sound_inference_is_the_models_on_each_new_episode(side_by_side):
    """The model given (heard one clip at a time) or its directory (two instances side by side)."""
    import daf
    import daf.model
    directory = os.path.join(daf.SOURCE_DIR, "models", "daf")
    model = daf.model.Model(directory, threads=1)
    envs = daf.env.VectorEnv(2, split="val", seed=3, resolution=64, model=directory if side_by_side else model)
    obs, _ = envs.reset()
    for t in range(40):
        obs, _, terminated, truncated, info = envs.step(actions_at(t, 2))
        if info["reset"].any():
            break
    assert info["reset"].any()
    for k in range(2):
        single = daf.env.FindFallenEnv(split="val", seed=daf.sim.vector_env_seed(3, k), resolution=64)
        for _ in range(envs.episode(k).episode_id - single.seed * 100000):  # to the episode environment k is on
            o, _ = single.reset()
        a = model.analyse(o["audio"], 44100, list(o["pose"]))
        np.testing.assert_array_equal(obs["sound_category_prob"][k], a["inference"]["category_prob"])
        np.testing.assert_array_equal(obs["sound_position"][k], a["inference"]["world"])
        np.testing.assert_array_equal(obs["belief"][k], a["belief"]["probability"])


def test_the_gil_is_released_while_the_pool_steps():
    """A Python thread keeps counting during a vector step. With a switch interval of 0.2 s, a 30 ms call
    that held the interpreter would let the counter run not at all (a regular expression's search, which
    holds it, counts 0); the vector step lets it count throughout."""
    import re
    import sys
    import threading
    envs = daf.env.VectorEnv(16, resolution=300, threads=2)
    envs.reset(seed=5)
    count, stop = [0], threading.Event()

    def counter():
        while not stop.is_set():
            count[0] += 1

    interval = sys.getswitchinterval()
    sys.setswitchinterval(0.2)
    thread = threading.Thread(target=counter)
    thread.start()
    try:
        held, stepped = [], []
        for t in range(3):
            before = count[0]
            re.search(r"(x+x+)+y", "x" * 20)  # about 40 ms in C, the GIL held: the control
            held.append(count[0] - before)
            before = count[0]
            envs._env.step(actions_at(t, 16) % 3)  # the C++ step alone: about 30 ms
            stepped.append(count[0] - before)
    finally:
        stop.set()
        thread.join()
        sys.setswitchinterval(interval)
    assert min(held) == 0, held
    assert min(stepped) > 1000, stepped
