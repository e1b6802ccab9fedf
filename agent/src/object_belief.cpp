#include "daf/agent/object_belief.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace daf::agent {

double DetectionModel::at(double range_m) const {
  for (std::size_t i = 0; i < range_max_m.size(); ++i)
    if (range_m <= range_max_m[i]) return p_detected[i];
  return p_detected.empty() ? 0.0 : p_detected.back();
}

double DetectionModel::at(double range_m, double pixels) const {
  if (size_max_px.empty()) return at(range_m);
  std::size_t r = 0, z = 0;
  while (r + 1 < range_max_m.size() && range_m > range_max_m[r]) ++r;
  while (z + 1 < size_max_px.size() && pixels > size_max_px[z]) ++z;
  const double p = p_cell[r * size_max_px.size() + z];
  return p >= 0 ? p : at(range_m);
}

void DetectionModel::check() const {
  if (range_max_m.empty() || range_max_m.size() != p_detected.size())
    throw std::invalid_argument("detection model: " + std::to_string(range_max_m.size()) + " range bins and " +
                                std::to_string(p_detected.size()) + " probabilities (expected as many, at least one)");
  for (std::size_t i = 0; i < range_max_m.size(); ++i) {
    if (!(p_detected[i] >= 0 && p_detected[i] <= 1))
      throw std::invalid_argument("detection model: p_detected[" + std::to_string(i) + "] is not in [0, 1]");
    if (i > 0 && !(range_max_m[i] > range_max_m[i - 1]))
      throw std::invalid_argument("detection model: range bins must increase (bin " + std::to_string(i) + ")");
  }
  if (size_max_px.empty()) return;
  if (p_cell.size() != range_max_m.size() * size_max_px.size())
    throw std::invalid_argument("detection model: " + std::to_string(p_cell.size()) + " range-size cells, expected " +
                                std::to_string(range_max_m.size() * size_max_px.size()));
  for (std::size_t i = 0; i < p_cell.size(); ++i)
    if (!(p_cell[i] <= 1)) throw std::invalid_argument("detection model: cell " + std::to_string(i) + " is above 1");
  for (std::size_t i = 1; i < size_max_px.size(); ++i)
    if (!(size_max_px[i] > size_max_px[i - 1])) throw std::invalid_argument("detection model: size bins must increase");
}

double ObjectBelief::p_detect(double range_m) const {
  if (target_detection_.empty()) return detection_.at(range_m);
  const auto i = std::min(target_detection_.size() - 1, static_cast<std::size_t>(std::max(0.0, range_m / 0.1)));
  return target_detection_[i];
}

ObjectBelief::ObjectBelief(const BeliefOptions& options, DetectionModel detection) : options_(options), detection_(std::move(detection)) {
  detection_.check();
  if (options_.coarsen < 1) throw std::invalid_argument("belief: coarsen must be at least 1");
}

void ObjectBelief::reset(const Grid& map, const std::function<double(const Eigen::Vector2d&)>& prior_density) {
  width_ = map.width / options_.coarsen;
  height_ = map.height / options_.coarsen;
  resolution_ = map.resolution * options_.coarsen;
  origin_ = map.origin;
  views_ = 0;
  target_detection_.clear();
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  std::vector<double> p(n);
  double total = 0;
  for (int r = 0; r < height_; ++r)
    for (int c = 0; c < width_; ++c) {
      const double d = std::max(0.0, prior_density(centre(c, r)));
      p[static_cast<std::size_t>(r * width_ + c)] = std::isfinite(d) ? d : 0.0;
      total += p[static_cast<std::size_t>(r * width_ + c)];
    }
  // The sound's share, then the uniform one: all of it uniform when the sound says nothing.
  const double sound = total > 0 ? 1.0 - options_.floor_mass : 0.0;
  log_evidence_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    log_evidence_[i] = std::log((total > 0 ? sound * p[i] / total : 0.0) + (1.0 - sound) / static_cast<double>(n));
  posterior_.assign(n, 1.0 / static_cast<double>(n));
}

bool ObjectBelief::line_of_sight(const Grid& map, const Eigen::Vector2d& from, const Eigen::Vector2d& to) const {
  const double length = (to - from).norm();
  const int steps = static_cast<int>(std::ceil(length / (0.5 * map.resolution)));
  for (int k = 1; k < steps; ++k) {
    const auto cell = map.cell_of(from + (to - from) * (static_cast<double>(k) / steps));
    if (cell && map.cells[map.index(cell->x(), cell->y())] == kOccupied) return false;
  }
  return true;
}

