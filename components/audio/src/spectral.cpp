#include "daf/audio/spectral.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <memory>

#include "lane_fft.hpp"

namespace daf::audio {

namespace {

// Frames are taken kBlock at a time whatever the vector width, so that the
// Welch sums group their segments the same way on every path (the STFT's
// frames do not depend on each other at all).
constexpr std::size_t kBlock = 8;

// Periodic Hann (scipy's get_window('hann', n), sym=False).
std::vector<double> hann(std::size_t n) {
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i) w[i] = 0.5 - 0.5 * std::cos(2 * M_PI * static_cast<double>(i) / static_cast<double>(n));
  return w;
}

// What one size needs, made once per thread: the transform's constants, the
// window, and its sum and sum of squares (the STFT's and the PSD's scales).
struct SizeState {
  lanes::RealFftPlan plan;
  std::vector<double> window;
  double window_sum = 0, window_power = 0;
  explicit SizeState(std::size_t n) : plan(n), window(hann(n)) {
    for (const double v : window) window_sum += v, window_power += v * v;
  }
};

SizeState& state_for(std::size_t n) {
  static thread_local std::vector<std::unique_ptr<SizeState>> states;
  for (auto& s : states)
    if (s->plan.n == n) return *s;
  states.push_back(std::make_unique<SizeState>(n));
  return *states.back();
}

// The channel as rows of `hop` samples, stored column by column:
// data[c * row_count + r] is sample r * hop + c - offset of the channel
// (zero outside it). Sample s of the frames f0, f0 + 1, ..., each starting
// a hop after the last, is then a run of floats at column s % hop, row
// f0 + s / hop: one load a sample for all lanes.
struct Rows {
  std::vector<float> data;
  std::vector<std::uint32_t> at;  // s -> (s % hop) * row_count + s / hop, for s < frame length
  std::size_t row_count = 0;

