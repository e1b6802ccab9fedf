#include "daf/sim/convolution.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cstring>

namespace daf::sim {

std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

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
  std::vector<float> x(nfft, 0.0f);
  std::vector<fftwf_complex> fs(nfft / 2 + 1), fr(nfft / 2 + 1);
  fftwf_plan forward, inverse;
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    forward = fftwf_plan_dft_r2c_1d(static_cast<int>(nfft), x.data(), fr.data(), FFTW_ESTIMATE);
    inverse = fftwf_plan_dft_c2r_1d(static_cast<int>(nfft), fr.data(), x.data(), FFTW_ESTIMATE);
  }
  std::copy(source.begin(), source.end(), x.begin());
  fftwf_execute(forward);
  std::memcpy(fs.data(), fr.data(), fr.size() * sizeof(fftwf_complex));
  const float scale = 1.0f / static_cast<float>(nfft);
  for (const auto* r : responses) {
    std::fill(x.begin(), x.end(), 0.0f);
    std::copy(r->begin(), r->end(), x.begin());
    fftwf_execute(forward);
    for (std::size_t i = 0; i < fr.size(); ++i) {
      const float re = fs[i][0] * fr[i][0] - fs[i][1] * fr[i][1], im = fs[i][0] * fr[i][1] + fs[i][1] * fr[i][0];
      fr[i][0] = re * scale;
      fr[i][1] = im * scale;
    }
    fftwf_execute(inverse);
    out.emplace_back(x.begin(), x.begin() + static_cast<long>(source.size() + r->size() - 1));
  }
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    fftwf_destroy_plan(forward);
    fftwf_destroy_plan(inverse);
  }
  return out;
}

}  // namespace daf::sim
