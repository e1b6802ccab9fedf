"""The examples of examples/python run as documented: the loss-map plot is
drawn, the random agent plays, the DDS agent plays an episode against the
simulator process."""
import os
import subprocess
import sys

import matplotlib.image
import numpy as np

from conftest import SIM_BRIDGE, SOURCE

EXAMPLES = os.path.join(SOURCE, "examples", "python")


def run(script, *args, **kw):
    return subprocess.run([sys.executable, os.path.join(EXAMPLES, script), *args], check=True, capture_output=True,
                          text=True, timeout=300, **kw).stdout


def test_plot_loss_map_draws_both_maps(tmp_path):
    out = tmp_path / "map.png"
    printed = run("plot_loss_map.py", "--family", "kitchen", "--seed", "4", "--out", str(out))
    assert "belief point" in printed
    image = matplotlib.image.imread(out)
    assert image.shape[0] == 450 and image.shape[1] == 1000
    assert np.std(image[..., :3]) > 0.05  # drawn maps, not a blank figure


def test_random_agent_plays():
    printed = run("random_agent.py", "--episodes", "1", "--split", "val")
    assert "episode 0" in printed and "SR " in printed


def test_dds_agent_plays_against_the_simulator(domain):
    sim = subprocess.Popen([SIM_BRIDGE, "--config", os.path.join(SOURCE, "config", "sim", "serve.yaml"), "--set",
                            "episodes=1", "--set", "max_steps=30", "--set", "seed=3", "--set", "step_timeout=60",
                            "--set", "start_timeout=60"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        printed = run("dds_agent.py", "--episodes", "1")
        assert "episode 300001 in " in printed
    finally:
        sim.terminate()
        sim.wait(timeout=30)
