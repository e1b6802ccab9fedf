#pragma once
// Binaural room impulse response: every early path (direct and image
// sources) filtered by the measured HRIR pair for its direction relative to
// the listener's head (yaw from the agent pose), and the diffuse tail with
// independent noise per ear, so the ears are decorrelated as in a diffuse
// field.
#include "daf/sim/hrtf.hpp"
#include "daf/sim/room_impulse_response.hpp"

namespace daf::sim {

struct BinauralRir {
  std::vector<double> left, right;
};

BinauralRir binaural_room_impulse_response(const ShoeboxRoom& room, const Eigen::Vector3d& source,
                                           const Eigen::Vector3d& listener, double listener_yaw, const Hrtf& hrtf,
                                           const RirOptions& options = {});
// The same into `out`, whose memory is reused (no page faults per call).
void binaural_room_impulse_response(const ShoeboxRoom& room, const Eigen::Vector3d& source, const Eigen::Vector3d& listener,
                                    double listener_yaw, const Hrtf& hrtf, const RirOptions& options, BinauralRir& out);

}  // namespace daf::sim
