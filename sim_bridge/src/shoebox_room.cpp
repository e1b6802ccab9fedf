#include "daf/sim/shoebox_room.hpp"

#include <cmath>
#include <sstream>

namespace daf::sim {

ShoeboxRoom ShoeboxRoom::from_materials(const Eigen::Vector3d& size, const std::string& floor,
                                        const std::string& walls, const std::string& ceiling) {
  ShoeboxRoom r;
  r.size = size;
  r.absorption[kFloor] = material_absorption(floor);
  r.absorption[kCeiling] = material_absorption(ceiling);
  for (const Surface s : {kWallX0, kWallX1, kWallY0, kWallY1}) r.absorption[s] = material_absorption(walls);
  return r;
}

ShoeboxRoom ShoeboxRoom::uniform_absorption(const Eigen::Vector3d& size, double alpha) {
  ShoeboxRoom r;
  r.size = size;
  r.absorption.fill(uniform(alpha));
  return r;
}

double ShoeboxRoom::area(Surface s) const {
  switch (s) {
    case kFloor:
    case kCeiling: return size.x() * size.y();
    case kWallX0:
    case kWallX1: return size.y() * size.z();
    default: return size.x() * size.z();
  }
}

double ShoeboxRoom::surface_area() const {
  return 2 * (size.x() * size.y() + size.y() * size.z() + size.x() * size.z());
}

BandValues ShoeboxRoom::mean_absorption() const {
  BandValues a{};
  for (int s = 0; s < kNumSurfaces; ++s)
    for (int b = 0; b < kNumBands; ++b) a[b] += area(static_cast<Surface>(s)) * absorption[s][b];
  for (auto& v : a) v /= surface_area();
  return a;
}

void ShoeboxRoom::validate() const {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(size[i]) || size[i] <= 0) {
      std::ostringstream m;
      m << "room dimension " << "LWH"[i] << " = " << size[i] << " m must be a positive number";
      throw AcousticsError(m.str());
    }
  for (int s = 0; s < kNumSurfaces; ++s)
    for (const double a : absorption[s])
      if (!(a >= 0 && a <= 1)) throw AcousticsError("absorption " + std::to_string(a) + " is outside [0, 1]");
}

void ShoeboxRoom::require_inside(const Eigen::Vector3d& p, const char* what) const {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(p[i]) || p[i] <= 0 || p[i] >= size[i]) {
      std::ostringstream m;
      m << what << " (" << p.x() << ", " << p.y() << ", " << p.z() << ") is not inside the room " << size.x() << " x "
        << size.y() << " x " << size.z() << " m";
      throw AcousticsError(m.str());
    }
}

namespace {

BandValues rt60(const ShoeboxRoom& room, bool air, double c, bool eyring) {
  const double v = room.volume(), s = room.surface_area(), k = 24 * std::log(10.0) / c;
  const BandValues a = room.mean_absorption();
  BandValues t{};
  for (int b = 0; b < kNumBands; ++b) {
    const double surfaces = eyring ? -s * std::log(1 - std::min(a[b], 1 - 1e-12)) : s * a[b];
    t[b] = k * v / (surfaces + (air ? 4 * kAirAbsorption[b] * v : 0.0));
  }
  return t;
}

}  // namespace

BandValues sabine_rt60(const ShoeboxRoom& room, bool air, double c) { return rt60(room, air, c, false); }
BandValues eyring_rt60(const ShoeboxRoom& room, bool air, double c) { return rt60(room, air, c, true); }

}  // namespace daf::sim
