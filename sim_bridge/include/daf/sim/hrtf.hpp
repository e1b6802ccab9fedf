#pragma once
// Measured head-related impulse responses from a SOFA file (libmysofa):
// Debian ships the MIT KEMAR set (44.1 kHz, 512 taps, 710 directions, the
// interaural delay inside the responses).
#include <Eigen/Core>

#include <mutex>
#include <string>
#include <vector>

struct MYSOFA_EASY;

namespace daf::sim {

constexpr const char* kDefaultSofaFile = "/usr/share/libmysofa/MIT_KEMAR_normal_pinna.sofa";

struct Hrir {
  std::vector<float> left, right;
};

class Hrtf {
 public:
  // Throws AcousticsError naming the file when it cannot be read.
  explicit Hrtf(const std::string& sofa_file = kDefaultSofaFile, double sample_rate = 44100);
  ~Hrtf();
  Hrtf(const Hrtf&) = delete;
  Hrtf& operator=(const Hrtf&) = delete;

  // The response pair for a direction in the head frame: +x where the
  // listener looks, +y to the listener's left, +z up (any length).
  Hrir at(const Eigen::Vector3d& head_direction) const;
  int length() const { return length_; }

 private:
  MYSOFA_EASY* sofa_ = nullptr;
  int length_ = 0;
  double sample_rate_ = 44100;
  mutable std::mutex mutex_;  // libmysofa's lookup writes scratch state in its handle
};

// World direction -> head frame of a listener whose yaw is `yaw` (radians,
// counter-clockwise from +x): rotation by -yaw about z.
Eigen::Vector3d world_to_head(const Eigen::Vector3d& world_direction, double yaw);

}  // namespace daf::sim