void ObjectBelief::for_seen_cells(const AgentState& camera, const Grid& map, double range_limit,
                                  const std::function<void(std::size_t, const Eigen::Vector2d&, double)>& f) const {
  const Eigen::Vector2d eye = camera.position();
  const int reach = static_cast<int>(std::ceil(range_limit / resolution_));
  const auto at = cell_of(eye);
  const int c0 = at.x(), r0 = at.y();
  for (int r = std::max(0, r0 - reach); r <= std::min(height_ - 1, r0 + reach); ++r)
    for (int c = std::max(0, c0 - reach); c <= std::min(width_ - 1, c0 + reach); ++c) {
      const Eigen::Vector2d p = centre(c, r);
      const double range = (p - eye).norm();
      if (range > range_limit || std::abs(bearing_to(camera, p)) > 0.5 * options_.fov) continue;
      const auto cell = map.cell_of(p);
      if (!cell || map.cells[map.index(cell->x(), cell->y())] != kFree) continue;  // floor not seen
      if (!line_of_sight(map, eye, p)) continue;
      f(static_cast<std::size_t>(r * width_ + c), p, range);
    }
}

void ObjectBelief::observe(const AgentState& camera, const Grid& map, const std::vector<Eigen::Vector2d>& candidates) {
  if (!ready()) return;
  ++views_;
  for_seen_cells(camera, map, options_.max_range, [&](std::size_t i, const Eigen::Vector2d& p, double range) {
    if (std::any_of(candidates.begin(), candidates.end(), [&](const Eigen::Vector2d& q) { return (q - p).norm() < options_.candidate_radius; }))
      return;
    log_evidence_[i] += std::log1p(-options_.view_independence * p_detect(range));
  });
}

void ObjectBelief::observe_failed_claim(const AgentState& camera, const Grid& map) {
  if (!ready() || options_.failed_claim_miss >= 1) return;
  const double factor = std::log(options_.failed_claim_miss);
  for_seen_cells(camera, map, options_.claim_reach, [&](std::size_t i, const Eigen::Vector2d&, double) { log_evidence_[i] += factor; });
}

// Occupancy cells reachable from the agent through cells that are not
// occupied (4-connected; unknown cells may be crossed). The walls are first
// thickened by `wall_gap`: a wall seen in pieces leaves unknown gaps between
// them, and the flood would leak through to the far side (seen: most of a
// belief outside the room), while a door is wider than twice the gap.
std::vector<std::uint8_t> ObjectBelief::reachable(const Grid& map, const Eigen::Vector2d& agent) const {
  const int w = map.width, h = map.height;
  std::vector<std::uint8_t> wall(map.cells.size(), 0), seen(map.cells.size(), 0);
  const int g = static_cast<int>(std::lround(options_.wall_gap / map.resolution));
  std::vector<Eigen::Vector2i> disc;  // the offsets within g cells
  for (int dr = -g; dr <= g; ++dr)
    for (int dc = -g; dc <= g; ++dc)
      if (dc * dc + dr * dr <= g * g) disc.emplace_back(dc, dr);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      if (map.cells[map.index(c, r)] != kOccupied) continue;
      for (const auto& d : disc)
        if (map.inside(c + d.x(), r + d.y())) wall[map.index(c + d.x(), r + d.y())] = 1;
    }
  auto start = map.cell_of(agent);
  if (!start) return seen;
  // The agent's own cell may be in a thickened wall (it stands near one): start from the nearest open one.
  if (wall[map.index(start->x(), start->y())]) {
    bool found = false;
    for (int d = 1; d <= g + 3 && !found; ++d)
      for (int dr = -d; dr <= d && !found; ++dr)
        for (int dc = -d; dc <= d && !found; ++dc)
          if (map.inside(start->x() + dc, start->y() + dr) && !wall[map.index(start->x() + dc, start->y() + dr)]) {
            *start += Eigen::Vector2i(dc, dr);
            found = true;
          }
    if (!found) return seen;
  }
  // Breadth first over flat indices; the queue is the visit order itself.
  std::vector<std::size_t> queue{map.index(start->x(), start->y())};
  queue.reserve(map.cells.size());
  seen[queue.front()] = 1;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const auto i = queue[head];
    const int c = static_cast<int>(i % static_cast<std::size_t>(w)), r = static_cast<int>(i / static_cast<std::size_t>(w));
    const auto visit = [&](bool inside, std::size_t j) {
      if (!inside || seen[j] || wall[j]) return;
      seen[j] = 1;
      queue.push_back(j);
    };
    visit(c + 1 < w, i + 1);
    visit(c > 0, i - 1);
    visit(r + 1 < h, i + static_cast<std::size_t>(w));
    visit(r > 0, i - static_cast<std::size_t>(w));
  }
  // The thickened wall's own cells next to the room are in it: an object may lie against a wall.
  std::vector<std::uint8_t> room = seen;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const auto i = map.index(c, r);
      if (!wall[i] || map.cells[i] == kOccupied) continue;
      for (int rr = std::max(0, r - g); rr <= std::min(h - 1, r + g) && !room[i]; ++rr)
        for (int cc = std::max(0, c - g); cc <= std::min(w - 1, c + g) && !room[i]; ++cc)
          if (seen[map.index(cc, rr)]) room[i] = 1;
    }
  return room;
}

