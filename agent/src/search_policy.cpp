#include "daf/agent/search_policy.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "daf/frames.hpp"

namespace daf::agent {

double LossField::percentile_at(const Eigen::Vector2d& p) const {
  const auto i = cell_at(p);
  if (sorted_.empty() || !i) return 0.5;
  const float v = values[*i];
  return static_cast<double>(std::lower_bound(sorted_.begin(), sorted_.end(), v) - sorted_.begin()) / static_cast<double>(sorted_.size());
}

std::optional<std::size_t> LossField::cell_at(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d l = world_to_ego(p, origin, yaw);  // the grid's own frame: origin at its corner
  const int col = static_cast<int>(std::floor(l.x() / resolution)), row = static_cast<int>(std::floor(l.y() / resolution));
  if (col < 0 || row < 0 || col >= width || row >= height) return std::nullopt;
  return static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col);
}

double LossField::density_at(const Eigen::Vector2d& p) const {
  const auto i = cell_at(p);
  if (!i || probability.size() != values.size()) return 0;
  return probability[*i] / (resolution * resolution);
}

bool LossField::contains(const Eigen::Vector2d& p) const { return cell_at(p).has_value(); }

double LossField::mass_within(const Eigen::Vector2d& p, double radius) const {
  if (probability.size() != values.size()) return 0;
  const Eigen::Vector2d l = world_to_ego(p, origin, yaw);  // in the grid's frame distances are the world's
  double m = 0;
  const int c0 = std::max(0, static_cast<int>(std::floor((l.x() - radius) / resolution)));
  const int c1 = std::min(width - 1, static_cast<int>(std::floor((l.x() + radius) / resolution)));
  const int r0 = std::max(0, static_cast<int>(std::floor((l.y() - radius) / resolution)));
  const int r1 = std::min(height - 1, static_cast<int>(std::floor((l.y() + radius) / resolution)));
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c)
      if ((Eigen::Vector2d((c + 0.5) * resolution, (r + 0.5) * resolution) - l).norm() <= radius)
        m += probability[static_cast<std::size_t>(r * width + c)];
  return m;
}

double LossField::mass_below(const Eigen::Vector2d& p) const {
  const auto i = cell_at(p);
  if (!i || probability.size() != values.size()) return 0;
  double m = 0;
  for (const float q : probability) m += q < probability[*i] ? q : 0.0f;
  return m;
}

void LossField::prepare() {
  sorted_ = values;
  std::sort(sorted_.begin(), sorted_.end());
}

double CandidateObs::probability(int c) const {
  const bool sure = std::all_of(category_prob.begin(), category_prob.end(), [](float p) { return p == 0; });
  if (sure) return c == category ? 1.0 : 0.0;
  return c >= 0 && c < kNumCategories ? category_prob[static_cast<std::size_t>(c)] : 0.0;
}

double CandidateObs::probability_of(const std::vector<int>& categories) const {
  double p = 0;
  for (const int c : categories) p += probability(c);
  return std::min(p, 1.0);
}

SearchPolicy::SearchPolicy(const PolicyConfig& c) : config_(c), planner_(make_planner(c.planner, c.ompl_time_limit_s)), rng_(c.seed) {}

void SearchPolicy::reset(int claims, std::uint64_t episode_id, int max_steps) {
  rng_.seed(config_.seed ^ (episode_id * 0x9E3779B97F4A7C15ull));  // golden-ratio mixing: nearby ids, distant streams
  belief_.reset();
  view_goal_.reset();
  looked_.clear();
  passed_.clear();
  claims_left_ = claims;
  max_steps_ = max_steps;
  steps_ = 0;
  look_around_left_ = -1;
  since_plan_ = 0;
  reached_prediction_ = false;
  last_pose_.reset();
  last_move_.reset();
  trail_.clear();
  bumps_.clear();
  rejected_.clear();
  unreachable_.clear();
  path_.reset();
  path_goal_.reset();
  explore_goal_.reset();
}

std::vector<int> SearchPolicy::targets(const SoundBelief& sound) const {
  std::vector<int> order(kNumCategories);
  std::iota(order.begin(), order.end(), 0);
  const bool informed = std::any_of(sound.category_prob.begin(), sound.category_prob.end(), [](float p) { return p > 0; });
  if (config_.random || !informed) return order;  // any object is a target
  std::partial_sort(order.begin(), order.begin() + config_.top_k, order.end(),
                    [&](int a, int b) { return sound.category_prob[static_cast<std::size_t>(a)] > sound.category_prob[static_cast<std::size_t>(b)]; });
  order.resize(static_cast<std::size_t>(config_.top_k));
  return order;
}

