#include "daf/sim/convolution.hpp"

#include <fftw3.h>

namespace daf::sim {

std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

std::vector<double> fft_convolve(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || b.empty()) return {};
  const std::size_t n = a.size() + b.size() - 1;
  std::size_t nfft = 1;
  while (nfft < n) nfft <<= 1;
  std::vector<double> x(nfft, 0.0), y(nfft, 0.0);
  std::copy(a.begin(), a.end(), x.begin());
  std::copy(b.begin(), b.end(), y.begin());
  std::vector<fftw_complex> fx(nfft / 2 + 1), fy(nfft / 2 + 1);
  fftw_plan px, py, inv;
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    px = fftw_plan_dft_r2c_1d(static_cast<int>(nfft), x.data(), fx.data(), FFTW_ESTIMATE);
    py = fftw_plan_dft_r2c_1d(static_cast<int>(nfft), y.data(), fy.data(), FFTW_ESTIMATE);
    inv = fftw_plan_dft_c2r_1d(static_cast<int>(nfft), fx.data(), x.data(), FFTW_ESTIMATE);
  }
  fftw_execute(px);
  fftw_execute(py);
  for (std::size_t i = 0; i < fx.size(); ++i) {
    const double re = fx[i][0] * fy[i][0] - fx[i][1] * fy[i][1], im = fx[i][0] * fy[i][1] + fx[i][1] * fy[i][0];
    fx[i][0] = re / static_cast<double>(nfft);
    fx[i][1] = im / static_cast<double>(nfft);
  }
  fftw_execute(inv);
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    fftw_destroy_plan(px);
    fftw_destroy_plan(py);
    fftw_destroy_plan(inv);
  }
  x.resize(n);
  return x;
}

}  // namespace daf::sim
