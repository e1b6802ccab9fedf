#include "daf/agent/cost_grid.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace daf::agent {

std::optional<Eigen::Vector2i> Grid::cell_of(const Eigen::Vector2d& p) const {
  const double c = std::floor((p.x() - origin.x()) / resolution), r = std::floor((p.y() - origin.y()) / resolution);
  if (!(c >= 0 && r >= 0 && c < width && r < height)) return std::nullopt;
  return Eigen::Vector2i(static_cast<int>(c), static_cast<int>(r));
}

Eigen::Vector2d Grid::centre_of(const Eigen::Vector2i& cell) const {
  return origin + resolution * Eigen::Vector2d(cell.x() + 0.5, cell.y() + 0.5);
}

CostGrid::CostGrid(Grid grid, const CostOptions& options) : grid_(std::move(grid)), options_(options) { update_clearance(); }

void CostGrid::update_clearance() {
  // distanceTransform measures to the nearest zero pixel: occupied cells are zero.
  cv::Mat free(grid_.height, grid_.width, CV_8U), dist;
  for (std::size_t i = 0; i < grid_.cells.size(); ++i) free.data[i] = grid_.cells[i] == kOccupied ? 0 : 255;
  cv::distanceTransform(free, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  clearance_.resize(grid_.cells.size());
  // A cell centre at distance d (cells) from an occupied cell's centre is
  // d - 0.5 cells from that cell's nearest edge.
  for (std::size_t i = 0; i < clearance_.size(); ++i)
    clearance_[i] = static_cast<float>(std::max(0.0, (dist.at<float>(static_cast<int>(i)) - 0.5) * grid_.resolution));
}

bool CostGrid::traversable(const Eigen::Vector2d& p) const {
  const auto c = grid_.cell_of(p);
  return c && traversable(c->x(), c->y());
}

double CostGrid::step_cost(int c, int r) const {
  const auto i = grid_.index(c, r);
  double k = 1.0;
  const double margin = clearance_[i] - options_.radius, span = options_.comfort - options_.radius;
  if (margin < span) k += options_.near_penalty * (1.0 - std::max(0.0, margin) / span);
  if (grid_.cells[i] == kUnknown) k += options_.unknown_penalty;
  return k;
}

std::optional<Eigen::Vector2i> CostGrid::nearest_traversable(const Eigen::Vector2d& p, double tolerance) const {
  const int reach = static_cast<int>(std::ceil(tolerance / grid_.resolution)) + 1;
  const auto centre = grid_.cell_of(p);
  if (!centre) return std::nullopt;
  std::optional<Eigen::Vector2i> best;
  double best_d = tolerance;
  for (int dr = -reach; dr <= reach; ++dr)
    for (int dc = -reach; dc <= reach; ++dc) {
      const Eigen::Vector2i c(centre->x() + dc, centre->y() + dr);
      if (!traversable(c.x(), c.y())) continue;
      const double d = (grid_.centre_of(c) - p).norm();
      if (d <= best_d) {
        best_d = d;
        best = c;
      }
    }
  return best;
}

void CostGrid::add_obstacle(const Eigen::Vector2d& p, double radius) {
  const int reach = static_cast<int>(std::ceil(radius / grid_.resolution));
  const auto centre = grid_.cell_of(p);
  if (!centre) return;
  for (int dr = -reach; dr <= reach; ++dr)
    for (int dc = -reach; dc <= reach; ++dc) {
      const Eigen::Vector2i c(centre->x() + dc, centre->y() + dr);
      if (grid_.inside(c.x(), c.y()) && (grid_.centre_of(c) - p).norm() <= radius) grid_.cells[grid_.index(c.x(), c.y())] = kOccupied;
    }
  update_clearance();
}

}  // namespace daf::agent
