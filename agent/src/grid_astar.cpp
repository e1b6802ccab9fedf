#include <cmath>
#include <limits>
#include <queue>

#include "daf/agent/path_planner.hpp"

namespace daf::agent {

double Path::length() const {
  double l = 0;
  for (std::size_t i = 1; i < points.size(); ++i) l += (points[i] - points[i - 1]).norm();
  return l;
}

std::optional<Path> GridAStar::plan(const CostGrid& cg, const Eigen::Vector2d& start, const Eigen::Vector2d& goal, double tolerance) {
  expanded_ = 0;
  const auto& g = cg.grid();
  const auto s = g.cell_of(start);
  const auto t = cg.nearest_traversable(goal, tolerance);
  if (!s || !t) return std::nullopt;
  const auto n = g.cells.size();
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<std::int32_t> parent(n, -1);
  std::vector<bool> closed(n, false);
  const auto h = [&](int c, int r) {  // octile distance in cells: admissible, step costs are >= 1
    const double dx = std::abs(c - t->x()), dy = std::abs(r - t->y());
    return (dx + dy) + (std::sqrt(2.0) - 2) * std::min(dx, dy);
  };
  using Item = std::pair<double, std::int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const auto si = static_cast<std::int32_t>(g.index(s->x(), s->y()));
  cost[static_cast<std::size_t>(si)] = 0;
  open.push({h(s->x(), s->y()), si});
  const auto ti = static_cast<std::int32_t>(g.index(t->x(), t->y()));
  static const int dc[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!open.empty()) {
    const auto [f, i] = open.top();
    open.pop();
    if (closed[static_cast<std::size_t>(i)]) continue;
    closed[static_cast<std::size_t>(i)] = true;
    ++expanded_;
    if (i == ti) break;
    const int c = i % g.width, r = i / g.width;
    for (int k = 0; k < 8; ++k) {
      const int nc = c + dc[k], nr = r + dr[k];
      if (!cg.traversable(nc, nr)) continue;
      // No corner cutting: a diagonal step needs both side cells free.
      if (k >= 4 && (!cg.traversable(c + dc[k], r) || !cg.traversable(c, r + dr[k]))) continue;
      const auto j = static_cast<std::int32_t>(g.index(nc, nr));
      const double step = (k < 4 ? 1.0 : std::sqrt(2.0)) * cg.step_cost(nc, nr);
      if (cost[static_cast<std::size_t>(i)] + step < cost[static_cast<std::size_t>(j)]) {
        cost[static_cast<std::size_t>(j)] = cost[static_cast<std::size_t>(i)] + step;
        parent[static_cast<std::size_t>(j)] = i;
        open.push({cost[static_cast<std::size_t>(j)] + h(nc, nr), j});
      }
    }
  }
  if (!closed[static_cast<std::size_t>(ti)]) return std::nullopt;
  Path p;
  for (std::int32_t i = ti; i != -1; i = parent[static_cast<std::size_t>(i)])
    p.points.push_back(g.centre_of({i % g.width, i / g.width}));
  std::reverse(p.points.begin(), p.points.end());
  p.points.front() = start;
  return p;
}

}  // namespace daf::agent
