#include "daf/vision/top_down_map.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace daf::vision {

TopDownMap::TopDownMap(const MapConfig& config, const Eigen::Vector2d& centre) : config_(config) { reset(centre); }

void TopDownMap::reset(const Eigen::Vector2d& centre) {
  const double half = 0.5 * config_.cells * config_.resolution;
  origin_ = centre - Eigen::Vector2d(half, half);
  const auto n = static_cast<std::size_t>(config_.cells) * static_cast<std::size_t>(config_.cells);
  obstacle_hits_.assign(n, 0);
  floor_hits_.assign(n, 0);
  object_evidence_.assign(n * kCategories, 0.0f);
  other_evidence_.assign(n, 0.0f);
  views_ = 0;
}

std::optional<std::pair<int, int>> TopDownMap::cell_of(const Eigen::Vector2d& p) const {
  const double fc = std::floor((p.x() - origin_.x()) / config_.resolution), fr = std::floor((p.y() - origin_.y()) / config_.resolution);
  if (!(fc >= 0 && fr >= 0 && fc < config_.cells && fr < config_.cells)) return std::nullopt;
  return std::make_pair(static_cast<int>(fc), static_cast<int>(fr));
}

Eigen::Vector2d TopDownMap::centre_of(int col, int row) const {
  return origin_ + config_.resolution * Eigen::Vector2d(col + 0.5, row + 0.5);
}

void TopDownMap::integrate(const DepthView& view, const Intrinsics& k, const CameraPose& pose, const std::uint8_t* labels,
                           const float* label_confidence) {
  back_project(view, k, pose, config_.stride, config_.max_depth, points_);
  const float inv = static_cast<float>(1.0 / config_.resolution);
  const float ox = static_cast<float>(origin_.x()), oy = static_cast<float>(origin_.y());
  const float obs_lo = static_cast<float>(config_.obstacle_min_height), obs_hi = static_cast<float>(config_.obstacle_max_height);
  const float floor_hi = static_cast<float>(config_.floor_max_height), obj_hi = static_cast<float>(config_.object_max_height);
  const int n = config_.cells;
  for (const auto& wp : points_) {
    const int col = static_cast<int>(std::floor((wp.p.x() - ox) * inv)), row = static_cast<int>(std::floor((wp.p.y() - oy) * inv));
    if (col < 0 || row < 0 || col >= n || row >= n) continue;
    const auto cell = index(col, row);
    const float z = wp.p.z();
    if (z >= obs_lo && z <= obs_hi && obstacle_hits_[cell] < 65535) ++obstacle_hits_[cell];
    else if (z < floor_hi && floor_hits_[cell] < 65535) ++floor_hits_[cell];
    if (!labels) continue;
    const std::uint8_t label = labels[wp.pixel];
    const float w = label_confidence ? label_confidence[wp.pixel] : 1.0f;
    if (label >= kLabelFirstCategory && label < kLabelFirstCategory + kCategories && w >= config_.min_label_confidence) {
      if (z <= obj_hi) object_evidence_[cell * kCategories + (label - kLabelFirstCategory)] += w;
    } else {
      other_evidence_[cell] += w;
    }
  }
  ++views_;
}

std::uint8_t TopDownMap::occupancy(int col, int row) const {
  const auto c = index(col, row);
  if (obstacle_hits_[c] >= config_.min_obstacle_hits) return kOccupied;
  return obstacle_hits_[c] + floor_hits_[c] > 0 ? kFree : kUnknown;
}

std::vector<std::uint8_t> TopDownMap::occupancy_cells() const {
  std::vector<std::uint8_t> out(obstacle_hits_.size());
  for (int r = 0; r < config_.cells; ++r)
    for (int c = 0; c < config_.cells; ++c) out[index(c, r)] = occupancy(c, r);
  return out;
}

std::vector<float> TopDownMap::occupancy_confidence() const {
  std::vector<float> out(obstacle_hits_.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const float h = obstacle_hits_[i] >= config_.min_obstacle_hits ? obstacle_hits_[i] : floor_hits_[i] + obstacle_hits_[i];
    out[i] = 1.0f - std::exp(-h / 5.0f);
  }
  return out;
}

std::optional<std::pair<int, float>> TopDownMap::best(std::size_t cell) const {
  const float* e = &object_evidence_[cell * kCategories];
  const auto it = std::max_element(e, e + kCategories);
  if (*it < config_.min_object_evidence) return std::nullopt;
  float total = other_evidence_[cell];
  for (int k = 0; k < kCategories; ++k) total += e[k];
  const float share = *it / total;
  if (share < config_.min_object_share) return std::nullopt;
  return std::make_pair(static_cast<int>(it - e), share);
}

std::vector<std::uint8_t> TopDownMap::semantic_cells() const {
  std::vector<std::uint8_t> out(other_evidence_.size(), kNoCategory);
  for (std::size_t i = 0; i < out.size(); ++i)
    if (const auto b = best(i)) out[i] = static_cast<std::uint8_t>(b->first);
  return out;
}

std::vector<float> TopDownMap::semantic_confidence() const {
  std::vector<float> out(other_evidence_.size(), 0.0f);
  for (std::size_t i = 0; i < out.size(); ++i)
    if (const auto b = best(i)) out[i] = b->second;
  return out;
}

std::vector<Candidate> TopDownMap::candidates() const {
  const int n = config_.cells;
  const auto sem = semantic_cells();
  std::vector<Candidate> out;
  cv::Mat mask(n, n, CV_8U), comp;
  for (int k = 0; k < kCategories; ++k) {
    bool any = false;
    for (int i = 0; i < n * n; ++i) {
      mask.data[i] = sem[static_cast<std::size_t>(i)] == k ? 255 : 0;
      any = any || mask.data[i];
    }
    if (!any) continue;
    const int count = cv::connectedComponents(mask, comp, 8, CV_32S);
    std::vector<Candidate> found(static_cast<std::size_t>(count));
    std::vector<Eigen::Vector2d> weighted(static_cast<std::size_t>(count), Eigen::Vector2d::Zero());
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) {
        const int id = comp.at<int>(r, c);
        if (id == 0) continue;
        auto& f = found[static_cast<std::size_t>(id)];
        const auto cell = index(c, r);
        const float e = object_evidence_[cell * kCategories + static_cast<std::size_t>(k)];
        weighted[static_cast<std::size_t>(id)] += static_cast<double>(e) * centre_of(c, r);
        f.evidence += e;
        f.score += best(cell)->second;
        ++f.cells;
      }
    for (int id = 1; id < count; ++id) {
      auto f = found[static_cast<std::size_t>(id)];
      f.category = k;
      f.position = weighted[static_cast<std::size_t>(id)] / f.evidence;
      f.score /= static_cast<float>(f.cells);
      out.push_back(f);
    }
  }
  std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) { return a.evidence > b.evidence; });
  return out;
}

}  // namespace daf::vision
