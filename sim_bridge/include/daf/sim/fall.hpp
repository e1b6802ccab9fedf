#pragma once
// The fall of an object: dropped from rest (plus a small horizontal push) at
// a height, it strikes the floor at sqrt(2 g h), bounces with restitution e
// (each bounce leaves e times the normal speed and flies 2 v / g), slides on
// with a tangential loss per impact, reflects off walls and furniture, and
// settles when the bounces are too weak to hear. Each impact's time and
// normal speed drive the synthesis; the resting place is the ground truth.
#include <Eigen/Core>

#include <vector>

#include "daf/sim/scene.hpp"

namespace daf::sim {

constexpr double kGravity = 9.81;

struct Impact {
  double time_s = 0;            // since release
  Eigen::Vector2d position;     // on the floor
  double normal_speed = 0;      // m/s
};

struct FallParams {
  Eigen::Vector2d drop{0, 0};
  double height = 2.0;          // of the object's bottom above the floor, m
  Eigen::Vector2d push{0, 0};   // horizontal velocity at release, m/s
  double restitution = 0.5;
  double tangential_keep = 0.6; // horizontal speed kept per impact (assumed)
  double min_speed = 0.15;      // m/s: below, the object settles (a bounce of ~1 mm)
  double object_radius = 0.05;  // keeps it this far from walls and furniture
};

struct FallResult {
  std::vector<Impact> impacts;
  Eigen::Vector2d rest{0, 0};
};

FallResult simulate_fall(const Scene& scene, const FallParams& p);

}  // namespace daf::sim
