#!/usr/bin/python3
"""`dafctl features` against scipy: |scipy.signal.stft(x, fs, nperseg=512,
noverlap=384)| and scipy.signal.welch(x, fs) within 1e-5 relative, on random
signals (float32 and 16-bit PCM WAV, several lengths, 1 and 2 channels) and
on simulated impact sounds (`dafctl sim impact`).
Usage: check_features_scipy.py DAFCTL OUTDIR   (needs Debian's python3-scipy)"""
import os
import subprocess
import sys

import numpy as np
import scipy.io.wavfile as wavfile
import scipy.signal as signal

RTOL = 1e-5


def reference(x, fs):
    x = x.astype(np.float64).T  # channels first, computed in float64 from the file's samples
    _, _, z = signal.stft(x, fs, nperseg=512, noverlap=384)
    _, p = signal.welch(x, fs)
    return np.abs(z), p


def compare(name, ours, theirs):
    if ours.shape != theirs.shape:
        return f"{name}: shape {ours.shape} != scipy's {theirs.shape}"
    floor = 1e-12 * np.max(np.abs(theirs))  # exact zeros (digital silence) compare absolutely
    rel = np.abs(ours - theirs) / np.maximum(np.abs(theirs), floor)
    worst = float(np.max(rel)) if rel.size else 0.0
    return None if worst <= RTOL else f"{name}: max relative error {worst:.3g} > {RTOL}"


def main():
    dafctl, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    rng = np.random.default_rng(7)
    cases = []
    for n, ch in ((88200, 2), (12345, 2), (600, 1), (44100, 1)):
        x = rng.standard_normal((n, ch)).astype(np.float32) * 0.3
        path = os.path.join(out, f"noise_{n}_{ch}.wav")
        wavfile.write(path, 44100, x if ch > 1 else x[:, 0])
        cases.append(path)
    pcm = (rng.standard_normal((30000, 2)) * 8000).clip(-32768, 32767).astype(np.int16)
    wavfile.write(os.path.join(out, "pcm16.wav"), 44100, pcm)
    cases.append(os.path.join(out, "pcm16.wav"))
    for seed in (1, 2):
        path = os.path.join(out, f"impact_{seed}.wav")
        subprocess.run([dafctl, "sim", "impact", "--family", "kitchen", "--seed", str(seed), "--out", path],
                       check=True, stdout=subprocess.DEVNULL)
        cases.append(path)
    failures = 0
    for path in cases:
        fs, x = wavfile.read(path)
        if x.dtype == np.int16:
            x = x.astype(np.float32) / 32768.0  # what a PCM reader gives
        if x.ndim == 1:
            x = x[:, None]
        stft_path, psd_path = path + ".stft.npy", path + ".psd.npy"
        subprocess.run([dafctl, "features", path, "--stft", stft_path, "--psd", psd_path], check=True,
                       stdout=subprocess.DEVNULL)
        s_ref, p_ref = reference(x, fs)
        problems = [m for m in (compare("stft", np.load(stft_path), s_ref), compare("psd", np.load(psd_path), p_ref)) if m]
        failures += bool(problems)
        print(("FAIL " if problems else "ok   ") + os.path.basename(path) + (": " + "; ".join(problems) if problems else
              f": stft {np.load(stft_path).shape}, psd {np.load(psd_path).shape}"))
    print(f"{len(cases) - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
