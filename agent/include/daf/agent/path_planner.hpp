#pragma once
// Paths over the cost grid, from a start to the traversable cell nearest a
// goal (within a tolerance): grid A* (the paper's choice; 8-connected, octile
// heuristic, steps weighted by CostGrid::step_cost, optimal on the grid) and
// OMPL (PRM* or RRT* in the plane over the traversable cells, then OMPL's
// path simplification), behind one interface.
#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "daf/agent/cost_grid.hpp"

namespace daf::agent {

struct Path {
  std::vector<Eigen::Vector2d> points;  // world, start first
  double length() const;
};

class PathPlanner {
 public:
  virtual ~PathPlanner() = default;
  virtual std::optional<Path> plan(const CostGrid& grid, const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                                   double tolerance) = 0;
  virtual std::string name() const = 0;
};

class GridAStar : public PathPlanner {
 public:
  std::optional<Path> plan(const CostGrid& grid, const Eigen::Vector2d& start, const Eigen::Vector2d& goal, double tolerance) override;
  std::string name() const override { return "astar"; }
  std::size_t expanded() const { return expanded_; }

 private:
  std::size_t expanded_ = 0;
};

struct OmplOptions {
  std::string planner = "prmstar";  // prmstar | rrtstar
  double time_limit_s = 0.05;
  std::uint64_t seed = 1;           // OMPL's RNG: same seed, same path
};

class OmplPlanner : public PathPlanner {
 public:
  explicit OmplPlanner(const OmplOptions& options = {});
  std::optional<Path> plan(const CostGrid& grid, const Eigen::Vector2d& start, const Eigen::Vector2d& goal, double tolerance) override;
  std::string name() const override { return "ompl_" + options_.planner; }

 private:
  OmplOptions options_;
};

// "astar" | "ompl_prmstar" | "ompl_rrtstar".
std::unique_ptr<PathPlanner> make_planner(const std::string& name, double ompl_time_limit_s = 0.05);

}  // namespace daf::agent