void ObjectBelief::update_posterior(const Grid& map, const Eigen::Vector2d& agent) {
  if (!ready()) return;
  const auto open = reachable(map, agent);
  const double log_occupied = std::log(options_.occupied_weight), log_outside = std::log(options_.outside_weight);
  const int k = options_.coarsen;
  const double fine = resolution_ / k;
  // The map's column of each fine column of the belief and its row of each
  // fine row (-1: off the map), as Grid::cell_of computes them: looked up by
  // place, so the map's geometry may differ from the belief's.
  const auto cells_along = [&](int n, double origin, double map_origin, int map_n) {
    std::vector<int> index(static_cast<std::size_t>(n));
    for (int x = 0; x < n; ++x) {
      const double v = std::floor(((origin + fine * (x + 0.5)) - map_origin) / map.resolution);
      index[static_cast<std::size_t>(x)] = v >= 0 && v < map_n ? static_cast<int>(v) : -1;
    }
    return index;
  };
  const auto column = cells_along(width_ * k, origin_.x(), map.origin.x(), map.width);
  const auto row = cells_along(height_ * k, origin_.y(), map.origin.y(), map.height);
  double top = -INFINITY;
  std::vector<double> logp(log_evidence_.size());
  for (int r = 0; r < height_; ++r)
    for (int c = 0; c < width_; ++c) {
      // A belief cell is floor when any of its map cells is not occupied, in
      // the room when any is reachable; cells off the map count as both.
      int occupied = 0, in_room = 0;
      for (int dr = 0; dr < k; ++dr)
        for (int dc = 0; dc < k; ++dc) {
          const int mc = column[static_cast<std::size_t>(c * k + dc)], mr = row[static_cast<std::size_t>(r * k + dr)];
          if (mc < 0 || mr < 0) {
            ++in_room;
            continue;
          }
          const auto i = map.index(mc, mr);
          occupied += map.cells[i] == kOccupied;
          in_room += open[i];
        }
      const auto i = static_cast<std::size_t>(r * width_ + c);
      logp[i] = log_evidence_[i] + (occupied == k * k ? log_occupied : 0.0) + (in_room == 0 && occupied < k * k ? log_outside : 0.0);
      top = std::max(top, logp[i]);
    }
  double total = 0;
  for (std::size_t i = 0; i < logp.size(); ++i) total += posterior_[i] = std::exp(logp[i] - top);
  for (auto& v : posterior_) v /= total;
}

Eigen::Vector2i ObjectBelief::cell_of(const Eigen::Vector2d& p) const {
  return {static_cast<int>(std::floor((p.x() - origin_.x()) / resolution_)), static_cast<int>(std::floor((p.y() - origin_.y()) / resolution_))};
}

double ObjectBelief::mass_within(const Eigen::Vector2d& p, double radius, const std::function<bool(const Eigen::Vector2d&)>& keep) const {
  if (!ready()) return 0;
  const int reach = static_cast<int>(std::ceil(radius / resolution_));
  const auto at = cell_of(p);
  double m = 0;
  for (int r = std::max(0, at.y() - reach); r <= std::min(height_ - 1, at.y() + reach); ++r)
    for (int c = std::max(0, at.x() - reach); c <= std::min(width_ - 1, at.x() + reach); ++c) {
      const auto q = centre(c, r);
      if ((q - p).norm() <= radius && (!keep || keep(q))) m += posterior_[static_cast<std::size_t>(r * width_ + c)];
    }
  return m;
}

}  // namespace daf::agent