  void fill(const float* x, std::size_t n, std::size_t stride, std::size_t frames, std::size_t length, std::size_t hop, long offset) {
    row_count = (frames + kBlock - 1) / kBlock * kBlock + (length - 1) / hop + 1;
    data.resize(row_count * hop);
    for (std::size_t r = 0; r < row_count; ++r) {
      const long first = static_cast<long>(r * hop) - offset;
      if (first >= 0 && first + static_cast<long>(hop) <= static_cast<long>(n)) {
        const float* in = x + static_cast<std::size_t>(first) * stride;
        for (std::size_t c = 0; c < hop; ++c) data[c * row_count + r] = in[c * stride];
        continue;
      }
      for (std::size_t c = 0; c < hop; ++c) {
        const long i = first + static_cast<long>(c);
        data[c * row_count + r] = i >= 0 && i < static_cast<long>(n) ? x[static_cast<std::size_t>(i) * stride] : 0.0f;
      }
    }
    at.resize(length);
    for (std::size_t s = 0; s < length; ++s) at[s] = static_cast<std::uint32_t>((s % hop) * row_count + s / hop);
  }
  template <std::size_t W>
  [[gnu::always_inline]] typename lanes::Lanes<W>::Vec lanes_at(std::size_t first_frame, std::size_t s) const {
    typename lanes::Lanes<W>::VecF v;
    std::memcpy(&v, data.data() + at[s] + first_frame, sizeof v);
    return __builtin_convertvector(v, typename lanes::Lanes<W>::Vec);
  }
};

// |z| * scale as a float, the square root taken in single precision (a
// quarter of double's cost) of |z|^2 scale^2 2^64: the exact powers of two
// keep it a normal float for any |z| * scale from 2.5e-29 to 4e9, and the
// result is within 1e-7 relative of the double root. Outside that range the
// double root is taken.
constexpr double kUp = 0x1p64;
constexpr float kDown = 0x1p-32f;
constexpr double kFloatLow = 0x1p-126, kFloatHigh = 0x1p126;

[[gnu::always_inline]] inline float magnitude(double power, double scale, double scale2) {
  const double v = power * scale2 * kUp;
  if (v == 0 || (v >= kFloatLow && v <= kFloatHigh)) return std::sqrt(static_cast<float>(v)) * kDown;
  return static_cast<float>(std::sqrt(power) * scale);
}

// Every lane's magnitude() at once, for lanes in range (v zero or a normal
// float in every lane, which the caller has checked).
template <std::size_t W>
[[gnu::always_inline]] inline void float_roots(const typename lanes::Lanes<W>::Vec& power, double scale2, float* out) {
  const auto v = __builtin_convertvector(power * scale2 * kUp, typename lanes::Lanes<W>::VecF);
  typename lanes::Lanes<W>::VecF root;
  for (std::size_t l = 0; l < W; ++l) root[l] = __builtin_sqrtf(v[l]);
  root *= kDown;
  std::memcpy(out, &root, sizeof root);
}

// The two features' bodies, for vectors of W lanes, compiled once per
// instruction set below.
template <std::size_t W>
[[gnu::always_inline]] inline void stft_body(const float* x, std::size_t n, std::size_t stride, float* out, std::size_t nperseg,
                                             std::size_t hop) {
  using Vec = typename lanes::Lanes<W>::Vec;
  const SizeState& st = state_for(nperseg);
  const std::size_t frames = stft_frames(n, nperseg, hop), bins = nperseg / 2 + 1;
  const double scale = 1.0 / st.window_sum, scale2 = scale * scale;
  static thread_local Rows rows;
  rows.fill(x, n, stride, frames, nperseg, hop, static_cast<long>(nperseg / 2));
  static thread_local lanes::VecArray<W> re, im, power;  // scratch; power: a block's |z|^2, bin by bin
  re.resize(nperseg / 2), im.resize(nperseg / 2), power.resize(bins);
  static thread_local std::vector<float> block;  // the last frames' magnitudes, bin by bin
  block.resize(bins * W);
  const double* w = st.window.data();
  for (std::size_t f0 = 0; f0 < frames; f0 += W) {
    Vec smallest = Vec{} + kFloatHigh, largest = Vec{};  // over the nonzero v of the frames
    lanes::real_fft(
        st.plan, re.data(), im.data(), [&](std::size_t s) { return rows.lanes_at<W>(f0, s) * w[s]; },
        [&](std::size_t k, Vec r, Vec i) {
          power[k] = r * r + i * i;
          const Vec v = power[k] * scale2 * kUp;
          const Vec nonzero = v == 0 ? Vec{} + kFloatHigh : v;
          smallest = nonzero < smallest ? nonzero : smallest;
          largest = v > largest ? v : largest;
        });
    bool in_range = true;
    for (std::size_t l = 0; l < W; ++l) in_range &= smallest[l] >= kFloatLow && largest[l] <= kFloatHigh;
    const bool whole = frames - f0 >= W;
    for (std::size_t k = 0; k < bins; ++k) {
      float* to = whole ? out + k * frames + f0 : block.data() + k * W;
      if (in_range) {
        float_roots<W>(power[k], scale2, to);
        continue;
      }
      for (std::size_t l = 0; l < W; ++l) to[l] = magnitude(power[k][l], scale, scale2);
    }
    if (!whole)  // the last frames: only those there are
      for (std::size_t k = 0; k < bins; ++k)
        for (std::size_t l = 0; f0 + l < frames; ++l) out[k * frames + f0 + l] = block[k * W + l];
  }
}

// scipy's constant detrend (each segment less its mean, summed in four
// interleaved partial sums, as numpy's pairwise sum is not sequential
// either), the window, and the segments' powers summed by segment number
// modulo kBlock, the kBlock sums added in that order at the end.
template <std::size_t W>
[[gnu::always_inline]] inline void welch_body(const float* x, std::size_t n, std::size_t stride, double fs, float* out,
                                              std::size_t nperseg, std::size_t hop) {
  using Vec = typename lanes::Lanes<W>::Vec;
  constexpr std::size_t kGroups = kBlock / W;  // vectors of sums a bin
  const SizeState& st = state_for(nperseg);
  const std::size_t bins = nperseg / 2 + 1, segments = (n - nperseg) / hop + 1;
  static thread_local Rows rows;
  rows.fill(x, n, stride, segments, nperseg, hop, 0);
  static thread_local lanes::VecArray<W> re, im, acc;
  re.resize(nperseg / 2), im.resize(nperseg / 2), acc.resize(bins * kGroups);
  for (std::size_t b = 0; b < bins * kGroups; ++b) acc[b] = Vec{};
  const double* w = st.window.data();
  for (std::size_t s0 = 0; s0 < segments; s0 += W) {
    Vec part[4] = {};
    for (std::size_t i = 0; i < nperseg; i += 4)  // nperseg is a power of two >= 8
      for (std::size_t k = 0; k < 4; ++k) part[k] += rows.lanes_at<W>(s0, i + k);
    const Vec mean = ((part[0] + part[1]) + (part[2] + part[3])) / static_cast<double>(nperseg);
    Vec keep;  // 1 for the segments, 0 for the lanes past the last one
    for (std::size_t l = 0; l < W; ++l) keep[l] = s0 + l < segments ? 1.0 : 0.0;
    Vec* sums = acc.data() + s0 / W % kGroups;
    lanes::real_fft(
        st.plan, re.data(), im.data(), [&](std::size_t s) { return (rows.lanes_at<W>(s0, s) - mean) * w[s]; },
        [&](std::size_t k, Vec r, Vec i) { sums[k * kGroups] += (r * r + i * i) * keep; });
  }
  const double scale = 1.0 / (fs * st.window_power * static_cast<double>(segments));
  for (std::size_t b = 0; b < bins; ++b) {
    double total = 0;
    for (std::size_t g = 0; g < kGroups; ++g)
      for (std::size_t l = 0; l < W; ++l) total += acc[b * kGroups + g][l];
    const bool doubled = b != 0 && !(nperseg % 2 == 0 && b == bins - 1);
    out[b] = static_cast<float>(total * scale * (doubled ? 2.0 : 1.0));
  }
}

struct Kernels {
  const char* name;
  void (*stft)(const float*, std::size_t, std::size_t, float*, std::size_t, std::size_t);
  void (*welch)(const float*, std::size_t, std::size_t, double, float*, std::size_t, std::size_t);
};

// One path's two entry points: the bodies for W lanes compiled with the
// path's instructions (TARGET: a target attribute, or none).
#define DAF_FEATURE_PATH(NAME, W, TARGET)                                                                                   \
  TARGET void stft_##NAME(const float* x, std::size_t n, std::size_t stride, float* out, std::size_t nperseg, std::size_t hop) { \
    stft_body<W>(x, n, stride, out, nperseg, hop);                                                                        \
  }                                                                                                                       \
  TARGET void welch_##NAME(const float* x, std::size_t n, std::size_t stride, double fs, float* out, std::size_t nperseg,     \
                           std::size_t hop) {                                                                             \
    welch_body<W>(x, n, stride, fs, out, nperseg, hop);                                                                   \
  }                                                                                                                       \
  constexpr Kernels k_##NAME{#NAME, stft_##NAME, welch_##NAME};

