#include "daf/sim/hrtf.hpp"

#include <mysofa.h>

#include <cmath>

#include "daf/sim/materials.hpp"

namespace daf::sim {

namespace {
constexpr double kMeasurementRadius = 1.4;  // metres, MIT KEMAR
}

Hrtf::Hrtf(const std::string& sofa_file, double sample_rate) : sample_rate_(sample_rate) {
  int err = 0;
  sofa_ = mysofa_open(sofa_file.c_str(), static_cast<float>(sample_rate), &length_, &err);
  if (!sofa_ || err != MYSOFA_OK)
    throw AcousticsError(sofa_file + ": cannot read the SOFA HRTF file (libmysofa error " + std::to_string(err) + ")");
}

Hrtf::~Hrtf() { mysofa_close(sofa_); }

Hrir Hrtf::at(const Eigen::Vector3d& head_direction) const {
  const Eigen::Vector3d p = head_direction.normalized() * kMeasurementRadius;
  Hrir h;
  h.left.resize(static_cast<std::size_t>(length_));
  h.right.resize(static_cast<std::size_t>(length_));
  float delay_left = 0, delay_right = 0;
  std::lock_guard<std::mutex> lock(mutex_);
  mysofa_getfilter_float(sofa_, static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()),
                         h.left.data(), h.right.data(), &delay_left, &delay_right);
  // The MIT KEMAR set keeps its interaural delay inside the responses; a set
  // that reports separate delays gets them applied here.
  auto shift = [](std::vector<float>& ir, float delay_s, double fs) {
    const auto n = static_cast<std::size_t>(std::lround(delay_s * fs));
    if (n == 0) return;
    ir.insert(ir.begin(), n, 0.0f);
    ir.resize(ir.size() - n);
  };
  shift(h.left, delay_left, sample_rate_);
  shift(h.right, delay_right, sample_rate_);
  return h;
}

Eigen::Vector3d world_to_head(const Eigen::Vector3d& world_direction, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * world_direction.x() + s * world_direction.y(), -s * world_direction.x() + c * world_direction.y(),
          world_direction.z()};
}

}  // namespace daf::sim
