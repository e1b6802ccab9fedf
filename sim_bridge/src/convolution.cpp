#include "daf/sim/convolution.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <memory>

namespace daf::sim {

std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

namespace {

// One thread's transforms of one length, planned once on arrays it keeps.
struct ConvolutionTransforms {
  std::vector<float> x;
  std::vector<fftwf_complex> fs, fr;
  fftwf_plan forward = nullptr, inverse = nullptr;

  explicit ConvolutionTransforms(std::size_t nfft) : x(nfft), fs(nfft / 2 + 1), fr(nfft / 2 + 1) {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    forward = fftwf_plan_dft_r2c_1d(static_cast<int>(nfft), x.data(), fr.data(), FFTW_ESTIMATE);
    inverse = fftwf_plan_dft_c2r_1d(static_cast<int>(nfft), fr.data(), x.data(), FFTW_ESTIMATE);
  }
  ~ConvolutionTransforms() {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    fftwf_destroy_plan(forward);
    fftwf_destroy_plan(inverse);
  }
  ConvolutionTransforms(const ConvolutionTransforms&) = delete;
  ConvolutionTransforms& operator=(const ConvolutionTransforms&) = delete;
};

ConvolutionTransforms& convolution_transforms(std::size_t nfft) {
  thread_local std::map<std::size_t, std::unique_ptr<ConvolutionTransforms>> by_length;
  auto& t = by_length[nfft];
  if (!t) t = std::make_unique<ConvolutionTransforms>(nfft);
  return *t;
}

}  // namespace

std::vector<std::vector<double>> fft_convolve_many(const std::vector<double>& source,
                                                   const std::vector<const std::vector<double>*>& responses) {
  std::size_t longest = 0;
  for (const auto* r : responses) longest = std::max(longest, r->size());
  std::vector<std::vector<double>> out;
  if (source.empty() || longest == 0) return std::vector<std::vector<double>>(responses.size());
  std::size_t nfft = 1;
  while (nfft < source.size() + longest - 1) nfft <<= 1;
  // Single precision: the sound is written as float32 anyway, and the
  // transforms take half the time of double ones.
  ConvolutionTransforms& t = convolution_transforms(nfft);
  std::fill(std::copy(source.begin(), source.end(), t.x.begin()), t.x.end(), 0.0f);
  fftwf_execute(t.forward);
  std::memcpy(t.fs.data(), t.fr.data(), t.fr.size() * sizeof(fftwf_complex));
  const float scale = 1.0f / static_cast<float>(nfft);
  for (const auto* r : responses) {
    std::fill(std::copy(r->begin(), r->end(), t.x.begin()), t.x.end(), 0.0f);
    fftwf_execute(t.forward);
    for (std::size_t i = 0; i < t.fr.size(); ++i) {
      const float re = t.fs[i][0] * t.fr[i][0] - t.fs[i][1] * t.fr[i][1], im = t.fs[i][0] * t.fr[i][1] + t.fs[i][1] * t.fr[i][0];
      t.fr[i][0] = re * scale;
      t.fr[i][1] = im * scale;
    }
    fftwf_execute(t.inverse);
    out.emplace_back(t.x.begin(), t.x.begin() + static_cast<long>(source.size() + r->size() - 1));
  }
  return out;
}

}  // namespace daf::sim
