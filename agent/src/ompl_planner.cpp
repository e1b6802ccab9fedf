#include <ompl/base/MotionValidator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "daf/agent/path_planner.hpp"

namespace daf::agent {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

constexpr double kStartEscape = 0.15;  // m: the start may sit in an inflated cell (the map grew around the agent)

Eigen::Vector2d point_of(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1]};
}

// A motion is valid when every cell its segment crosses is traversable, or
// the part in that cell lies within the start's escape: exact on the grid.
// Points checked every 5 mm could step over a corner the segment clips (a
// path of RRT* through an inflated cell, in 1 of the test's CI runs).
class GridMotionValidator : public ob::MotionValidator {
 public:
  GridMotionValidator(const ob::SpaceInformationPtr& si, const CostGrid& cg, Eigen::Vector2d start)
      : ob::MotionValidator(si), cg_(cg), start_(std::move(start)) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override { return free(point_of(s1), point_of(s2)); }

  // For planners that ask where a motion stops being valid (not PRM* or
  // RRT*): conservatively at its start.
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const override {
    if (free(point_of(s1), point_of(s2))) return true;
    if (last.first) si_->copyState(last.first, s1);
    last.second = 0;
    return false;
  }

 private:
  // The cells from a to b in order (Amanatides and Woo's traversal), each
  // with the part of the segment inside it, [t0, t1] of a + t (b - a).
  bool free(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    const auto& g = cg_.grid();
    const Eigen::Vector2d u = (a - g.origin) / g.resolution, d = (b - a) / g.resolution;
    int c = static_cast<int>(std::floor(u.x())), r = static_cast<int>(std::floor(u.y()));
    const int step_c = d.x() > 0 ? 1 : -1, step_r = d.y() > 0 ? 1 : -1;
    constexpr double kNever = std::numeric_limits<double>::infinity();
    double next_c = d.x() != 0 ? ((step_c > 0 ? c + 1 : c) - u.x()) / d.x() : kNever;
    double next_r = d.y() != 0 ? ((step_r > 0 ? r + 1 : r) - u.y()) / d.y() : kNever;
    const double delta_c = d.x() != 0 ? 1.0 / std::abs(d.x()) : kNever, delta_r = d.y() != 0 ? 1.0 / std::abs(d.y()) : kNever;
    double t0 = 0;
    for (int guard = 0; guard < 4 * (g.width + g.height) + 4; ++guard) {
      const double t1 = std::min({next_c, next_r, 1.0});
      if (!cg_.traversable(c, r) && !((a + t0 * (b - a) - start_).norm() < kStartEscape && (a + t1 * (b - a) - start_).norm() < kStartEscape))
        return false;
      if (t1 >= 1.0) return true;
      t0 = t1;
      if (next_c < next_r) {
        c += step_c;
        next_c += delta_c;
      } else {
        r += step_r;
        next_r += delta_r;
      }
    }
    return false;
  }

  const CostGrid& cg_;
  const Eigen::Vector2d start_;
};

}  // namespace

OmplPlanner::OmplPlanner(const OmplOptions& options) : options_(options) {
  if (options_.planner != "prmstar" && options_.planner != "rrtstar")
    throw std::invalid_argument("ompl planner '" + options_.planner + "': expected prmstar or rrtstar");
  static std::once_flag once;
  std::call_once(once, [this] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(options_.seed);  // process-wide, before any planner draws
  });
}

std::optional<Path> OmplPlanner::plan(const CostGrid& cg, const Eigen::Vector2d& start, const Eigen::Vector2d& goal, double tolerance) {
  const auto& g = cg.grid();
  const auto t = cg.nearest_traversable(goal, tolerance);
  if (!t || !g.cell_of(start)) return std::nullopt;
  const Eigen::Vector2d target = g.centre_of(*t);
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, g.origin.x());
  bounds.setHigh(0, g.origin.x() + g.width * g.resolution);
  bounds.setLow(1, g.origin.y());
  bounds.setHigh(1, g.origin.y() + g.height * g.resolution);
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  // A short escape from the start is allowed (kStartEscape).
  ss.setStateValidityChecker([&cg, start](const ob::State* s) {
    const Eigen::Vector2d p = point_of(s);
    return cg.traversable(p) || (p - start).norm() < kStartEscape;
  });
  ss.getSpaceInformation()->setMotionValidator(std::make_shared<GridMotionValidator>(ss.getSpaceInformation(), cg, start));
  ob::ScopedState<> s(space), e(space);
  s[0] = start.x();
  s[1] = start.y();
  e[0] = target.x();
  e[1] = target.y();
  ss.setStartAndGoalStates(s, e, 0.5 * g.resolution);
  if (options_.planner == "prmstar") ss.setPlanner(std::make_shared<og::PRMstar>(ss.getSpaceInformation()));
  else ss.setPlanner(std::make_shared<og::RRTstar>(ss.getSpaceInformation()));
  if (ss.solve(options_.time_limit_s) != ob::PlannerStatus::EXACT_SOLUTION) return std::nullopt;
  ss.simplifySolution(options_.time_limit_s);
  Path p;
  for (const auto* st : ss.getSolutionPath().getStates()) {
    const auto* v = st->as<ob::RealVectorStateSpace::StateType>();
    p.points.emplace_back(v->values[0], v->values[1]);
  }
  return p;
}

std::unique_ptr<PathPlanner> make_planner(const std::string& name, double ompl_time_limit_s) {
  if (name == "astar") return std::make_unique<GridAStar>();
  if (name == "ompl_prmstar" || name == "ompl_rrtstar") {
    OmplOptions o;
    o.planner = name.substr(5);
    o.time_limit_s = ompl_time_limit_s;
    return std::make_unique<OmplPlanner>(o);
  }
  throw std::invalid_argument("planner '" + name + "': expected astar, ompl_prmstar or ompl_rrtstar");
}

}  // namespace daf::agent
