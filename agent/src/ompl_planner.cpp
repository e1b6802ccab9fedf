#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <mutex>
#include <stdexcept>

#include "daf/agent/path_planner.hpp"

namespace daf::agent {

namespace ob = ompl::base;
namespace og = ompl::geometric;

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
  // The start may sit in an inflated cell (the map grew around the agent): a
  // short escape from it is allowed.
  ss.setStateValidityChecker([&cg, start](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    const Eigen::Vector2d p(v->values[0], v->values[1]);
    return cg.traversable(p) || (p - start).norm() < 0.15;
  });
  ss.getSpaceInformation()->setStateValidityCheckingResolution(0.05 * g.resolution / space->getMaximumExtent());  // every 5 mm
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
