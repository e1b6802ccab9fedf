#!/usr/bin/python3
"""Independent check of `dafctl sim rir`: T30 measured with scipy (3rd-order
Butterworth octave filters, Schroeder integration, -5 to -35 dB fit) is within
10 % of Eyring's formula with air absorption, at 500 Hz, 1 kHz and 2 kHz.
Usage: check_rt60_scipy.py DAFCTL OUTDIR   (needs Debian's python3-scipy)"""
import os
import subprocess
import sys

import numpy as np
import scipy.io.wavfile as wavfile
import scipy.signal as signal

AIR = {500: 0.6e-3, 1000: 1.0e-3, 2000: 1.9e-3}  # energy attenuation per metre
ROOMS = [((4, 4, 2.5), 0.3), ((7, 5, 2.8), 0.15), ((10, 8, 3.2), 0.1)]


def t30(h, fs, band):
    sos = signal.butter(3, [band / np.sqrt(2), band * np.sqrt(2)], btype="band", fs=fs, output="sos")
    y = signal.sosfilt(sos, h)
    energy = np.cumsum(y[::-1] ** 2)[::-1]
    decay = 10 * np.log10(energy / energy[0])
    i5, i35 = np.argmax(decay <= -5), np.argmax(decay <= -35)
    t = np.arange(len(decay)) / fs
    return -60 / np.polyfit(t[i5:i35 + 1], decay[i5:i35 + 1], 1)[0]


def main():
    dafctl, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    failures = 0
    for (l, w, h), alpha in ROOMS:
        v, s = l * w * h, 2 * (l * w + w * h + l * h)
        pairs = [((0.2 * l, 0.3 * w, 0.4 * h), (0.7 * l, 0.6 * w, 0.5 * h)),
                 ((0.8 * l, 0.2 * w, 0.3 * h), (0.3 * l, 0.75 * w, 0.55 * h))]
        rirs = []
        for k, (src, lis) in enumerate(pairs):
            path = os.path.join(out, f"rir_{l}_{alpha}_{k}.wav")
            subprocess.run([dafctl, "sim", "rir", "--room", f"{l},{w},{h}", "--absorption", str(alpha),
                            "--source", ",".join(map(str, src)), "--listener", ",".join(map(str, lis)),
                            "--seed", str(k + 1), "--out", path], check=True, stdout=subprocess.DEVNULL)
            rirs.append(wavfile.read(path))
        for band in (500, 1000, 2000):
            measured = [t30(rir.astype(float), fs, band) for fs, rir in rirs]
            eyring = 24 * np.log(10) / 343.0 * v / (-s * np.log(1 - alpha) + 4 * AIR[band] * v)
            ratio = np.mean(measured) / eyring
            ok = abs(ratio - 1) <= 0.10
            failures += not ok
            print(f"{'ok  ' if ok else 'FAIL'} room {l}x{w}x{h} alpha {alpha} {band:5d} Hz: "
                  f"scipy T30 {np.mean(measured):.3f} s, Eyring {eyring:.3f} s, ratio {ratio:.3f}")
    print(f"{9 - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
