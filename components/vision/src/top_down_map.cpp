#include "daf/vision/top_down_map.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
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
  object_evidence_.assign(n * kNumCategories, 0.0f);
  has_object_.assign(n, 0);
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
                           const PixelProbabilities* probs) {
  back_project(view, k, pose, config_.stride, config_.max_depth, points_);
  const float inv = static_cast<float>(1.0 / config_.resolution);
  const float ox = static_cast<float>(origin_.x()), oy = static_cast<float>(origin_.y());
  const float obs_lo = static_cast<float>(config_.obstacle_min_height), obs_hi = static_cast<float>(config_.obstacle_max_height);
  const float floor_hi = static_cast<float>(config_.floor_max_height), obj_hi = static_cast<float>(config_.object_max_height);
  const int n = config_.cells;
  const bool soft = probs && probs->object && probs->category;
  const int scale = soft ? std::max(1, probs->scale) : 1, plane_width = (view.width + scale - 1) / scale;
  const auto plane = static_cast<std::size_t>(plane_width) * static_cast<std::size_t>((view.height + scale - 1) / scale);
  for (const auto& wp : points_) {
    const int col = static_cast<int>(std::floor((wp.p.x() - ox) * inv)), row = static_cast<int>(std::floor((wp.p.y() - oy) * inv));
    if (col < 0 || row < 0 || col >= n || row >= n) continue;
    const auto cell = index(col, row);
    const float z = wp.p.z();
    if (z >= obs_lo && z <= obs_hi && obstacle_hits_[cell] < 65535) ++obstacle_hits_[cell];
    else if (z < floor_hi && floor_hits_[cell] < 65535) ++floor_hits_[cell];
    if (!soft && !labels) continue;
    const std::uint8_t label = labels ? labels[wp.pixel] : kLabelBackground;
    const bool labelled_object = label >= kLabelFirstCategory && label < kLabelFirstCategory + kNumCategories;
    const std::size_t at = soft ? static_cast<std::size_t>((wp.pixel / view.width) / scale * plane_width + (wp.pixel % view.width) / scale) : 0;
    const float p_object = soft ? probs->object[at] : (labelled_object ? 1.0f : 0.0f);
    if (p_object >= config_.min_object_probability) {
      // Higher than an object on the floor can be: furniture or clutter, not evidence.
      if (z <= obj_hi) add_object(cell, p_object, soft ? probs->category : nullptr, soft ? at : label - kLabelFirstCategory, plane);
    } else {
      other_evidence_[cell] += 1.0f - p_object;
    }
  }
  ++views_;
}

// `category` null: a sure label, `pixel` is then the category itself.
void TopDownMap::add_object(std::size_t cell, float p_object, const float* category, std::size_t pixel, std::size_t plane) {
  float* e = &object_evidence_[cell * kNumCategories];
  has_object_[cell] = 1;
  if (!category) {
    e[pixel] += p_object;
    return;
  }
  for (int c = 0; c < kNumCategories; ++c) e[c] += p_object * category[static_cast<std::size_t>(c) * plane + pixel];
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

float hit_confidence(float hits) { return 1.0f - std::exp(-hits / 5.0f); }

namespace {

// hit_confidence of 0, 1, 2, ... hits, made once: the map asks it of every
// cell at every view. From kSureHits on it is 1 in float (tested).
constexpr int kSureHits = 128;
const std::array<float, kSureHits> kHitConfidence = [] {
  std::array<float, kSureHits> t{};
  for (int h = 0; h < kSureHits; ++h) t[static_cast<std::size_t>(h)] = hit_confidence(static_cast<float>(h));
  return t;
}();

}  // namespace

std::vector<float> TopDownMap::occupancy_confidence() const {
  std::vector<float> out(obstacle_hits_.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int h = obstacle_hits_[i] >= config_.min_obstacle_hits ? obstacle_hits_[i] : floor_hits_[i] + obstacle_hits_[i];
    out[i] = h < kSureHits ? kHitConfidence[static_cast<std::size_t>(h)] : 1.0f;
  }
  return out;
}

TopDownMap::ObjectCells TopDownMap::object_cells() const {
  ObjectCells out{std::vector<std::uint8_t>(other_evidence_.size(), kNoCategory), std::vector<float>(other_evidence_.size(), 0.0f)};
  // Most cells never saw an object pixel: their evidence sums to exactly 0.
  const bool skip_empty = config_.min_object_evidence > 0;
  for (std::size_t i = 0; i < out.share.size(); ++i) {
    if (skip_empty && !has_object_[i]) continue;
    const float* e = &object_evidence_[i * kNumCategories];
    float object = 0;
    for (int k = 0; k < kNumCategories; ++k) object += e[k];
    if (object < config_.min_object_evidence) continue;
    const float share = object / (object + other_evidence_[i]);
    if (share < config_.min_object_share) continue;
    out.category[i] = static_cast<std::uint8_t>(std::max_element(e, e + kNumCategories) - e);
    out.share[i] = share;
  }
  return out;
}

std::vector<Candidate> TopDownMap::candidates(const ObjectCells& objects) const {
  const int n = config_.cells;
  cv::Mat mask(n, n, CV_8U), comp;
  const auto& share = objects.share;
  for (std::size_t i = 0; i < share.size(); ++i) mask.data[i] = objects.category[i] == kNoCategory ? 0 : 255;
  const int count = cv::connectedComponents(mask, comp, 8, CV_32S);
  std::vector<Candidate> found(static_cast<std::size_t>(std::max(count, 1)));
  std::vector<Eigen::Vector2d> weighted(found.size(), Eigen::Vector2d::Zero());
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const auto id = static_cast<std::size_t>(comp.at<int>(r, c));
      if (id == 0) continue;
      auto& f = found[id];
      const auto cell = index(c, r);
      float e = 0;
      for (int k = 0; k < kNumCategories; ++k) {
        const float v = object_evidence_[cell * kNumCategories + static_cast<std::size_t>(k)];
        f.category_prob[static_cast<std::size_t>(k)] += v;
        e += v;
      }
      weighted[id] += static_cast<double>(e) * centre_of(c, r);
      f.evidence += e;
      f.score += share[cell];
      ++f.cells;
    }
  std::vector<Candidate> out;
  for (std::size_t id = 1; id < found.size(); ++id) {
    auto f = found[id];
    for (auto& p : f.category_prob) p /= f.evidence;
    f.category = static_cast<int>(std::max_element(f.category_prob.begin(), f.category_prob.end()) - f.category_prob.begin());
    f.position = weighted[id] / f.evidence;
    f.score /= static_cast<float>(f.cells);
    out.push_back(f);
  }
  std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) { return a.evidence > b.evidence; });
  return out;
}

}  // namespace daf::vision
