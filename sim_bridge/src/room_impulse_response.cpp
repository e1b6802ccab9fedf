#include "daf/sim/room_impulse_response.hpp"

#include "daf/sim/convolution.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <random>

namespace daf::sim {
namespace {

constexpr int kSincHalfWidth = 40;  // 81 taps

std::size_t next_pow2(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

}  // namespace

std::size_t rir_length(const ShoeboxRoom& room, const RirOptions& options) {
  double seconds = options.duration_s;
  if (seconds <= 0) {
    const auto t60 = eyring_rt60(room, options.air_absorption, options.speed_of_sound);
    seconds = std::clamp(1.2 * *std::max_element(t60.begin(), t60.end()), 0.2, 3.0);
  }
  return static_cast<std::size_t>(std::ceil(seconds * options.sample_rate));
}

void add_fractional_impulse(std::vector<double>& signal, double delay, double amplitude) {
  const long centre = static_cast<long>(std::floor(delay));
  for (long n = centre - kSincHalfWidth; n <= centre + kSincHalfWidth + 1; ++n) {
    if (n < 0 || n >= static_cast<long>(signal.size())) continue;
    const double x = static_cast<double>(n) - delay;
    if (std::abs(x) > kSincHalfWidth) continue;
    const double sinc = std::abs(x) < 1e-12 ? 1.0 : std::sin(M_PI * x) / (M_PI * x);
    const double hann = 0.5 * (1 + std::cos(M_PI * x / kSincHalfWidth));
    signal[static_cast<std::size_t>(n)] += amplitude * sinc * hann;
  }
}

EarlyPaths early_paths(const ShoeboxRoom& room, const Eigen::Vector3d& source, const Eigen::Vector3d& listener,
                       const RirOptions& options) {
  room.validate();
  room.require_inside(source, "source");
  room.require_inside(listener, "listener");
  EarlyPaths out;
  const double c = options.speed_of_sound;
  out.tail_start_s = options.late_tail ? complete_image_distance(room, options.order) / c : 1e9;
  for (const auto& img : image_sources(room, source, options.order)) {
    const Eigen::Vector3d d = img.position - listener;
    const double r = std::max(d.norm(), 0.05);  // a listener on the source: cap the 1/r peak
    const double delay = r / c;
    if (img.order > 0 && delay >= out.tail_start_s) continue;  // the tail stands for these
    PathGain p{delay, {}};
    for (int b = 0; b < kNumBands; ++b)
      p.gain[b] = img.amplitude[b] / r * (options.air_absorption ? std::exp(-0.5 * kAirAbsorption[b] * r) : 1.0);
    out.paths.push_back(p);
    out.arrival_directions.push_back(d / r);
  }
  // The tail never starts before the direct sound has passed.
  out.tail_start_s = std::max(out.tail_start_s, out.paths.front().delay_s + 0.002);
  return out;
}

void add_late_tail(std::vector<std::vector<double>>& bands, const ShoeboxRoom& room, const RirOptions& options,
                   double tail_start_s, std::uint64_t seed) {
  const double fs = options.sample_rate, c = options.speed_of_sound;
  const auto t60 = eyring_rt60(room, options.air_absorption, c);
  const double level = std::sqrt(4 * M_PI * c / (room.volume() * fs));  // per-sample rms at t = 0
  const auto first = static_cast<std::size_t>(std::ceil(tail_start_s * fs));
  BandValues envelope{}, step{};
  for (int b = 0; b < kNumBands; ++b) {
    const double decay = -3 * std::log(10.0) / t60[b];  // amplitude: -60 dB at T60
    envelope[b] = level * std::exp(decay * static_cast<double>(first) / fs);
    step[b] = std::exp(decay / fs);
  }
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 1);
  std::normal_distribution<double> noise(0.0, 1.0);
  const std::size_t n = bands.front().size();
  for (std::size_t i = first; i < n; ++i) {
    const double x = noise(rng);
    for (int b = 0; b < kNumBands; ++b) {
      bands[b][i] += x * envelope[b];
      envelope[b] *= step[b];
    }
  }
}

std::vector<double> combine_bands(const std::vector<std::vector<double>>& bands, double sample_rate) {
  std::vector<double> out;
  combine_bands(bands, sample_rate, out);
  return out;
}

void combine_bands(const std::vector<std::vector<double>>& bands, double sample_rate, std::vector<double>& out) {
  const std::size_t n = bands.front().size();
  // The band weights are zero-phase: the margin keeps their ringing from
  // wrapping around the end onto the start. Single precision: the decays of
  // interest end 60 dB down, far above float's rounding.
  const std::size_t nfft = next_pow2(n + 2 * kSincHalfWidth + 1024);
  RealFftWorkspace& t = fft_workspace(nfft);
  auto& sum = t.accumulator;
  for (auto& s : sum) s[0] = s[1] = 0;
  for (int b = 0; b < kNumBands; ++b) {
    std::copy(bands[b].begin(), bands[b].end(), t.time.begin());
    std::fill(t.time.begin() + static_cast<long>(n), t.time.end(), 0.0f);
    fftwf_execute(t.forward);
    // Bins where a band weighs nothing add nothing: only its own range.
    const auto& w = cached_band_weights(b, nfft, sample_rate);
    for (std::size_t i = w.first; i < w.last; ++i) {
      sum[i][0] += w.w[i] * t.spectrum[i][0];
      sum[i][1] += w.w[i] * t.spectrum[i][1];
    }
  }
  fftwf_execute(t.inverse);  // c2r overwrites its input: `sum` is cleared at the next call
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<double>(t.time[i]) / static_cast<double>(nfft);
}

std::vector<double> room_impulse_response(const ShoeboxRoom& room, const Eigen::Vector3d& source,
                                          const Eigen::Vector3d& listener, const RirOptions& options) {
  const auto early = early_paths(room, source, listener, options);
  const std::size_t n = rir_length(room, options);
  std::vector<std::vector<double>> bands(kNumBands, std::vector<double>(n, 0.0));
  for (int b = 0; b < kNumBands; ++b)
    for (const auto& p : early.paths) add_fractional_impulse(bands[b], p.delay_s * options.sample_rate, p.gain[b]);
  if (options.late_tail) add_late_tail(bands, room, options, early.tail_start_s, options.seed);
  return combine_bands(bands, options.sample_rate);
}

}  // namespace daf::sim
