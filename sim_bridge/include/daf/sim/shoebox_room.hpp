#pragma once
// A shoebox room: box [0, L] x [0, W] x [0, H] in metres with per-surface
// octave-band absorption, and the statistical acoustics formulas for it.
#include <Eigen/Core>

#include <array>

#include "daf/sim/materials.hpp"

namespace daf::sim {

enum Surface { kFloor, kCeiling, kWallX0, kWallX1, kWallY0, kWallY1, kNumSurfaces };

struct ShoeboxRoom {
  Eigen::Vector3d size{5, 4, 3};
  std::array<BandValues, kNumSurfaces> absorption{};

  // Floor, the four walls and the ceiling from named materials.
  static ShoeboxRoom from_materials(const Eigen::Vector3d& size, const std::string& floor, const std::string& walls,
                                    const std::string& ceiling);
  static ShoeboxRoom uniform_absorption(const Eigen::Vector3d& size, double alpha);

  double volume() const { return size.prod(); }
  double surface_area() const;
  double area(Surface s) const;
  // Area-weighted mean absorption per band.
  BandValues mean_absorption() const;
  // Throws AcousticsError naming the value when the room is not a valid box
  // or an absorption is outside [0, 1].
  void validate() const;
  // Throws AcousticsError when `p` is not strictly inside the room.
  void require_inside(const Eigen::Vector3d& p, const char* what) const;
};

constexpr double kSpeedOfSound = 343.0;

// Reverberation time per band: Sabine 0.161 V / (S a + 4 m V) and Eyring
// 0.161 V / (-S ln(1 - a) + 4 m V), with 0.161 = 24 ln(10) / c; the air term
// 4 m V only when `air` is set.
BandValues sabine_rt60(const ShoeboxRoom& room, bool air = true, double c = kSpeedOfSound);
BandValues eyring_rt60(const ShoeboxRoom& room, bool air = true, double c = kSpeedOfSound);

}  // namespace daf::sim
