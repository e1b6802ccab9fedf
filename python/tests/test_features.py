"""daf.features against scipy.signal (the independent truth), as
tests/reference/check_features_scipy.py checks `dafctl features`."""
import numpy as np
import pytest
import scipy.signal as signal

import daf.features as features

RTOL = 1e-5


def assert_close(ours, theirs):
    assert ours.shape == theirs.shape
    floor = 1e-12 * np.max(np.abs(theirs))
    rel = np.abs(ours - theirs) / np.maximum(np.abs(theirs), floor)
    assert float(np.max(rel)) <= RTOL


@pytest.mark.parametrize("n", [44100, 12345, 600])
def test_stft_magnitude_equals_scipy(n):
    x = (np.random.default_rng(n).standard_normal((2, n)) * 0.3).astype(np.float32)
    _, _, z = signal.stft(x.astype(np.float64), 44100, nperseg=512, noverlap=384)
    ours = features.stft(x)
    assert ours.dtype == np.float32
    assert_close(ours, np.abs(z))
    assert_close(features.stft(x[1]), np.abs(z[1]))  # one channel, 1-D


@pytest.mark.parametrize("n,fs", [(44100, 44100.0), (3000, 16000.0)])
def test_welch_equals_scipy(n, fs):
    x = (np.random.default_rng(n).standard_normal((2, n)) * 0.3).astype(np.float32)
    _, p = signal.welch(x.astype(np.float64), fs)
    assert_close(features.welch(x, fs), p)


def test_clip_features_are_the_per_channel_features():
    clip = (np.random.default_rng(3).standard_normal((20000, 2)) * 0.1).astype(np.float32)
    f = features.clip_features(clip)
    left_first = np.ascontiguousarray(clip.T)
    np.testing.assert_array_equal(f["stft"], features.stft(left_first))
    np.testing.assert_array_equal(f["psd"], features.welch(left_first))


def test_results_own_their_memory_without_a_copy():
    s = features.stft(np.zeros(2048, np.float32))
    assert s.flags["OWNDATA"] is False and s.base is not None  # a capsule holding the C++ vector


def test_bad_signals_are_named():
    with pytest.raises(TypeError, match="float32, got float64"):
        features.stft(np.zeros(1000))
    with pytest.raises(ValueError, match="1-D .* or 2-D"):
        features.stft(np.zeros((1, 1, 10), np.float32))
    with pytest.raises(ValueError, match="at least 256 samples"):
        features.welch(np.zeros(100, np.float32))
    with pytest.raises(ValueError, match="fs must be positive"):
        features.welch(np.zeros(1000, np.float32), -1.0)


def wide_range_signal(scale):
    """A decaying 2 kHz tone over noise 120 dB below it, times `scale`: bins
    from the peak to far below it, as an impact sound has them."""
    rng = np.random.default_rng(11)
    t = np.arange(30000) / 44100.0
    x = np.sin(2 * np.pi * 2000 * t) * np.exp(-t / 0.05) + 1e-6 * rng.standard_normal(t.size)
    return (np.stack([x, x[::-1]]) * scale).astype(np.float32)


# Ordinary levels, and levels whose magnitudes leave the range the float
# square root handles (spectral.cpp: below 2.5e-29, above 4e9), which take
# the double root.
@pytest.mark.parametrize("scale", [0.5, 1e-27, 1e13])
def test_the_portable_and_the_vector_loops_give_the_same_bits_and_scipy(scale):
    x = wide_range_signal(scale)
    _, _, z = signal.stft(x.astype(np.float64), 44100, nperseg=512, noverlap=384)
    _, p = signal.welch(x.astype(np.float64), 44100)
    try:
        best = features.simd_path()
        fast = (features.stft(x), features.welch(x))
        features.use_simd_path("avx2")  # where the CPU has no AVX2, the portable loops again
        assert features.simd_path() in ("avx2", "portable")
        avx2 = (features.stft(x), features.welch(x))
        features.use_simd_path("portable")
        assert features.simd_path() == "portable"
        portable = (features.stft(x), features.welch(x))
    finally:
        features.use_simd_path("best")
    assert features.simd_path() == best
    for ours in (fast, avx2, portable):
        assert_close(ours[0], np.abs(z))
        if p.max() > 1e-30:  # at 1e-27 the PSD (about 1e-58) is below what a float holds: zeros, as before
            assert_close(ours[1], p)
    for other in (avx2, portable):
        np.testing.assert_array_equal(fast[0], other[0])
        np.testing.assert_array_equal(fast[1], other[1])


def test_an_unknown_loop_path_is_named():
    with pytest.raises(ValueError, match="expected 'best', 'avx2' or 'portable', got 'sse9'"):
        features.use_simd_path("sse9")
