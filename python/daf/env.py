"""daf.env: Find-Fallen episodes of the embedded simulator as an environment
with the Gymnasium API's shape (Gymnasium itself is not in Debian 12):

    env = daf.env.FindFallenEnv(split="train")
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(daf.env.MOVE_FORWARD)

Observations: the RGB-D view ("rgb" H x W x 3 uint8, "depth" H x W float32 m,
0 = no return), the pose ("pose": x, y, yaw in rad, float64), the camera's
height above the floor ("camera_height", m, float32: the torso moves it) and, at reset
only, the binaural sound ("audio": frames x 2 float32 at 44.1 kHz, heard at
the start pose). Ground-truth labels ("category", "instance") only with
labels=True: an agent being evaluated must not read them.

Reward: Find Fallen's, computed in C++ (sim_bridge/include/daf/sim/
find_fallen_reward.hpp; the config's `reward:` terms): -0.01 every action,
+10 for a FOUND claim that succeeds, and on an action that moved the agent at
least 1 cm, +1 or -1 by the sign of the change in its distance to the object.
`terminated` when the episode ends by a claim (found, or the last claim
failed), `truncated` when it runs out of actions; both from the C++ step.
info carries success, the path length, the SPL/SNA terms and their
references (shortest path, least actions): the benchmark's metrics come from
info, not from the reward.

VectorEnv(n, ...) steps n such episodes together on a C++ thread pool, with
the Gymnasium vector API's shape and batched numpy arrays that are views of
the C++ buffers (see its documentation).

The episodes are the simulator's own (daf.sim.Episode): the same seed and
index give the same room, fall, sound and views as `dafctl sim view` and
`dafctl sim serve`.
"""
import numpy as np

from daf import _sim

# Find Fallen's six actions; the torso's two come last so that the first four
# keep the numbers of the four-action contract (Find Fallen numbers them 3, 4
# and found 5: docs/simulator-contract.md).
MOVE_FORWARD, TURN_LEFT, TURN_RIGHT, FOUND, TORSO_UP, TORSO_DOWN = 0, 1, 2, 3, 4, 5
ACTION_NAMES = ("move_forward", "turn_left", "turn_right", "found", "torso_up", "torso_down")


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


def _episode_settings(config, split, reward, sim_config_dir):
    """The episode config (a YAML file or the built-in one, split and reward terms over it) and its world."""
    cfg = _sim.EpisodeConfig.load(config) if config else _sim.default_episode_config()
    if split is not None:
        cfg.split = split
    if reward:
        terms = cfg.reward
        unknown = set(reward) - {"step_cost", "success", "approach", "min_move"}
        if unknown:
            raise ValueError(f"unknown reward terms {sorted(unknown)}: step_cost, success, approach, min_move")
        for key, value in reward.items():
            setattr(terms, key, float(value))
        terms.validate()
        cfg.reward = terms
    directory = sim_config_dir or _sim.CONFIG_DIR
    world = _sim.EpisodeWorld.load(directory, cfg.families)
    for family in cfg.families:  # an unknown split fails here, not at reset
        _sim.family(family, directory).split_instances(cfg.split)
    return cfg, world


