"""daf.sim gives the same bytes as the C++ command line for the same seed:
the trial sound of `dafctl sim impact` and the RIRs of `dafctl sim rir`,
read back with scipy's WAV reader (not ours)."""
import json
import os
import subprocess

import numpy as np
import pytest
import scipy.io.wavfile as wavfile

import daf.sim as sim
from conftest import DAFCTL


def dafctl(*args):
    subprocess.run([DAFCTL, *args], check=True, stdout=subprocess.DEVNULL)


@pytest.mark.parametrize("family,seed", [("kitchen", 3), ("study", 11)])
def test_impact_equals_dafctl_sim_impact(tmp_path, family, seed):
    wav, meta = tmp_path / "x.wav", tmp_path / "x.json"
    dafctl("sim", "impact", "--family", family, "--seed", str(seed), "--out", str(wav), "--meta", str(meta))
    rate, theirs = wavfile.read(wav)
    ours, ours_meta = sim.impact(family, seed)
    assert rate == 44100 and ours.dtype == np.float32 and ours.shape == theirs.shape
    assert ours.tobytes() == theirs.tobytes()
    assert ours_meta == json.loads(meta.read_text())


def test_rir_equals_dafctl_sim_rir(tmp_path):
    out = tmp_path / "rir.wav"
    dafctl("sim", "rir", "--room", "6,4,3", "--absorption", "0.2", "--source", "1,1,1.5", "--listener", "4,2,1.6",
           "--seed", "5", "--out", str(out))
    _, theirs = wavfile.read(out)
    ours = sim.room_impulse_response((6, 4, 3), (1, 1, 1.5), (4, 2, 1.6), absorption=0.2, seed=5)
    assert ours.dtype == np.float64
    np.testing.assert_array_equal(ours.astype(np.float32), theirs)


def test_binaural_rir_equals_dafctl_sim_rir(tmp_path):
    out = tmp_path / "brir.wav"
    dafctl("sim", "rir", "--room", "5,4,3", "--materials", "ParquetOnConcrete,PlasterSmooth,AcousticCeilingTiles", "--source", "1,1,1",
           "--listener", "3,2,1.5,90", "--binaural", "--order", "2", "--out", str(out))
    _, theirs = wavfile.read(out)
    ours = sim.binaural_room_impulse_response((5, 4, 3), (1, 1, 1), (3, 2, 1.5), 90, sim.Hrtf(),
                                              materials=("ParquetOnConcrete", "PlasterSmooth", "AcousticCeilingTiles"), order=2)
    assert ours.shape == theirs.shape and ours.shape[1] == 2
    np.testing.assert_array_equal(ours.astype(np.float32), theirs)


def test_scenes_and_trials_are_the_libraries():
    kitchen = sim.family("kitchen")
    assert kitchen.name == "kitchen" and kitchen.instances > 0
    scene = sim.make_scene(kitchen, 4)
    assert scene.id == "kitchen_04" and len(scene.size) == 3
    catalog = sim.catalog()
    assert len(catalog.category_names) == 30
    trial = sim.sample_trial(scene, catalog, 9)
    samples, rate, impacts = sim.trial_sound(trial, scene, catalog, sim.Hrtf())
    assert rate == 44100 and samples.shape[1] == 2 and len(impacts) == trial.impacts
    # Room i of a family depends on (family, i) alone; the trial on its seed.
    again = sim.sample_trial(sim.make_scene(kitchen, 4), catalog, 9)
    assert again.rest == trial.rest and again.agent == trial.agent


def test_an_episode_view_is_rgbd_with_labels():
    world = sim.EpisodeWorld.load()
    ep = sim.Episode(world, sim.default_episode_config(), 2, 0)
    v = ep.view
    assert v["rgb"].shape == (300, 300, 3) and v["rgb"].dtype == np.uint8
    assert v["depth"].shape == (300, 300) and v["depth"].dtype == np.float32 and v["depth"].max() > 0
    assert v["instance"].dtype == np.uint16 and int((v["instance"] == 1).sum()) == ep.target_pixels
    ep.act("turn_left")
    assert ep.step == 1 and abs(ep.pose["yaw"] - ep.trial.agent["yaw"]) > 0.1


def test_bad_arguments_are_named():
    kitchen = sim.family("kitchen")
    with pytest.raises(ValueError, match=r"room 32: the kitchen family has rooms 0\.\.31"):
        sim.make_scene(kitchen, 32)
    with pytest.raises(ValueError, match="attic.yaml: cannot open file"):
        sim.family("attic")
    with pytest.raises(ValueError, match=r"source \(9, 1, 1\) is not inside the room"):
        sim.room_impulse_response((5, 4, 3), (9, 1, 1), (1, 1, 1), absorption=0.3)
    with pytest.raises(ValueError, match="give exactly one of"):
        sim.room_impulse_response((5, 4, 3), (1, 1, 1), (2, 2, 2))
    with pytest.raises(ValueError, match="unknown material 'velvet'"):
        sim.room_impulse_response((5, 4, 3), (1, 1, 1), (2, 2, 2), materials=("velvet", "PlasterSmooth", "Carpet"))
    with pytest.raises(ValueError, match="cannot read the SOFA HRTF file"):
        sim.Hrtf("/nonexistent.sofa")
    config = sim.default_episode_config()
    config.max_steps = 0
    with pytest.raises(ValueError, match="max_steps must be positive, got 0"):
        sim.Episode(sim.EpisodeWorld.load(), config, 1, 0)
    with pytest.raises(TypeError, match="an action is"):
        sim.action(1.5)
