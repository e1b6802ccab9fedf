#pragma once
// The occupancy grid as the planners see it: each cell's clearance (metres
// to the nearest occupied cell, by OpenCV's exact Euclidean distance
// transform), traversable when the clearance exceeds the body's radius, and
// a step cost that grows near obstacles and in unknown space (the planners
// are optimistic: unknown cells may be crossed, at a price).
#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

namespace daf::agent {

constexpr std::uint8_t kFree = 0, kOccupied = 100, kUnknown = 255;

struct Grid {
  int width = 0, height = 0;
  double resolution = 0.1;
  Eigen::Vector2d origin{0, 0};        // corner of cell (0, 0), world; the grid is axis-aligned
  std::vector<std::uint8_t> cells;     // row-major: 0 free, 100 occupied, 255 unknown

  bool inside(int c, int r) const { return c >= 0 && r >= 0 && c < width && r < height; }
  std::size_t index(int c, int r) const { return static_cast<std::size_t>(r) * static_cast<std::size_t>(width) + static_cast<std::size_t>(c); }
  std::optional<Eigen::Vector2i> cell_of(const Eigen::Vector2d& p) const;
  Eigen::Vector2d centre_of(const Eigen::Vector2i& cell) const;
};

struct CostOptions {
  double radius = 0.2;           // the body's
  double comfort = 0.45;         // m of clearance below which steps cost more
  double near_penalty = 4.0;     // extra cost per step at zero comfort margin
  double unknown_penalty = 0.5;  // extra cost per step through unknown cells
};

class CostGrid {
 public:
  CostGrid(Grid grid, const CostOptions& options = {});
  const Grid& grid() const { return grid_; }
  const CostOptions& options() const { return options_; }
  bool traversable(int c, int r) const { return grid_.inside(c, r) && clearance_[grid_.index(c, r)] > options_.radius; }
  bool traversable(const Eigen::Vector2d& p) const;
  float clearance(int c, int r) const { return clearance_[grid_.index(c, r)]; }
  // Multiplier of a step's length entering cell (c, r).
  double step_cost(int c, int r) const;
  // The traversable cell nearest to `p` within `tolerance` m, if any.
  std::optional<Eigen::Vector2i> nearest_traversable(const Eigen::Vector2d& p, double tolerance) const;
  // Marks a disc as occupied (a collision the map did not show) and updates clearances.
  void add_obstacle(const Eigen::Vector2d& p, double radius);

 private:
  void update_clearance();
  Grid grid_;
  CostOptions options_;
  std::vector<float> clearance_;
};

}  // namespace daf::agent