bool SearchPolicy::visited(const Eigen::Vector2d& p) const {
  return std::any_of(trail_.begin(), trail_.end(), [&](const Eigen::Vector2d& q) { return (p - q).norm() < config_.visited_radius; });
}

bool SearchPolicy::blocked(const Eigen::Vector2d& p) const {
  const auto near = [&](const std::vector<Eigen::Vector2d>& v, double r) {
    return std::any_of(v.begin(), v.end(), [&](const Eigen::Vector2d& q) { return (p - q).norm() < r; });
  };
  return near(rejected_, 1.0) || near(unreachable_, 0.3);
}

void SearchPolicy::remember(const AgentState& a) {
  // A forward move that left the pose where it was hit something the map lacks.
  if (last_pose_ && last_move_ == Move::Forward && (a.position() - last_pose_->position()).norm() < 0.05) {
    bumps_.push_back(a.position() + 0.3 * Eigen::Vector2d(std::cos(a.yaw), std::sin(a.yaw)));
    path_.reset();
  }
  if (last_move_ == Move::Found) {  // still running after a claim: it failed here
    rejected_.push_back(a.position() + 1.0 * Eigen::Vector2d(std::cos(a.yaw), std::sin(a.yaw)));
    path_.reset();
  }
  trail_.push_back(a.position());
  last_pose_ = a;
}

std::optional<Decision> SearchPolicy::go_to(const CostGrid& grid, const AgentState& a, const Eigen::Vector2d& goal, double tolerance,
                                            const std::string& why) {
  if ((a.position() - goal).norm() <= tolerance) return std::nullopt;  // arrived
  const bool same_goal = path_goal_ && (*path_goal_ - goal).norm() < 0.2;
  bool valid = path_ && same_goal && since_plan_ < config_.replan_every;
  if (valid)
    for (const auto& p : path_->points)
      if (!grid.traversable(p) && (p - a.position()).norm() > 0.3) {
        valid = false;
        break;
      }
  if (!valid) {
    path_ = planner_->plan(grid, a.position(), goal, tolerance);
    path_goal_ = goal;
    since_plan_ = 0;
    if (!path_) {
      unreachable_.push_back(goal);
      return Decision{Move::Left, why + ": unreachable", std::nullopt, goal};
    }
  }
  ++since_plan_;
  // Drop the points already behind: the path starts where the agent is.
  while (path_->points.size() > 2 && (path_->points[1] - a.position()).norm() < 0.3) path_->points.erase(path_->points.begin());
  return Decision{follow(*path_, a, config_.follow), why, path_, goal};
}

Decision SearchPolicy::decide(const AgentState& a, const Grid& occupancy, const std::vector<CandidateObs>& candidates,
                              const SoundBelief& sound, const LossField* loss) {
  ++steps_;
  remember(a);
  const auto decision = config_.belief_search && !config_.random ? decide_belief(a, occupancy, candidates, sound, loss)
                                                                 : decide_paper(a, occupancy, candidates, sound, loss);
  last_move_ = decision.move;
  return decision;
}

