"""daf.env: Find-Fallen episodes of the embedded simulator as an environment
with the Gymnasium API's shape (Gymnasium itself is not in Debian 12):

    env = daf.env.FindFallenEnv(split="train")
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(daf.env.MOVE_FORWARD)

Observations: the RGB-D view ("rgb" H x W x 3 uint8, "depth" H x W float32 m,
0 = no return), the pose ("pose": x, y, yaw in rad, float64) and, at reset
only, the binaural sound ("audio": frames x 2 float32 at 44.1 kHz, heard at
the start pose). Ground-truth labels ("category", "instance") only with
labels=True: an agent being evaluated must not read them.

Reward (documented, not the benchmark's score): success_reward when a FOUND
claim succeeds, minus step_cost for every action. `terminated` when the
episode ends by a claim (found or claims exhausted), `truncated` when it
runs out of actions. info carries success, the path length, the SPL/SNA
terms and their references (shortest path, least actions): the benchmark's
metrics come from info, not from the reward.

The episodes are the simulator's own (daf.sim.Episode): the same seed and
index give the same room, fall, sound and views as `dafctl sim view` and
`dafctl sim serve`.
"""
import numpy as np

from daf import _sim

MOVE_FORWARD, TURN_LEFT, TURN_RIGHT, FOUND = 0, 1, 2, 3
ACTION_NAMES = ("move_forward", "turn_left", "turn_right", "found")


class Discrete:
    """A space of the integers 0..n-1 (Gymnasium's Discrete, described)."""

    def __init__(self, n, names):
        self.n, self.names, self.shape, self.dtype = n, tuple(names), (), np.int64

    def contains(self, x):
        return isinstance(x, (int, np.integer)) and 0 <= int(x) < self.n

    def sample(self, rng=None):
        return int((rng or np.random.default_rng()).integers(self.n))

    def __repr__(self):
        return f"Discrete({self.n}: {', '.join(self.names)})"


class Box:
    """Arrays of a shape and dtype within [low, high] (Gymnasium's Box, described).
    A None in the shape is a length that varies (the sound's frames)."""

    def __init__(self, low, high, shape, dtype):
        self.low, self.high, self.shape, self.dtype = low, high, tuple(shape), np.dtype(dtype)

    def contains(self, x):
        x = np.asarray(x)
        return (x.dtype == self.dtype and x.ndim == len(self.shape)
                and all(s is None or s == d for s, d in zip(self.shape, x.shape))
                and bool(np.all(x >= self.low)) and bool(np.all(x <= self.high)))

    def __repr__(self):
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"


class FindFallenEnv:
    """Find-Fallen episodes; see the module's documentation."""

    metadata = {"render_modes": ["rgb_array"]}

    def __init__(self, config=None, split=None, seed=0, labels=False, step_cost=0.01, success_reward=1.0,
                 sim_config_dir=None):
        """config: an episode YAML (config/sim/serve.yaml's keys) or None for the built-in settings;
        split: train | val | test rooms (overrides the config's); seed: the run's seed, reset(seed=) changes it."""
        self.config = _sim.EpisodeConfig.load(config) if config else _sim.default_episode_config()
        if split is not None:
            self.config.split = split
        self.world = _sim.EpisodeWorld.load(sim_config_dir or _sim.CONFIG_DIR, self.config.families)
        for family in self.config.families:  # an unknown split fails here, not at reset
            _sim.family(family, sim_config_dir or _sim.CONFIG_DIR).split_instances(self.config.split)
        self.labels, self.step_cost, self.success_reward = labels, float(step_cost), float(success_reward)
        self.seed, self.index, self.episode = int(seed), -1, None
        cam = self.config.camera
        h, w = cam["height"], cam["width"]
        self.action_space = Discrete(4, ACTION_NAMES)
        self.observation_space = {
            "rgb": Box(0, 255, (h, w, 3), np.uint8),
            "depth": Box(0.0, np.inf, (h, w), np.float32),
            "pose": Box(-np.inf, np.inf, (3,), np.float64),
            "audio": Box(-np.inf, np.inf, (None, 2), np.float32),
        }
        if labels:
            self.observation_space["category"] = Box(0, 255, (h, w), np.uint8)
            self.observation_space["instance"] = Box(0, 65535, (h, w), np.uint16)

    def reset(self, seed=None, options=None):
        """Starts the next episode of the run (index 0 after a new seed), or options={"index": k}."""
        options = options or {}
        if seed is not None:
            if not isinstance(seed, (int, np.integer)) or seed < 0:
                raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
            self.seed, self.index = int(seed), -1
        unknown = set(options) - {"index"}
        if unknown:
            raise ValueError(f"unknown reset options {sorted(unknown)}: the one option is 'index'")
        index = options.get("index", self.index + 1)
        if not isinstance(index, (int, np.integer)) or index < 0:
            raise ValueError(f"options['index'] must be a non-negative integer, got {index!r}")
        self.index = int(index)
        self.episode = _sim.Episode(self.world, self.config, self.seed, self.index)
        obs = self._observe()
        obs["audio"] = self.episode.sound
        return obs, self._info(collided=False)

    def step(self, action):
        if self.episode is None:
            raise RuntimeError("call reset() before step()")
        if not self.action_space.contains(action) and not isinstance(action, (str, _sim.Action)):
            raise ValueError(f"unknown action {action!r}: expected 0..3 ({', '.join(ACTION_NAMES)})")
        if isinstance(action, np.integer):
            action = int(action)
        outcome = self.episode.act(action)
        reward = (self.success_reward if outcome["claim_succeeded"] else 0.0) - self.step_cost
        result = self.episode.result
        terminated = result["done"] and result["reason"] in ("found", "claims_exhausted")
        truncated = result["done"] and not terminated
        return self._observe(), reward, terminated, truncated, self._info(**outcome)

    def render(self):
        return None if self.episode is None else self.episode.view["rgb"]

    def close(self):
        self.episode = None

    def _observe(self):
        view = self.episode.view
        pose = self.episode.pose
        obs = {"rgb": view["rgb"], "depth": view["depth"],
               "pose": np.array([pose["x"], pose["y"], pose["yaw"]], dtype=np.float64)}
        if self.labels:
            obs["category"], obs["instance"] = view["category"], view["instance"]
        return obs

    def _info(self, **outcome):
        r = self.episode.result
        return {"episode_id": self.episode.episode_id, "scene": self.episode.scene.id, "step": self.episode.step,
                "success": r["success"], "reason": r["reason"], "path_length": r["path_length"],
                "shortest_path": r["shortest_path"], "min_actions": r["min_actions"], "spl": r["spl"],
                "sna": r["sna"], "spl_toolkit": r["spl_toolkit"], "sna_toolkit": r["sna_toolkit"],
                "collisions": r["collisions"], "found_claims": r["found_claims"], **outcome}