DAF_FEATURE_PATH(portable, 2, )  // SSE2, which every x86-64 CPU has, or NEON
#if defined(__x86_64__) && defined(__GNUC__)
#define DAF_HAVE_X86_PATHS 1
DAF_FEATURE_PATH(avx2, 4, __attribute__((target("avx2"))))
DAF_FEATURE_PATH(avx512, 8, __attribute__((target("avx512f"))))
#endif

std::atomic<SimdPath> g_path{SimdPath::best};

const Kernels& kernels() {
#ifdef DAF_HAVE_X86_PATHS
  const SimdPath path = g_path.load(std::memory_order_relaxed);
  static const bool avx512 = __builtin_cpu_supports("avx512f"), avx2 = __builtin_cpu_supports("avx2");
  if (path == SimdPath::best && avx512) return k_avx512;
  if ((path == SimdPath::best || path == SimdPath::avx2) && avx2) return k_avx2;
#endif
  return k_portable;
}

}  // namespace

void use_simd_path(SimdPath path) { g_path.store(path); }
const char* simd_path_in_use() { return kernels().name; }

std::size_t stft_frames(std::size_t n, std::size_t nperseg, std::size_t hop) {
  // boundary='zeros': nperseg/2 zeros each side; padded=True: zeros up to a whole number of hops.
  const std::size_t extended = n + 2 * (nperseg / 2);
  const std::size_t extra = (hop - (extended - nperseg) % hop) % hop;
  return (extended + extra - nperseg) / hop + 1;
}

void stft_magnitude_into(const float* x, std::size_t n, std::size_t stride, float* out, std::size_t nperseg, std::size_t hop) {
  kernels().stft(x, n, stride, out, nperseg, hop);
}

void welch_psd_into(const float* x, std::size_t n, std::size_t stride, double fs, float* out, std::size_t nperseg, std::size_t hop) {
  if (n < nperseg) {  // scipy shortens the segment; not a case we feed it
    std::fill(out, out + nperseg / 2 + 1, 0.0f);
    return;
  }
  kernels().welch(x, n, stride, fs, out, nperseg, hop);
}

}  // namespace daf::audio
