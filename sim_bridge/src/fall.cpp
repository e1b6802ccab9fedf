#include "daf/sim/fall.hpp"

#include <cmath>

namespace daf::sim {
namespace {

// Moves from `from` by `step`, reflecting off walls and furniture (the
// velocity component into the obstacle reverses and halves).
Eigen::Vector2d slide(const Scene& scene, const Eigen::Vector2d& from, Eigen::Vector2d step, Eigen::Vector2d& velocity,
                      double radius) {
  Eigen::Vector2d p = from + step;
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Vector2d trial = from;
    trial[axis] = p[axis];
    if (!scene.is_free(trial, radius)) {
      p[axis] = from[axis];
      velocity[axis] *= -0.5;
    }
  }
  return p;
}

}  // namespace

FallResult simulate_fall(const Scene& scene, const FallParams& p) {
  FallResult r;
  Eigen::Vector2d pos = p.drop, vel = p.push;
  double t = std::sqrt(2 * p.height / kGravity);
  pos = slide(scene, pos, vel * t, vel, p.object_radius);
  double v = std::sqrt(2 * kGravity * p.height);
  while (v >= p.min_speed && r.impacts.size() < 64) {
    r.impacts.push_back({t, pos, v});
    v *= p.restitution;
    vel *= p.tangential_keep;
    const double flight = 2 * v / kGravity;
    pos = slide(scene, pos, vel * flight, vel, p.object_radius);
    t += flight;
  }
  r.rest = pos;
  return r;
}

}  // namespace daf::sim
