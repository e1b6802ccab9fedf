"""daf.model gives what `dafctl lossmap` computes from the same WAV and pose:
the loss map and the belief to the last bit (its --npy files), the position
and the minima as it prints them."""
import math
import os
import re
import subprocess

import numpy as np
import pytest
import scipy.io.wavfile as wavfile

import daf.model
from conftest import DAFCTL, SOURCE

MODELS = os.path.join(SOURCE, "models")


@pytest.fixture(scope="module")
def daf_model():
    return daf.model.Model(os.path.join(MODELS, "daf"), threads=1)


@pytest.fixture(scope="module")
def clip(tmp_path_factory):
    wav = tmp_path_factory.mktemp("clip") / "impact.wav"
    subprocess.run([DAFCTL, "sim", "impact", "--family", "study", "--seed", "21", "--out", str(wav)], check=True,
                   stdout=subprocess.DEVNULL)
    rate, samples = wavfile.read(wav)
    assert rate == 44100 and samples.dtype == np.float32
    return wav, samples


def test_loss_map_and_belief_equal_dafctl_lossmap(daf_model, clip, tmp_path):
    wav, samples = clip
    npy = tmp_path / "map.npy"
    out = subprocess.run([DAFCTL, "lossmap", "--model", os.path.join(MODELS, "daf"), "--audio", str(wav), "--pose",
                          "1.5,2,30", "--npy", str(npy), "--threads", "1"], check=True, capture_output=True, text=True).stdout
    pose = (1.5, 2.0, 30 * math.pi / 180)  # the CLI's degrees to radians, in its order of operations
    lm = daf_model.loss_map(samples, pose=pose)
    np.testing.assert_array_equal(lm["values"], np.load(npy))
    both = daf_model.analyse(samples, pose=pose)
    np.testing.assert_array_equal(both["loss_map"]["values"], lm["values"])
    np.testing.assert_array_equal(both["belief"]["probability"], np.load(tmp_path / "map_belief.npy"))
    assert both["belief"]["probability"].sum() == pytest.approx(1.0, abs=1e-4)

    ego = re.search(r"position: ego \(([-\d.]+), ([-\d.]+)\) m, world \(([-\d.]+), ([-\d.]+)\)", out).groups()
    assert f"{both['inference']['ego'][0]:.2f}" == ego[0] and f"{both['inference']['ego'][1]:.2f}" == ego[1]
    assert f"{both['inference']['world'][0]:.2f}" == ego[2] and f"{both['inference']['world'][1]:.2f}" == ego[3]
    first = re.search(r"minimum 1: world \(([-\d.]+), ([-\d.]+)\)", out).groups()
    assert (f"{lm['minima'][0]['world'][0]:.2f}", f"{lm['minima'][0]['world'][1]:.2f}") == first
    category = re.search(r"category: (.+?) \d\.\d\d", out).group(1)
    assert both["inference"]["category"] == category


def test_inference_is_a_distribution_with_a_latent(daf_model, clip):
    inf = daf_model.infer(clip[1])
    assert inf["category_prob"].shape == (30,) and inf["category_prob"].sum() == pytest.approx(1, abs=1e-5)
    assert inf["material_prob"].shape == (10,)
    assert inf["category"] == daf.model.CATEGORY_NAMES[int(np.argmax(inf["category_prob"]))]
    assert inf["latent_mean"].shape == inf["latent_std"].shape and np.all(inf["latent_std"] > 0)


def test_the_modular_predictor_has_a_belief_but_no_loss_map(clip):
    modular = daf.model.Model(os.path.join(MODELS, "modular_predictor"), threads=1)
    assert not modular.has_loss_map
    with pytest.raises(ValueError, match="a loss map needs a DAF"):
        modular.loss_map(clip[1])
    if modular.has_belief:
        b = modular.analyse(clip[1])
        assert b["loss_map"] is None and b["belief"]["probability"].shape == (80, 80)


def test_bad_clips_and_directories_are_named(daf_model, clip):
    samples = clip[1]
    with pytest.raises(TypeError, match="float32, got float64"):
        daf_model.infer(samples.astype(np.float64))
    with pytest.raises(ValueError, match=r"shape \(frames, 2\)"):
        daf_model.infer(np.ascontiguousarray(samples[:, 0]))
    with pytest.raises(ValueError, match="44100"):
        daf_model.infer(samples, sample_rate=16000)
    with pytest.raises(ValueError, match="pose must be 3 numbers"):
        daf_model.loss_map(samples, pose=(1, 2))
    with pytest.raises(ValueError, match="no_such_model"):
        daf.model.Model("/nonexistent/no_such_model")
