"""The examples of examples/python run as documented: the loss-map plot is
drawn, the random agent plays, the DDS agent plays an episode against the
simulator process, and the Python simulator serves the stack's agent side."""
import json
import os
import signal
import subprocess
import sys

import matplotlib.image
import numpy as np

from conftest import DAFCTL, SIM_BRIDGE, SOURCE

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


def test_vector_random_steps_eight_environments():
    printed = run("vector_random.py", "--envs", "8", "--resolution", "64", "--steps", "40")
    assert "8 environments at 64 px on 2 threads" in printed and "steps a second" in printed
    assert "episodes ended" in printed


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


def test_the_stacks_agent_side_plays_against_the_python_simulator(domain, tmp_path):
    """The simulator contract served from Python: the stack's own agent side
    (sound perception, modular predictor, vision mapper, agent: dafctl launch
    config/launch/agent_side.yaml) plays a whole episode against it."""
    records = tmp_path / "records.jsonl"
    stack = subprocess.Popen([DAFCTL, "launch", os.path.join(SOURCE, "config", "launch", "agent_side.yaml")], cwd=SOURCE,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        printed = run("python_simulator.py", "--episodes", "1", "--seed", "4", "--max-steps", "25", "--split", "val",
                      "--records", str(records), "--start-timeout", "120", "--step-timeout", "30")
    finally:
        os.killpg(stack.pid, signal.SIGTERM)
        stack.wait(timeout=60)
    assert "episode 0 (400001)" in printed, printed
    rec = json.loads(records.read_text().splitlines()[0])
    assert rec["outcome"]["reason"] in ("found", "claims_exhausted", "max_steps"), rec["outcome"]
    assert not rec["ignored_actions"]
    assert len(rec["actions"]) == rec["outcome"]["actions"] >= 3  # the agent answered every step itself


def test_the_python_dds_agent_passes_the_conformance_kit(domain, tmp_path):
    """dafctl sim conform's four cases (normal, ignored actions, late join,
    vanish) against the Python agent: every clause passes."""
    out = subprocess.run([DAFCTL, "sim", "conform", "--domain", str(domain), "--out", str(tmp_path), "--",
                          sys.executable, os.path.join(EXAMPLES, "dds_agent.py"), "--episodes", "1000"],
                         capture_output=True, text=True, timeout=400, cwd=SOURCE)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "FAIL" not in out.stdout and "12 of 12 clauses passed" in out.stdout, out.stdout
