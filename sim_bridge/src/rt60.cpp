#include "daf/sim/rt60.hpp"

#include <cmath>
#include <limits>

namespace daf::sim {

std::vector<double> octave_filter(const std::vector<double>& h, double fs, double centre_hz) {
  const double w0 = 2 * M_PI * centre_hz / fs, q = std::sqrt(2.0), alpha = std::sin(w0) / (2 * q);
  const double a0 = 1 + alpha;
  const double b0 = alpha / a0, b2 = -alpha / a0, a1 = -2 * std::cos(w0) / a0, a2 = (1 - alpha) / a0;
  std::vector<double> y = h;
  for (int pass = 0; pass < 2; ++pass) {
    double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
    for (double& v : y) {
      const double x0 = v, y0 = b0 * x0 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = x0;
      y2 = y1;
      y1 = y0;
      v = y0;
    }
  }
  return y;
}

std::vector<double> schroeder_decay_db(const std::vector<double>& h) {
  std::vector<double> e(h.size());
  double acc = 0;
  for (std::size_t i = h.size(); i-- > 0;) {
    acc += h[i] * h[i];
    e[i] = acc;
  }
  const double total = e.empty() ? 1 : e.front();
  for (auto& v : e) v = 10 * std::log10(std::max(v / total, 1e-300));
  return e;
}

double t30(const std::vector<double>& band_filtered, double fs) {
  const auto d = schroeder_decay_db(band_filtered);
  std::size_t start = d.size(), end = d.size();
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (start == d.size() && d[i] <= -5) start = i;
    if (d[i] <= -35) {
      end = i;
      break;
    }
  }
  if (end == d.size() || end <= start + 2) return std::numeric_limits<double>::quiet_NaN();
  // Least-squares slope of dB against seconds.
  double st = 0, sd = 0, stt = 0, std_ = 0;
  const double n = static_cast<double>(end - start + 1);
  for (std::size_t i = start; i <= end; ++i) {
    const double t = static_cast<double>(i) / fs;
    st += t;
    sd += d[i];
    stt += t * t;
    std_ += t * d[i];
  }
  const double slope = (n * std_ - st * sd) / (n * stt - st * st);
  return -60.0 / slope;
}

}  // namespace daf::sim
