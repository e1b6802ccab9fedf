#!/usr/bin/python3
"""The DAF's sound features against scipy, in one process, on one core:
|scipy.signal.stft(x, 44100, nperseg=512, noverlap=384)| and
scipy.signal.welch(x, 44100) of a 2-channel 2 s clip against daf.features'
stft and welch (the C++ of components/audio through the binding, so ours
pays the binding's copies too). Rounds alternate the two, which goes first
alternating too, so a noisy machine's drift hits both; the figure is the
median of the per-round ratios, each round's times the median of CALLS calls.

scipy gets its best conditions: float32 input (it then computes in single
precision; ours stays double inside), one core for both, and glibc told to
keep freed memory (MALLOC_MMAP_THRESHOLD_, MALLOC_TRIM_THRESHOLD_, set
before the interpreter starts: the script restarts itself with them), for
otherwise every call's large arrays come back from the kernel page by page
and scipy runs 5 to 10 times slower.

    PYTHONPATH=build/release/python tools/bench_features.py [--rounds 9] [--calls 40] [--path best|avx2|portable] [--json OUT]
"""
import argparse
import json
import os
import statistics
import sys
import time

KEEP_MEMORY = {"MALLOC_MMAP_THRESHOLD_": str(32 << 20), "MALLOC_TRIM_THRESHOLD_": str(1 << 30), "OMP_NUM_THREADS": "1"}


def per_call_ms(f, calls):
    for _ in range(3):  # warm: plans, caches, the allocator's arena
        f()
    times = []
    for _ in range(calls):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=9)
    ap.add_argument("--calls", type=int, default=40)
    ap.add_argument("--core", type=int, default=0, help="the one core both run on")
    ap.add_argument("--path", choices=["best", "avx2", "portable"], default="best",
                    help="which compiled loops to time: the best the CPU has (the default), AVX2 or the portable ones")
    ap.add_argument("--json", help="write the figures here")
    a = ap.parse_args()
    if any(os.environ.get(k) != v for k, v in KEEP_MEMORY.items()):
        os.execve(sys.executable, [sys.executable] + sys.argv, {**os.environ, **KEEP_MEMORY})
    os.sched_setaffinity(0, {a.core})

    import numpy as np
    import scipy
    import scipy.signal as sg

    import daf.features

    daf.features.use_simd_path(a.path)
    x = (np.random.default_rng(1).standard_normal((2, 88200)) * 0.3).astype(np.float32)
    theirs = lambda: (np.abs(sg.stft(x, 44100, nperseg=512, noverlap=384)[2]), sg.welch(x, 44100)[1])
    ours = lambda: (daf.features.stft(x), daf.features.welch(x, 44100.0))
    # The same numbers first (the test suite checks 1e-5 relative on many signals; this is a sanity check).
    s, p = theirs()
    o_s, o_p = ours()
    assert np.allclose(o_s, s, rtol=1e-4, atol=1e-6 * s.max()) and np.allclose(o_p, p, rtol=1e-4, atol=1e-6 * p.max())

    rows = []
    for r in range(a.rounds):
        order = [("ours", ours), ("scipy", theirs)] if r % 2 == 0 else [("scipy", theirs), ("ours", ours)]
        t = {name: per_call_ms(f, a.calls) for name, f in order}
        rows.append({"ours_ms": t["ours"], "scipy_ms": t["scipy"], "ratio": t["scipy"] / t["ours"]})
    ratio = statistics.median(row["ratio"] for row in rows)
    span = lambda k: (min(row[k] for row in rows), max(row[k] for row in rows))
    print(f"features of a 2-channel 2 s clip, one core ({daf.features.simd_path()} loops), {a.rounds} alternating rounds "
          f"of {a.calls} calls:")
    print("  ours (daf.features stft + welch): %.2f to %.2f ms per call" % span("ours_ms"))
    print("  scipy %s (stft + welch):          %.2f to %.2f ms per call" % ((scipy.__version__,) + span("scipy_ms")))
    print(f"  median ratio scipy / ours: {ratio:.2f} (target: at least 5)")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"rounds": rows, "median_ratio": ratio, "simd_path": daf.features.simd_path(),
                       "scipy": scipy.__version__, "environment": KEEP_MEMORY}, f, indent=2)


if __name__ == "__main__":
    main()
