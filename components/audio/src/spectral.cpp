#include "daf/audio/spectral.hpp"

#include <fftw3.h>

#include <algorithm>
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


// A real-to-complex plan per size, made once (executing a plan on other
// aligned arrays is thread-safe).
fftw_plan plan_for(std::size_t n) {
  static PlanCache cache;
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  auto& plans = cache.plans;
  auto it = plans.find(n);
  if (it != plans.end()) return it->second;
  double* in = fftw_alloc_real(n);
  fftw_complex* out = fftw_alloc_complex(n / 2 + 1);
  const fftw_plan p = fftw_plan_dft_r2c_1d(static_cast<int>(n), in, out, FFTW_ESTIMATE);
  fftw_free(in);
  fftw_free(out);
  plans[n] = p;
  return p;
}

// A plan for `howmany` transforms of size n laid out back to back, which
// lets FFTW vectorise across frames.
constexpr std::size_t kBatch = 32;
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

}  // namespace

std::size_t stft_frames(std::size_t n, std::size_t nperseg, std::size_t hop) {
  // boundary='zeros': nperseg/2 zeros each side; padded=True: zeros up to a whole number of hops.
  const std::size_t extended = n + 2 * (nperseg / 2);
  const std::size_t extra = (hop - (extended - nperseg) % hop) % hop;
  return (extended + extra - nperseg) / hop + 1;
}

void stft_magnitude_into(const float* x, std::size_t n, std::size_t stride, float* out, std::size_t nperseg,
                         std::size_t hop) {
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
        const double* src = xd + start;  // interior frame: a tight loop the compiler vectorises
        for (std::size_t i = 0; i < nperseg; ++i) frame[i] = src[i] * w[i];
        continue;
      }
      for (std::size_t i = 0; i < nperseg; ++i) {
        const long k = start + static_cast<long>(i);
        frame[i] = (j < count && k >= 0 && k < static_cast<long>(n)) ? xd[k] * w[i] : 0.0;
      }
    }
    fftw_execute_dft_r2c(batch, buf->in, buf->out);
    for (std::size_t b = 0; b < bins; ++b) {
      float* row = out + b * frames + f0;
      for (std::size_t j = 0; j < count; ++j) {
        const fftw_complex& z = buf->out[j * row_stride + b];
        row[j] = static_cast<float>(std::sqrt(z[0] * z[0] + z[1] * z[1]) * scale);
      }
    }
  }
}

void welch_psd_into(const float* x, std::size_t n, std::size_t stride, double fs, float* out, std::size_t nperseg,
                    std::size_t hop) {
  const std::size_t bins = nperseg / 2 + 1;
  std::vector<double> acc(bins, 0.0);
  if (n < nperseg) {  // scipy shortens the segment; not a case we feed it
    std::fill(out, out + bins, 0.0f);
    return;
  }
  const std::size_t segments = (n - nperseg) / hop + 1;
  const auto w = hann(nperseg);
  double w2 = 0;
  for (const double v : w) w2 += v * v;
  const fftw_plan plan = plan_for(nperseg);
  Buffers buf(nperseg);
  static thread_local std::vector<double> channel;
  channel.resize(n);
  for (std::size_t i = 0; i < n; ++i) channel[i] = x[i * stride];
  for (std::size_t s = 0; s < segments; ++s) {
    const double* seg = channel.data() + s * hop;
    double mean = 0;
    for (std::size_t i = 0; i < nperseg; ++i) mean += seg[i];
    mean /= static_cast<double>(nperseg);
    for (std::size_t i = 0; i < nperseg; ++i) buf.in[i] = (seg[i] - mean) * w[i];
    fftw_execute_dft_r2c(plan, buf.in, buf.out);
    for (std::size_t b = 0; b < bins; ++b) acc[b] += buf.out[b][0] * buf.out[b][0] + buf.out[b][1] * buf.out[b][1];
  }
  const double scale = 1.0 / (fs * w2 * static_cast<double>(segments));
  for (std::size_t b = 0; b < bins; ++b) {
    const bool doubled = b != 0 && !(nperseg % 2 == 0 && b == bins - 1);
    out[b] = static_cast<float>(acc[b] * scale * (doubled ? 2.0 : 1.0));
  }
}

}  // namespace daf::audio
