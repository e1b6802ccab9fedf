#include "daf/sim/binaural_rir.hpp"

#include <cmath>

namespace daf::sim {
namespace {

// The path's fractional-delay impulse convolved with one ear's HRIR, to be
// added at sample `start` of each band with the path's band gains.
struct EarKernel {
  long start = 0;
  std::vector<double> taps;
};

EarKernel ear_kernel(double delay_samples, const std::vector<float>& hrir) {
  constexpr long kHalf = 40;
  const long centre = static_cast<long>(std::floor(delay_samples));
  std::vector<double> impulse(2 * kHalf + 2, 0.0);
  add_fractional_impulse(impulse, delay_samples - static_cast<double>(centre - kHalf), 1.0);
  EarKernel k;
  k.start = centre - kHalf;
  k.taps.assign(impulse.size() + hrir.size() - 1, 0.0);
  for (std::size_t i = 0; i < impulse.size(); ++i)
    if (impulse[i] != 0.0)
      for (std::size_t j = 0; j < hrir.size(); ++j) k.taps[i + j] += impulse[i] * hrir[j];
  return k;
}

void add_kernel(std::vector<double>& band, const EarKernel& k, double gain) {
  for (std::size_t i = 0; i < k.taps.size(); ++i) {
    const long n = k.start + static_cast<long>(i);
    if (n >= 0 && n < static_cast<long>(band.size())) band[static_cast<std::size_t>(n)] += gain * k.taps[i];
  }
}

}  // namespace

BinauralRir binaural_room_impulse_response(const ShoeboxRoom& room, const Eigen::Vector3d& source,
                                           const Eigen::Vector3d& listener, double listener_yaw, const Hrtf& hrtf,
                                           const RirOptions& options) {
  BinauralRir out;
  binaural_room_impulse_response(room, source, listener, listener_yaw, hrtf, options, out);
  return out;
}

void binaural_room_impulse_response(const ShoeboxRoom& room, const Eigen::Vector3d& source, const Eigen::Vector3d& listener,
                                    double listener_yaw, const Hrtf& hrtf, const RirOptions& options, BinauralRir& out) {
  const auto early = early_paths(room, source, listener, options);
  const std::size_t n = rir_length(room, options) + static_cast<std::size_t>(hrtf.length());
  // This thread's band buffers, reused from call to call: zeroing them costs
  // less than the page faults of fresh ones (12 MB for a 3 s response).
  thread_local std::vector<std::vector<double>> left(kNumBands), right(kNumBands);
  for (int b = 0; b < kNumBands; ++b) {
    left[b].assign(n, 0.0);
    right[b].assign(n, 0.0);
  }
  for (std::size_t p = 0; p < early.paths.size(); ++p) {
    const auto& path = early.paths[p];
    const Hrir h = hrtf.at(world_to_head(early.arrival_directions[p], listener_yaw));
    const double delay = path.delay_s * options.sample_rate;
    const auto kl = ear_kernel(delay, h.left), kr = ear_kernel(delay, h.right);
    for (int b = 0; b < kNumBands; ++b) {
      add_kernel(left[b], kl, path.gain[b]);
      add_kernel(right[b], kr, path.gain[b]);
    }
  }
  if (options.late_tail) {
    add_late_tail(left, room, options, early.tail_start_s, 2 * options.seed);
    add_late_tail(right, room, options, early.tail_start_s, 2 * options.seed + 1);
  }
  combine_bands(left, options.sample_rate, out.left);
  combine_bands(right, options.sample_rate, out.right);
}

}  // namespace daf::sim
