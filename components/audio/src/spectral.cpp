#include "daf/audio/spectral.hpp"

#include <fftw3.h>
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

namespace daf::audio {

std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

namespace {

// The process's plans, destroyed at exit (so leak checkers stay quiet).
struct PlanCache {
  std::map<std::size_t, fftw_plan> plans;
  ~PlanCache() {
    for (auto& [n, p] : plans) fftw_destroy_plan(p);
  }
};


// A real-to-complex plan per size for kBatch transforms laid out back to
// back, which lets FFTW vectorise across frames; made once (executing a plan
// on other aligned arrays is thread-safe).
constexpr std::size_t kBatch = 8;
std::size_t batch_row(std::size_t n) { return n / 2 + 1; }
fftw_plan batch_plan_for(std::size_t n) {
  static PlanCache cache;
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  auto& plans = cache.plans;
  auto it = plans.find(n);
  if (it != plans.end()) return it->second;
  const int size = static_cast<int>(n), bins = static_cast<int>(batch_row(n));
  double* in = fftw_alloc_real(n * kBatch);
  fftw_complex* out = fftw_alloc_complex(batch_row(n) * kBatch);
  const fftw_plan p = fftw_plan_many_dft_r2c(1, &size, static_cast<int>(kBatch), in, nullptr, 1, size, out, nullptr, 1,
                                             bins, FFTW_ESTIMATE);
  fftw_free(in);
  fftw_free(out);
  plans[n] = p;
  return p;
}

// Periodic Hann (scipy's get_window('hann', n), sym=False).
std::vector<double> hann(std::size_t n) {
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i) w[i] = 0.5 - 0.5 * std::cos(2 * M_PI * static_cast<double>(i) / static_cast<double>(n));
  return w;
}

// Double precision inside: scipy's results to 1e-5 relative even in bins
// 100 dB below the peak, where float rounding would not do.
struct Buffers {
  std::size_t n;
  double* in;
  fftw_complex* out;
  // `count` transforms of `size` samples back to back.
  explicit Buffers(std::size_t size, std::size_t count = 1, std::size_t row = 0)
      : n(size * count), in(fftw_alloc_real(size * count)), out(fftw_alloc_complex((row ? row : size / 2 + 1) * count)) {}
  ~Buffers() {
    fftw_free(in);
    fftw_free(out);
  }
  Buffers(const Buffers&) = delete;
  Buffers& operator=(const Buffers&) = delete;
};


// The loops around the transforms, written once and compiled twice: for
// AVX2 where the CPU has it and for any x86-64 (or other) CPU. Neither
// reassociates nor fuses (no -ffast-math, no FMA), so both give the same
// bits; -fno-math-errno on this file lets sqrt vectorise.
struct Kernels {
  void (*window)(const double* x, const double* w, double* out, std::size_t n);
  void (*detrend_window)(const double* x, const double* w, double* out, std::size_t n);
  // |z| * scale of `count` transforms (row_stride apart) into out[b * frames + j].
  void (*magnitudes)(const fftw_complex* z, std::size_t row_stride, std::size_t count, std::size_t bins, double scale, float* out,
                     std::size_t frames);
  void (*add_power)(const fftw_complex* z, std::size_t bins, double* acc);
};

[[gnu::always_inline]] inline void window_loop(const double* x, const double* w, double* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = x[i] * w[i];
}

// scipy's constant detrend: the segment less its mean (summed in four
// interleaved partial sums, as numpy's pairwise sum is not sequential either).
[[gnu::always_inline]] inline void detrend_window_loop(const double* x, const double* w, double* out, std::size_t n) {
  double part[4] = {0, 0, 0, 0};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    for (std::size_t k = 0; k < 4; ++k) part[k] += x[i + k];
  double sum = (part[0] + part[1]) + (part[2] + part[3]);
  for (; i < n; ++i) sum += x[i];
  const double mean = sum / static_cast<double>(n);
  for (std::size_t j = 0; j < n; ++j) out[j] = (x[j] - mean) * w[j];
}

// |z| * scale as a float, the square root taken in single precision (a
// quarter of double's cost) of |z|^2 scale^2 2^64: the exact powers of two
// keep it a normal float for any |z| * scale from 2.5e-29 to 4e9, and the
// result is within 1e-7 relative of the double root. Outside that range the
// double root is taken.
constexpr double kUp = 0x1p64;
constexpr float kDown = 0x1p-32f;
constexpr double kFloatLow = 0x1p-126, kFloatHigh = 0x1p126;

[[gnu::always_inline]] inline float magnitude(const fftw_complex& z, double scale, double scale2) {
  const double power = z[0] * z[0] + z[1] * z[1];
  const double v = power * scale2 * kUp;
  if (v == 0 || (v >= kFloatLow && v <= kFloatHigh)) return std::sqrt(static_cast<float>(v)) * kDown;
  return static_cast<float>(std::sqrt(power) * scale);
}

void magnitudes_portable(const fftw_complex* z, std::size_t row_stride, std::size_t count, std::size_t bins, double scale, float* out,
                         std::size_t frames) {
  const double scale2 = scale * scale;
  for (std::size_t j = 0; j < count; ++j)
    for (std::size_t b = 0; b < bins; ++b) out[b * frames + j] = magnitude(z[j * row_stride + b], scale, scale2);
}

[[gnu::always_inline]] inline void add_power_loop(const fftw_complex* z, std::size_t bins, double* acc) {
  const double* re_im = &z[0][0];
  for (std::size_t b = 0; b < bins; ++b) acc[b] += re_im[2 * b] * re_im[2 * b] + re_im[2 * b + 1] * re_im[2 * b + 1];
}

void window_portable(const double* x, const double* w, double* out, std::size_t n) { window_loop(x, w, out, n); }
void detrend_window_portable(const double* x, const double* w, double* out, std::size_t n) { detrend_window_loop(x, w, out, n); }
void add_power_portable(const fftw_complex* z, std::size_t bins, double* acc) { add_power_loop(z, bins, acc); }

#if defined(__x86_64__) && defined(__GNUC__)
#define DAF_HAVE_AVX2_PATH 1
__attribute__((target("avx2"))) void window_avx2(const double* x, const double* w, double* out, std::size_t n) { window_loop(x, w, out, n); }
__attribute__((target("avx2"))) void detrend_window_avx2(const double* x, const double* w, double* out, std::size_t n) {
  detrend_window_loop(x, w, out, n);
}
// Four frames by four bins at a time: each frame's squared magnitudes by
// one horizontal add (re * re + im * im, the portable path's very sum),
// scaled and rounded to float as magnitude() does, two frames' square roots
// in one instruction, then a 4 x 4 transpose, so that every store is four
// frames of one bin, as the output is laid out. A block with a value out of
// the float range is done by magnitude() itself.
__attribute__((target("avx2"))) void magnitudes_avx2(const fftw_complex* z, std::size_t row_stride, std::size_t count, std::size_t bins,
                                                     double scale, float* out, std::size_t frames) {
  const double scale2 = scale * scale;
  const __m256d s2 = _mm256_set1_pd(scale2), up = _mm256_set1_pd(kUp), low = _mm256_set1_pd(kFloatLow), high = _mm256_set1_pd(kFloatHigh);
  const __m256 down = _mm256_set1_ps(kDown);
  const std::size_t whole_j = count / 4 * 4, whole_b = bins / 4 * 4;
  auto by_scalar = [&](std::size_t j, std::size_t b) {
    for (std::size_t r = 0; r < 4; ++r)
      for (std::size_t c = 0; c < 4; ++c) out[(b + c) * frames + j + r] = magnitude(z[(j + r) * row_stride + b + c], scale, scale2);
  };
  for (std::size_t j = 0; j < whole_j; j += 4) {
    for (std::size_t b = 0; b < whole_b; b += 4) {
      __m128 rows[4];
      int in_range = 0xF;
      for (std::size_t r = 0; r < 4; ++r) {
        const double* p = &z[(j + r) * row_stride + b][0];
        const __m256d lo = _mm256_loadu_pd(p), hi = _mm256_loadu_pd(p + 4);  // re0 im0 re1 im1, re2 im2 re3 im3
        const __m256d sum = _mm256_hadd_pd(_mm256_mul_pd(lo, lo), _mm256_mul_pd(hi, hi));  // |z0|^2 |z2|^2 |z1|^2 |z3|^2
        const __m256d power = _mm256_permute4x64_pd(sum, 0xD8);                           // |z0|^2 |z1|^2 |z2|^2 |z3|^2
        const __m256d v = _mm256_mul_pd(_mm256_mul_pd(power, s2), up);
        const __m256d ok = _mm256_or_pd(_mm256_cmp_pd(v, _mm256_setzero_pd(), _CMP_EQ_OQ),
                                        _mm256_and_pd(_mm256_cmp_pd(v, low, _CMP_GE_OQ), _mm256_cmp_pd(v, high, _CMP_LE_OQ)));
        in_range &= _mm256_movemask_pd(ok);
        rows[r] = _mm256_cvtpd_ps(v);
      }
      if (in_range != 0xF) {
        by_scalar(j, b);
        continue;
      }
      const __m256 r01 = _mm256_mul_ps(_mm256_sqrt_ps(_mm256_set_m128(rows[1], rows[0])), down);
      const __m256 r23 = _mm256_mul_ps(_mm256_sqrt_ps(_mm256_set_m128(rows[3], rows[2])), down);
      rows[0] = _mm256_castps256_ps128(r01), rows[1] = _mm256_extractf128_ps(r01, 1);
      rows[2] = _mm256_castps256_ps128(r23), rows[3] = _mm256_extractf128_ps(r23, 1);
      _MM_TRANSPOSE4_PS(rows[0], rows[1], rows[2], rows[3]);
      for (std::size_t c = 0; c < 4; ++c) _mm_storeu_ps(out + (b + c) * frames + j, rows[c]);
    }
    for (std::size_t b = whole_b; b < bins; ++b)
      for (std::size_t r = 0; r < 4; ++r) out[b * frames + j + r] = magnitude(z[(j + r) * row_stride + b], scale, scale2);
  }
  for (std::size_t j = whole_j; j < count; ++j)
    for (std::size_t b = 0; b < bins; ++b) out[b * frames + j] = magnitude(z[j * row_stride + b], scale, scale2);
}

__attribute__((target("avx2"))) void add_power_avx2(const fftw_complex* z, std::size_t bins, double* acc) { add_power_loop(z, bins, acc); }
#endif

constexpr Kernels kPortable{window_portable, detrend_window_portable, magnitudes_portable, add_power_portable};

bool avx2_available() {
#ifdef DAF_HAVE_AVX2_PATH
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

std::atomic<SimdPath> g_path{SimdPath::best};

const Kernels& kernels() {
#ifdef DAF_HAVE_AVX2_PATH
  static constexpr Kernels avx2{window_avx2, detrend_window_avx2, magnitudes_avx2, add_power_avx2};
  if (g_path.load(std::memory_order_relaxed) == SimdPath::best && avx2_available()) return avx2;
#endif
  return kPortable;
}

}  // namespace

void use_simd_path(SimdPath path) { g_path.store(path); }
const char* simd_path_in_use() { return &kernels() == &kPortable ? "portable" : "avx2"; }

std::size_t stft_frames(std::size_t n, std::size_t nperseg, std::size_t hop) {
  // boundary='zeros': nperseg/2 zeros each side; padded=True: zeros up to a whole number of hops.
  const std::size_t extended = n + 2 * (nperseg / 2);
  const std::size_t extra = (hop - (extended - nperseg) % hop) % hop;
  return (extended + extra - nperseg) / hop + 1;
}

void stft_magnitude_into(const float* x, std::size_t n, std::size_t stride, float* out, std::size_t nperseg,
                         std::size_t hop) {
  const auto& k = kernels();
  const std::size_t half = nperseg / 2, bins = nperseg / 2 + 1, frames = stft_frames(n, nperseg, hop);
  static thread_local std::vector<double> w;
  if (w.size() != nperseg) w = hann(nperseg);
  double wsum = 0;
  for (const double v : w) wsum += v;
  const double scale = 1.0 / wsum;
  const fftw_plan batch = batch_plan_for(nperseg);
  static thread_local std::vector<double> channel;  // the channel, contiguous, in double
  channel.resize(n);
  for (std::size_t i = 0; i < n; ++i) channel[i] = x[i * stride];
  const double* xd = channel.data();
  static thread_local std::unique_ptr<Buffers> buf;  // kBatch frames at a time
  if (!buf || buf->n != nperseg * kBatch) buf = std::make_unique<Buffers>(nperseg, kBatch, batch_row(nperseg));
  const std::size_t row_stride = batch_row(nperseg);
  for (std::size_t f0 = 0; f0 < frames; f0 += kBatch) {
    const std::size_t count = std::min(kBatch, frames - f0);
    for (std::size_t j = 0; j < kBatch; ++j) {
      double* frame = buf->in + j * nperseg;
      const long start = static_cast<long>((f0 + j) * hop) - static_cast<long>(half);  // in x's coordinates
      if (j < count && start >= 0 && start + static_cast<long>(nperseg) <= static_cast<long>(n)) {
        k.window(xd + start, w.data(), frame, nperseg);  // an interior frame
        continue;
      }
      for (std::size_t i = 0; i < nperseg; ++i) {
        const long at = start + static_cast<long>(i);
        frame[i] = (j < count && at >= 0 && at < static_cast<long>(n)) ? xd[at] * w[i] : 0.0;
      }
    }
    fftw_execute_dft_r2c(batch, buf->in, buf->out);
    k.magnitudes(buf->out, row_stride, count, bins, scale, out + f0, frames);
  }
}

void welch_psd_into(const float* x, std::size_t n, std::size_t stride, double fs, float* out, std::size_t nperseg,
                    std::size_t hop) {
  const auto& k = kernels();
  const std::size_t bins = nperseg / 2 + 1;
  if (n < nperseg) {  // scipy shortens the segment; not a case we feed it
    std::fill(out, out + bins, 0.0f);
    return;
  }
  const std::size_t segments = (n - nperseg) / hop + 1;
  static thread_local std::vector<double> w;
  if (w.size() != nperseg) w = hann(nperseg);
  double w2 = 0;
  for (const double v : w) w2 += v * v;
  const fftw_plan batch = batch_plan_for(nperseg);
  static thread_local std::unique_ptr<Buffers> buf;  // kBatch segments at a time
  if (!buf || buf->n != nperseg * kBatch) buf = std::make_unique<Buffers>(nperseg, kBatch, batch_row(nperseg));
  static thread_local std::vector<double> channel, acc;
  channel.resize(n);
  for (std::size_t i = 0; i < n; ++i) channel[i] = x[i * stride];
  acc.assign(bins, 0.0);
  for (std::size_t s0 = 0; s0 < segments; s0 += kBatch) {
    const std::size_t count = std::min(kBatch, segments - s0);
    for (std::size_t j = 0; j < count; ++j) k.detrend_window(channel.data() + (s0 + j) * hop, w.data(), buf->in + j * nperseg, nperseg);
    std::fill(buf->in + count * nperseg, buf->in + kBatch * nperseg, 0.0);  // the batch's unused tail
    fftw_execute_dft_r2c(batch, buf->in, buf->out);
    for (std::size_t j = 0; j < count; ++j) k.add_power(buf->out + j * batch_row(nperseg), bins, acc.data());  // in segment order
  }
  const double scale = 1.0 / (fs * w2 * static_cast<double>(segments));
  for (std::size_t b = 0; b < bins; ++b) {
    const bool doubled = b != 0 && !(nperseg % 2 == 0 && b == bins - 1);
    out[b] = static_cast<float>(acc[b] * scale * (doubled ? 2.0 : 1.0));
  }
}

}  // namespace daf::audio