Decision SearchPolicy::decide_paper(const AgentState& a, const Grid& occupancy, const std::vector<CandidateObs>& candidates,
                                    const SoundBelief& sound, const LossField* loss) {
  CostGrid grid(occupancy, config_.cost);
  for (const auto& b : bumps_) grid.add_obstacle(b, 0.12);
  const auto wanted = targets(sound);
  const auto is_target_category = [&](const CandidateObs& c) { return c.probability_of(wanted) >= config_.min_target_match; };
  const auto is_target = [&](const CandidateObs& c) {
    return is_target_category(c) ||
           (sound.position && config_.near_prediction > 0 && (c.position - *sound.position).norm() <= config_.near_prediction);
  };
  const bool loss_on = config_.use_loss_map && loss && !config_.random;
  // 1. Found.
  for (const auto& c : candidates) {
    if (!is_target(c) || blocked(c.position)) continue;
    if ((c.position - a.position()).norm() <= config_.found_distance && std::abs(bearing_to(a, c.position)) <= config_.found_angle &&
        claims_left_ > 0) {
      --claims_left_;
      return {Move::Found, "found: a candidate of a target category in front", std::nullopt, c.position,
              ClaimEvidence{"rule", c.position, 0.0, c.probability_of(wanted), 0.0, c.category}};
    }
  }
  // 2. The best target-category candidate.
  std::vector<const CandidateObs*> ranked;
  for (const auto& c : candidates)
    if (is_target(c) && !blocked(c.position)) ranked.push_back(&c);
  const auto rank = [&](const CandidateObs* c) {
    const double dist = (c->position - a.position()).norm();
    const double category = 0.5 * (1.0 - c->probability_of(wanted));  // a matching category first
    if (loss_on) return category + loss->percentile_at(c->position) + 0.02 * dist;
    double p = 0;  // that the sound and the view name the same category
    for (int k = 0; k < kNumCategories; ++k) p += sound.category_prob[static_cast<std::size_t>(k)] * c->probability(k);
    return category - p + 0.02 * dist;
  };
  std::sort(ranked.begin(), ranked.end(), [&](const CandidateObs* x, const CandidateObs* y) { return rank(x) < rank(y); });
  for (const auto* c : ranked) {
    const double d = (c->position - a.position()).norm();
    if (d <= config_.approach + 0.05) {
      if (auto turn = face(a, c->position, config_.found_angle)) return {*turn, "facing a candidate", std::nullopt, c->position};
      continue;  // facing and near but not claimable: found rule refused it (claims spent)
    }
    if (auto d2 = go_to(grid, a, c->position, config_.approach, "to a target-category candidate")) {
      if (d2->path) return *d2;
    }
  }
  // 3. The predicted position, then a look around there.
  if (sound.position && !reached_prediction_ && !config_.random && !blocked(*sound.position)) {
    if ((a.position() - *sound.position).norm() <= config_.arrive) {
      reached_prediction_ = true;
      look_around_left_ = config_.look_around_turns;
    } else if (auto d = go_to(grid, a, *sound.position, config_.arrive, "to the predicted position")) {
      if (d->path) return *d;
      reached_prediction_ = true;  // unreachable: give it up
    } else {
      reached_prediction_ = true;
      look_around_left_ = config_.look_around_turns;
    }
  }
  if (look_around_left_ > 0) {
    --look_around_left_;
    return {Move::Left, "looking around at the predicted position", std::nullopt, sound.position};
  }
  // 4. Explore the frontier.
  if (explore_goal_ && ((a.position() - *explore_goal_).norm() < 0.6 || blocked(*explore_goal_))) explore_goal_.reset();
  if (!explore_goal_) {
    const auto& g = grid.grid();
    std::vector<Eigen::Vector2d> frontier;
    for (int r = 1; r + 1 < g.height; r += 2)
      for (int c = 1; c + 1 < g.width; c += 2) {
        if (g.cells[g.index(c, r)] != kFree || !grid.traversable(c, r)) continue;
        bool edge = false;
        for (int k = 0; k < 4 && !edge; ++k) {
          const int nc = c + (k == 0) - (k == 1), nr = r + (k == 2) - (k == 3);
          edge = g.cells[g.index(nc, nr)] == kUnknown;
        }
        const auto p = g.centre_of({c, r});
        if (edge && !visited(p) && !blocked(p) && (p - a.position()).norm() > 1.0) frontier.push_back(p);
      }
    if (!frontier.empty()) {
      if (config_.random) {
        explore_goal_ = frontier[std::uniform_int_distribution<std::size_t>(0, frontier.size() - 1)(rng_)];
      } else {
        const auto score = [&](const Eigen::Vector2d& p) {
          const double dist = (p - a.position()).norm();
          return loss_on ? loss->percentile_at(p) + 0.05 * dist : dist;
        };
        explore_goal_ = *std::min_element(frontier.begin(), frontier.end(),
                                          [&](const Eigen::Vector2d& x, const Eigen::Vector2d& y) { return score(x) < score(y); });
      }
    }
  }
  if (explore_goal_) {
    if (auto d = go_to(grid, a, *explore_goal_, 0.3, "exploring the frontier")) {
      if (!d->path) explore_goal_.reset();
      return *d;
    }
    explore_goal_.reset();
  }
  return {Move::Left, "nothing to do: turning to look", std::nullopt, std::nullopt};
}

}  // namespace daf::agent
