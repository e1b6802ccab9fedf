#include "daf/model/sound_input.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "daf/audio/spectral.hpp"

namespace daf::model {

std::string InputSpec::describe() const {
  std::ostringstream os;
  os << "v2 log|STFT| 2x" << bands << "x" << frames << " (pool " << frame_pool << ", onset " << onset_db
     << " dB), xcorr +-" << max_lag << " over " << xcorr_window << ", PSD 2x129";
  for (const int w : onset_windows) os << ", onset PSD 2x129 over " << w;
  return os.str();
}

namespace {

constexpr int kBins = 257;

// First frame whose energy (both ears) is within onset_db of the loudest.
std::size_t onset_frame(const std::vector<float>& mag, std::size_t frames, double onset_db) {
  std::vector<double> energy(frames, 0.0);
  for (int ch = 0; ch < 2; ++ch)
    for (int b = 0; b < kBins; ++b) {
      const float* row = mag.data() + (static_cast<std::size_t>(ch) * kBins + b) * frames;
      for (std::size_t t = 0; t < frames; ++t) energy[t] += static_cast<double>(row[t]) * row[t];
    }
  const double threshold = *std::max_element(energy.begin(), energy.end()) * std::pow(10.0, onset_db / 10);
  for (std::size_t t = 0; t < frames; ++t)
    if (energy[t] >= threshold) return t;
  return 0;
}

// The sound's first sample, to within a few: where the energy of both ears
// over 128 samples first comes within onset_db of its maximum.
std::size_t onset_sample(const audio::Audio& a, double onset_db) {
  constexpr std::size_t kRun = 128;
  const std::size_t n = a.frames();
  std::vector<double> run(n, 0.0);
  double acc = 0;
  for (std::size_t i = 0; i < n; ++i) {
    acc += static_cast<double>(a.samples[2 * i]) * a.samples[2 * i] + static_cast<double>(a.samples[2 * i + 1]) * a.samples[2 * i + 1];
    if (i >= kRun)
      acc -= static_cast<double>(a.samples[2 * (i - kRun)]) * a.samples[2 * (i - kRun)] +
             static_cast<double>(a.samples[2 * (i - kRun) + 1]) * a.samples[2 * (i - kRun) + 1];
    run[i] = acc;
  }
  double loudest = 0;
  for (const double e : run) loudest = std::max(loudest, e);
  const double threshold = loudest * std::pow(10.0, onset_db / 10);
  const std::size_t first = static_cast<std::size_t>(std::find_if(run.begin(), run.end(), [&](double e) { return e >= threshold; }) - run.begin());
  // run[i] ends at sample i: the stretch that crossed began kRun earlier.
  const std::size_t start = first > kRun ? first - kRun : 0;
  return std::min(start, n - 1);
}

// Normalised cross-correlation of the ears over [start, start + window).
void interaural_xcorr(const audio::Audio& a, std::size_t start, const InputSpec& s, float* out) {
  const std::size_t n = a.frames();
  const std::size_t end = std::min(n, start + static_cast<std::size_t>(s.xcorr_window));
  const float* x = a.samples.data();
  double el = 0, er = 0;
  for (std::size_t i = start; i < end; ++i) {
    el += static_cast<double>(x[2 * i]) * x[2 * i];
    er += static_cast<double>(x[2 * i + 1]) * x[2 * i + 1];
  }
  const double norm = std::sqrt(el * er) + 1e-30;
  for (int lag = -s.max_lag; lag <= s.max_lag; ++lag) {
    double acc = 0;  // sum l[i] r[i - lag]: positive lag = the left ear hears it later
    for (std::size_t i = start; i < end; ++i) {
      const long j = static_cast<long>(i) - lag;
      if (j >= static_cast<long>(start) && j < static_cast<long>(end))
        acc += static_cast<double>(x[2 * i]) * x[2 * static_cast<std::size_t>(j) + 1];
    }
    out[lag + s.max_lag] = static_cast<float>(acc / norm);
  }
}

}  // namespace

SoundInput make_sound_input(const audio::Audio& a, const InputSpec& s) {
  const std::size_t n = a.frames(), frames = audio::stft_frames(n);
  std::vector<float> mag(2 * kBins * frames);
  for (int ch = 0; ch < 2; ++ch) {
    audio::stft_magnitude_into(a.samples.data() + ch, n, 2, mag.data() + static_cast<std::size_t>(ch) * kBins * frames);
  }
  const std::size_t t0 = onset_frame(mag, frames, s.onset_db);
  SoundInput in;
  in.spec.assign(static_cast<std::size_t>(s.spec_size()), 0.0f);
  const int bin_pool = 256 / s.bands;
  for (int ch = 0; ch < 2; ++ch)
    for (int b = 0; b < s.bands; ++b)
      for (int f = 0; f < s.frames; ++f) {
        double sum = 0;  // frames past the clip's end count as silence
        for (int db = 0; db < bin_pool; ++db) {
          const float* row = mag.data() + (static_cast<std::size_t>(ch) * kBins + b * bin_pool + db) * frames;
          for (int dt = 0; dt < s.frame_pool; ++dt) {
            const std::size_t t = t0 + static_cast<std::size_t>(f * s.frame_pool + dt);
            if (t < frames) sum += row[t];
          }
        }
        in.spec[(static_cast<std::size_t>(ch) * s.bands + b) * s.frames + f] =
            static_cast<float>(std::log(sum / (bin_pool * s.frame_pool) + s.log_floor));
      }
  const std::size_t first = onset_sample(a, s.onset_db);
  in.xcorr.resize(static_cast<std::size_t>(s.xcorr_size()));
  interaural_xcorr(a, first, s, in.xcorr.data());
  in.psd.assign(static_cast<std::size_t>(s.spectra_size()), 0.0f);
  for (int ch = 0; ch < 2; ++ch)
    audio::welch_psd_into(a.samples.data() + ch, n, 2, a.sample_rate, in.psd.data() + ch * 129);
  const std::size_t start = first > 128 ? first - 128 : 0;
  for (std::size_t k = 0; k < s.onset_windows.size(); ++k) {
    const std::size_t len = std::min(n - start, static_cast<std::size_t>(s.onset_windows[k]));  // a short clip: zeros
    float* out = in.psd.data() + 258 * (k + 1);
    for (int ch = 0; ch < 2; ++ch) audio::welch_psd_into(a.samples.data() + 2 * start + ch, len, 2, a.sample_rate, out + ch * 129);
  }
  return in;
}

}  // namespace daf::model