class FindFallenEnv:
    """Find-Fallen episodes; see the module's documentation."""

    metadata = {"render_modes": ["rgb_array"]}

    def __init__(self, config=None, split=None, seed=0, labels=False, reward=None, sim_config_dir=None, resolution=None):
        """config: an episode YAML (config/sim/serve.yaml's keys) or None for the built-in settings;
        split: train | val | test rooms (overrides the config's); seed: the run's seed, reset(seed=) changes it;
        reward: a dict of reward terms (step_cost, success, approach, min_move) over the config's;
        resolution: a square camera of that many pixels a side (the config's when None)."""
        self.config, self.world = _episode_settings(config, split, reward, sim_config_dir)
        if resolution is not None:
            self.config.set_resolution(int(resolution))
        self.labels = labels
        self.seed, self.index, self.episode = int(seed), -1, None
        cam = self.config.camera
        h, w = cam["height"], cam["width"]
        self.action_space = Discrete(len(ACTION_NAMES), ACTION_NAMES)
        self.observation_space = {
            "rgb": Box(0, 255, (h, w, 3), np.uint8),
            "depth": Box(0.0, np.inf, (h, w), np.float32),
            "pose": Box(-np.inf, np.inf, (3,), np.float64),
            "camera_height": Box(0.0, np.inf, (), np.float32),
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
        return obs, self._info(collided=False, torso_limit=False)

    def step(self, action):
        if self.episode is None:
            raise RuntimeError("call reset() before step()")
        if not self.action_space.contains(action) and not isinstance(action, (str, _sim.Action)):
            raise ValueError(f"unknown action {action!r}: expected 0..{len(ACTION_NAMES) - 1} ({', '.join(ACTION_NAMES)})")
        if isinstance(action, np.integer):
            action = int(action)
        outcome = self.episode.act(action)
        reward, terminated, truncated = outcome.pop("reward"), outcome.pop("terminated"), outcome.pop("truncated")
        return self._observe(), reward, terminated, truncated, self._info(**outcome)

    def render(self):
        return None if self.episode is None else self.episode.view["rgb"]

    def close(self):
        self.episode = None

    def _observe(self):
        view = self.episode.view
        pose = self.episode.pose
        obs = {"rgb": view["rgb"], "depth": view["depth"],
               "pose": np.array([pose["x"], pose["y"], pose["yaw"]], dtype=np.float64),
               "camera_height": np.float32(self.episode.camera_height)}
        if self.labels:
            obs["category"], obs["instance"] = view["category"], view["instance"]
        return obs

    def _info(self, **outcome):
        r = self.episode.result
        return {"episode_id": self.episode.episode_id, "scene": self.episode.scene.id, "step": self.episode.step,
                "success": r["success"], "reason": r["reason"], "path_length": r["path_length"],
                "shortest_path": r["shortest_path"], "min_actions": r["min_actions"], "spl": r["spl"],
                "sna": r["sna"], "spl_toolkit": r["spl_toolkit"], "sna_toolkit": r["sna_toolkit"],
                "collisions": r["collisions"], "height_adjustments": r["height_adjustments"],
                "torso_limits": r["torso_limits"], "found_claims": r["found_claims"], **outcome}


class VectorEnv:
    """n Find-Fallen episodes stepped together in C++ (sim_bridge/include/daf/sim/vector_env.hpp),
    with the shape of Gymnasium's vector API:

        envs = daf.env.VectorEnv(8, split="train", resolution=128)
        obs, info = envs.reset(seed=1)
        obs, reward, terminated, truncated, info = envs.step(actions)   # actions: int array (8,)

    Environment k plays episodes 0, 1, 2, ... of the seed daf.sim.vector_env_seed(seed, k) = seed * 1024 + k,
    exactly as FindFallenEnv(seed=that).reset() would, whatever n and threads.

    Observations are numpy views of the C++ buffers (read-only, rewritten in place by every step: copy
    what you keep): "rgb" n x H x W x 3 uint8, "depth" n x H x W float32 (m, 0 = no return), "pose"
    n x 3 float64 (x, y, yaw), "camera_height" n float32 (m), "audio" n x max_audio_frames x 2 float32
    (the episode's sound at the start pose, 44.1 kHz, zero-padded; written at each reset) with its length
    in "audio_frames" n int32, "episode_step" n int32 (actions so far in the episode); with labels=True
    also "category" and "instance" (ground truth: not for an agent under evaluation).

    Autoreset, same step (Gymnasium 0.29's vector envs, Gymnasium 1.x's AutoresetMode.SAME_STEP): when
    an action ends environment k's episode, reward[k], terminated[k], truncated[k] are that action's, the
    next episode starts at once and obs holds its first observation. info["_final_observation"][k] is
    then True, info["final_observation"][k] the old episode's last observation and info["final_info"][k]
    its metrics (success, spl, sna, ..., as FindFallenEnv's info). The step's rewards, flags and the
    per-environment info arrays are numpy arrays of length n.

    Bad input is refused before anything steps: n outside 1..MAX_ENVS, a resolution other than 64,
    128, 256 or 300 (ValueError); actions that are not an integer numpy array (TypeError), of another
    length, or out of 0..3 (ValueError). step() releases the GIL while the pool steps.

    shading="flat" draws each surface in its base colour (no procedural patterns; depth and labels
    unchanged): 1.6 x the steps a second at 128 and 300 px, for training; the default "textured" (or the config's
    camera.shading) is the benchmark's look, the one the stack's simulator shows a policy at play.

    model= (a daf.model.Model, or a model directory such as "models/daf"): the DAF's inference and belief
    of each episode's sound, computed once per episode at its reset (Model.analyse at the start pose, as
    sound perception publishes them), join the observation: "sound_category_prob" n x 30 and
    "sound_material_prob" n x 10 float32, "sound_position" n x 2 float64 (the point estimate, world
    frame), "sound_latent" n x Z float32 (the latent's mean), "belief" n x C x C float32 (the belief's
    probability over the loss-map grid, in the start pose's egocentric frame) and "belief_point" n x 2
    float64 (its point, world frame). They are computed after the step: with a directory, on `threads`
    Model instances side by side (one LibTorch thread each; Python threads, the GIL released); with a
    Model, on it alone.
    """

    MAX_ENVS = _sim.MAX_VECTOR_ENVS
    RESOLUTIONS = tuple(_sim.VECTOR_ENV_RESOLUTIONS)

    def __init__(self, num_envs, config=None, split=None, seed=0, resolution=128, threads=2, labels=False,
                 reward=None, sim_config_dir=None, max_audio_frames=None, model=None, shading=None):
        if not isinstance(num_envs, (int, np.integer)) or isinstance(num_envs, bool) or not 1 <= num_envs <= self.MAX_ENVS:
            raise ValueError(f"num_envs must be an integer in 1..{self.MAX_ENVS}, got {num_envs!r}")
        if resolution not in self.RESOLUTIONS:
            raise ValueError(f"resolution {resolution!r} not supported: one of {', '.join(map(str, self.RESOLUTIONS))}")
        if not isinstance(threads, (int, np.integer)) or threads < 1:
            raise ValueError(f"threads must be a positive integer, got {threads!r}")
        self.config, self.world = _episode_settings(config, split, reward, sim_config_dir)
        self.config.set_resolution(int(resolution))
        if shading is not None:
            self.config.set_shading(shading)
        extra = {} if max_audio_frames is None else {"max_audio_frames": int(max_audio_frames)}
        self._env = _sim.VectorEnv(self.world, self.config, int(num_envs), threads=int(threads), labels=labels, **extra)
        self.num_envs, self.labels, self.seed = int(num_envs), labels, int(seed)
        self._buffers = self._env.buffers()
        for array in self._buffers.values():
            array.flags.writeable = False
        h = w = int(resolution)
        self.single_action_space = Discrete(len(ACTION_NAMES), ACTION_NAMES)
        self.single_observation_space = {
            "rgb": Box(0, 255, (h, w, 3), np.uint8),
            "depth": Box(0.0, np.inf, (h, w), np.float32),
            "pose": Box(-np.inf, np.inf, (3,), np.float64),
            "camera_height": Box(0.0, np.inf, (), np.float32),
            "audio": Box(-np.inf, np.inf, (self._env.max_audio_frames, 2), np.float32),
            "audio_frames": Box(0, self._env.max_audio_frames, (), np.int32),
            "episode_step": Box(0, self.config.max_steps, (), np.int32),
        }
        if labels:
            self.single_observation_space["category"] = Box(0, 255, (h, w), np.uint8)
            self.single_observation_space["instance"] = Box(0, 65535, (h, w), np.uint16)
        self._obs = {key: self._buffers[key] for key in self.single_observation_space}
        self._models, self._hearing = [], None
        if model is not None:
            import daf.model  # LibTorch loads only when the sound's inference is asked for
            # A directory: one instance per pool thread (each on one LibTorch thread), so that the episodes
            # starting in one step are heard side by side; a Model given is used alone.
            self._models = ([daf.model.Model(model, threads=1) for _ in range(int(threads))] if isinstance(model, str)
                            else [model])
            if not self._models[0].has_belief:
                raise ValueError(f"{self._models[0].dir}: the model has no belief calibration (dafctl calibrate adds one)")
            if len(self._models) > 1:
                import concurrent.futures
                import queue
                self._hearing = concurrent.futures.ThreadPoolExecutor(max_workers=len(self._models))
                self._free_models = queue.SimpleQueue()
                for m in self._models:
                    self._free_models.put(m)
        self._started = False

    def reset(self, seed=None, options=None):
        """Every environment to episode 0 of its seed (seed given here, or the constructor's)."""
        if options:
            raise ValueError(f"unknown reset options {sorted(options)}: VectorEnv.reset takes none")
        if seed is not None:
            if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0:
                raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
            self.seed = int(seed)
        self._env.reset(self.seed)
        self._started = True
        self._hear(range(self.num_envs))
        return self._obs, self._info(final=False)

    def step(self, actions):
        if not self._started:
            raise RuntimeError("call reset() before step()")
        self._env.step(np.asarray(actions))
        b = self._buffers
        if self._models:
            self._hear(np.flatnonzero(b["reset_mask"]))
        return (self._obs, b["reward"].copy(), b["terminated"].astype(bool), b["truncated"].astype(bool),
                self._info(final=True))

    def _hear(self, envs):
        """The DAF's inference and belief of environments ENVS's new episodes, into the observation."""
        if not self._models:
            return
        b = self._buffers

        def analyse(k, model):
            clip = np.ascontiguousarray(b["audio"][k, :b["audio_frames"][k]])
            return model.analyse(clip, 44100, [float(v) for v in b["pose"][k]])  # releases the GIL

        def analyse_free(k):
            model = self._free_models.get()
            try:
                return analyse(k, model)
            finally:
                self._free_models.put(model)

        envs = list(envs)
        if self._hearing is not None and len(envs) > 1:
            results = list(self._hearing.map(analyse_free, envs))
        else:
            results = [analyse(k, self._models[0]) for k in envs]
        for k, a in zip(envs, results):
            inf, belief = a["inference"], a["belief"]
            if "belief" not in self._obs:
                n, z, cells = self.num_envs, len(inf["latent_mean"]), belief["probability"].shape[0]
                for key, shape, dtype in (("sound_category_prob", (n, len(inf["category_prob"])), np.float32),
                                          ("sound_material_prob", (n, len(inf["material_prob"])), np.float32),
                                          ("sound_position", (n, 2), np.float64), ("sound_latent", (n, z), np.float32),
                                          ("belief", (n, cells, cells), np.float32), ("belief_point", (n, 2), np.float64)):
                    self._obs[key] = np.zeros(shape, dtype)
                    self.single_observation_space[key] = Box(-np.inf, np.inf, shape[1:], dtype)
            self._obs["sound_category_prob"][k] = inf["category_prob"]
            self._obs["sound_material_prob"][k] = inf["material_prob"]
            self._obs["sound_position"][k] = inf["world"]
            self._obs["sound_latent"][k] = inf["latent_mean"]
            self._obs["belief"][k] = belief["probability"]
            self._obs["belief_point"][k] = belief["point_world"]

    def episode(self, k):
        """Environment k's current daf.sim.Episode (its record, scene, trial)."""
        return self._env.episode(int(k))

    def close(self):
        self._started = False
        if self._hearing is not None:
            self._hearing.shutdown()

    def _info(self, final):
        b = self._buffers
        info = {key: b[key].copy() for key in ("episode_id", "episode_index", "collided", "torso_limit", "claim",
                                                "claim_succeeded")}
        info["reset"] = b["reset_mask"].astype(bool)
        if final:
            ended = info["reset"]
            info["_final_observation"] = info["_final_info"] = ended
            info["final_observation"] = np.full(self.num_envs, None, dtype=object)
            info["final_info"] = np.full(self.num_envs, None, dtype=object)
            for k in np.flatnonzero(ended):
                f = self._env.final(int(k))
                info["final_observation"][k] = {key: f.pop(key) for key in ("rgb", "depth", "pose", "camera_height")}
                info["final_info"][k] = f
        return info
