#include "daf/sim/convolution.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <memory>

namespace daf::sim {

std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

RealFftWorkspace::RealFftWorkspace(std::size_t nfft)
    : time(nfft), spectrum(nfft / 2 + 1), accumulator(nfft / 2 + 1), kept(nfft / 2 + 1) {
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  forward = fftwf_plan_dft_r2c_1d(static_cast<int>(nfft), time.data(), spectrum.data(), FFTW_ESTIMATE);
  inverse = fftwf_plan_dft_c2r_1d(static_cast<int>(nfft), accumulator.data(), time.data(), FFTW_ESTIMATE);
}

RealFftWorkspace::~RealFftWorkspace() {
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  fftwf_destroy_plan(forward);
  fftwf_destroy_plan(inverse);
}

RealFftWorkspace& fft_workspace(std::size_t nfft) {
  thread_local std::map<std::size_t, std::unique_ptr<RealFftWorkspace>> by_length;
  auto& w = by_length[nfft];
  if (!w) w = std::make_unique<RealFftWorkspace>(nfft);
  return *w;
}

std::vector<std::vector<double>> fft_convolve_many(const std::vector<double>& source,
                                                   const std::vector<const std::vector<double>*>& responses) {
  std::vector<std::vector<double>> out;
  fft_convolve_many(source, responses, out);
  return out;
}

void fft_convolve_many(const std::vector<double>& source, const std::vector<const std::vector<double>*>& responses,
                       std::vector<std::vector<double>>& out) {
  std::size_t longest = 0;
  for (const auto* r : responses) longest = std::max(longest, r->size());
  out.resize(responses.size());
  if (source.empty() || longest == 0) {
    for (auto& o : out) o.clear();
    return;
  }
  std::size_t nfft = 1;
  while (nfft < source.size() + longest - 1) nfft <<= 1;
  // Single precision: the sound is written as float32 anyway, and the
  // transforms take half the time of double ones.
  RealFftWorkspace& t = fft_workspace(nfft);
  std::fill(std::copy(source.begin(), source.end(), t.time.begin()), t.time.end(), 0.0f);
  fftwf_execute(t.forward);
  std::memcpy(t.kept.data(), t.spectrum.data(), t.spectrum.size() * sizeof(fftwf_complex));
  const auto& fs = t.kept;
  const float scale = 1.0f / static_cast<float>(nfft);
  for (std::size_t k = 0; k < responses.size(); ++k) {
    const auto* r = responses[k];
    std::fill(std::copy(r->begin(), r->end(), t.time.begin()), t.time.end(), 0.0f);
    fftwf_execute(t.forward);
    const auto& fr = t.spectrum;
    for (std::size_t i = 0; i < fr.size(); ++i) {
      const float re = fs[i][0] * fr[i][0] - fs[i][1] * fr[i][1], im = fs[i][0] * fr[i][1] + fs[i][1] * fr[i][0];
      t.accumulator[i][0] = re * scale;
      t.accumulator[i][1] = im * scale;
    }
    fftwf_execute(t.inverse);
    out[k].assign(t.time.begin(), t.time.begin() + static_cast<long>(source.size() + r->size() - 1));
  }
}

}  // namespace daf::sim
