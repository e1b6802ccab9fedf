#pragma once
// Room impulse response of a shoebox: image sources (per octave band:
// reflection amplitudes, 1/r spreading, air absorption, fractional delays by
// a Hann-windowed sinc of 81 taps) up to the distance where the order-limited
// set is complete, then a late reverberant tail of Gaussian noise whose
// per-band energy envelope is the diffuse-field one,
//   E(t) = (4 pi c / V) exp(-13.8 t / T60_band),  T60 from Eyring with air,
// (the energy of the image-source density 4 pi c^3 t^2 / V at amplitude
// 1/(c t), so the tail joins the image sources without a level step). The
// bands are summed through complementary crossovers (octave_bands.hpp).
#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <vector>

#include "daf/sim/image_source.hpp"

namespace daf::sim {

struct RirOptions {
  int order = 3;               // reflection order of the image sources
  double sample_rate = 44100;
  double duration_s = 0;       // 0: 1.2 x the longest band T60, at most 3 s
  bool air_absorption = true;
  bool late_tail = true;       // false: image sources only, every one up to `order`
  std::uint64_t seed = 1;      // of the tail's noise
  double speed_of_sound = kSpeedOfSound;
};

// A path's contribution to one band: arrives after `delay_s` with `gain`.
struct PathGain {
  double delay_s;
  BandValues gain;
};

// The image-source paths from `source` to `listener` (gains include 1/r and
// air absorption) that the RIR uses, and the time from which the tail takes over.
struct EarlyPaths {
  std::vector<PathGain> paths;
  std::vector<Eigen::Vector3d> arrival_directions;  // unit vectors, listener to image, world frame
  double tail_start_s = 0;
};
EarlyPaths early_paths(const ShoeboxRoom& room, const Eigen::Vector3d& source, const Eigen::Vector3d& listener,
                       const RirOptions& options);

// Adds a Hann-windowed sinc (81 taps) of `amplitude` centred at `delay` samples.
void add_fractional_impulse(std::vector<double>& signal, double delay, double amplitude);

// The late tail from tail_start_s on, added to every band signal: one
// Gaussian noise with each band's own envelope (the band split keeps each
// band's part of it), deterministic for `seed`.
void add_late_tail(std::vector<std::vector<double>>& bands, const ShoeboxRoom& room, const RirOptions& options,
                   double tail_start_s, std::uint64_t seed);

// Sums band signals through the complementary crossovers: into `out`
// (resized; its memory reused), or as a new vector.
void combine_bands(const std::vector<std::vector<double>>& bands, double sample_rate, std::vector<double>& out);
std::vector<double> combine_bands(const std::vector<std::vector<double>>& bands, double sample_rate);

// Mono, omnidirectional listener. Throws AcousticsError for a bad room or a
// source or listener outside it.
std::vector<double> room_impulse_response(const ShoeboxRoom& room, const Eigen::Vector3d& source,
                                          const Eigen::Vector3d& listener, const RirOptions& options = {});

std::size_t rir_length(const ShoeboxRoom& room, const RirOptions& options);

}  // namespace daf::sim
