#!/usr/bin/python3
"""The Python binding's cost against the C++ it wraps, measured in one run:
daf.env's step against the C++ episode step (bench_sim sim/episode_step, the
same episodes and actions), daf.env.VectorEnv's step against the C++ vector
step (bench_sim sim/vector_step_envs_side_claims_flat/8/128/0/0: 8 environments at
128 px on 2 threads, the same actions), and daf.model's clip-to-loss-map
against the same path in C++ (bench_daf daf/sound_to_loss_map, one thread).
It also reports the vector environment's memory per environment at 128 px:
the resident growth of 16 environments (with their world and pool) over 16,
and the marginal cost of one more (16 less 1, over 15). Rounds alternate
C++ and Python so that a noisy machine's drift hits both; the figure is the
median of the per-round ratios.

    PYTHONPATH=build/release/python tools/bench_python.py build/release [--rounds 5] [--json OUT]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

import numpy as np


def cpp_ms(binary, name):
    """(ms per iteration, iterations) of one Google Benchmark."""
    out = subprocess.run([binary, f"--benchmark_filter=^{name}$", "--benchmark_format=json",
                          "--benchmark_min_time=2"], check=True, capture_output=True, text=True).stdout
    run = json.loads(out)["benchmarks"][0]
    scale = {"ms": 1.0, "us": 1e-3, "ns": 1e-6, "s": 1e3}[run["time_unit"]]
    return run["real_time"] * scale, run["iterations"]


def python_step_ms(env, steps):
    """STEPS steps as BM_EpisodeStep takes them (the same count, so the same mix): episode k of seed 1 all
    forward when k % 3 == 0, else all left, a new episode after 190 actions; resets are not timed."""
    import daf.env
    times, k = [], 0
    env.reset(seed=1, options={"index": 0})
    for _ in range(steps):
        if env.episode.done or env.episode.step >= 190:
            k += 1
            env.reset(options={"index": k})
        action = daf.env.MOVE_FORWARD if k % 3 == 0 else daf.env.TURN_LEFT
        t0 = time.perf_counter()
        env.step(action)
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.mean(times)


VECTOR = "sim/vector_step_envs_side_claims_flat/8/128/0/0/real_time"


def python_vector_step_ms(steps):
    """STEPS vector steps as BM_VectorStep takes them: 8 train environments of seed 1 at 128 px on 2 threads,
    environment k's action at step t (7 t + 3 k + (t k) mod 5) mod 3."""
    import daf.env
    envs = daf.env.VectorEnv(8, split="train", resolution=128, threads=2)
    envs.reset(seed=1)
    k = np.arange(8)
    t0 = time.perf_counter()
    for t in range(steps):
        envs.step((7 * t + 3 * k + (t * k) % 5) % 3)
    return 1e3 * (time.perf_counter() - t0) / steps


def resident_mb():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def vector_growth_mb(n):
    """Resident growth of a VectorEnv of n environments at 128 px (its world, pool and buffers) after 300
    steps through resets and long episodes."""
    import daf.env
    before = resident_mb()
    envs = daf.env.VectorEnv(n, split="train", resolution=128, threads=2)
    envs.reset(seed=2)
    k = np.arange(n)
    for t in range(300):
        envs.step((7 * t + 3 * k + (t * k) % 5) % 4)
    return resident_mb() - before, envs


def vector_memory_mb(n=16):
    """(the whole of a VectorEnv of n over n, the marginal cost of one more environment): the second is the
    growth of n environments less that of one, over n - 1 (each has its own world and pool, which cancel)."""
    one, keep_one = vector_growth_mb(1)
    many, keep_many = vector_growth_mb(n)
    del keep_one, keep_many
    return many / n, (many - one) / (n - 1)


def python_loss_map_ms(model, clip, calls):
    for _ in range(5):  # warm
        model.loss_map(clip)
    t0 = time.perf_counter()
    for _ in range(calls):
        model.loss_map(clip)
    return 1e3 * (time.perf_counter() - t0) / calls


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--json")
    a = ap.parse_args()
    sys.path.insert(0, os.path.join(a.build, "python"))
    import daf
    import daf.env
    import daf.model

    env = daf.env.FindFallenEnv()  # the built-in settings, as bench_sim
    model = daf.model.Model(os.path.join(daf.SOURCE_DIR, "models", "daf"), threads=1)
    rng = np.random.default_rng(5)
    decay = np.exp(-np.arange(66150) / 8000.0)[:, None]
    clip = (0.3 * rng.standard_normal((66150, 2)) * decay).astype(np.float32)  # as BM_SoundToLossMap's

    rows = {"step": [], "vector_step": [], "loss_map": []}
    bench_sim, bench_daf = os.path.join(a.build, "bin", "bench_sim"), os.path.join(a.build, "bin", "bench_daf")
    for r in range(a.rounds):
        c_step, steps = cpp_ms(bench_sim, "sim/episode_step")
        p_step = python_step_ms(env, steps)
        c_vec, vec_steps = cpp_ms(bench_sim, VECTOR)
        p_vec = python_vector_step_ms(vec_steps)
        rows["vector_step"].append((c_vec, p_vec))
        c_map, calls = cpp_ms(bench_daf, "daf/sound_to_loss_map/threads/1/real_time")
        p_map = python_loss_map_ms(model, clip, calls)
        rows["step"].append((c_step, p_step))
        rows.setdefault("iterations", []).append((steps, vec_steps, calls))
        rows["loss_map"].append((c_map, p_map))
        print(f"round {r + 1}: step C++ {c_step:.3f} ms, daf.env {p_step:.3f} ms ({p_step / c_step:.3f});"
              f" vector step C++ {c_vec:.3f} ms, VectorEnv {p_vec:.3f} ms ({p_vec / c_vec:.3f});"
              f" loss map C++ {c_map:.2f} ms, daf.model {p_map:.2f} ms ({p_map / c_map:.3f})", flush=True)
    summary = {}
    iterations = rows.pop("iterations")
    for key, pairs in rows.items():
        ratio = statistics.median(p / c for c, p in pairs)
        summary[key] = {"cpp_ms": [c for c, _ in pairs], "python_ms": [p for _, p in pairs], "median_ratio": ratio}
        print(f"{key}: Python / C++ median ratio {ratio:.3f} over {a.rounds} rounds (target <= 1.10)")
    summary["iterations_per_round"] = iterations
    whole, marginal = vector_memory_mb()
    summary["vector_env_mb_per_env_128px"] = {"whole_over_16": whole, "marginal": marginal}
    print(f"VectorEnv memory at 128 px: {whole:.1f} MB per environment of 16 with its world and pool, "
          f"{marginal:.1f} MB for each one more (target <= 64)")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(summary, f, indent=2)


if __name__ == "__main__":
    main()
