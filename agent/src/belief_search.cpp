// Belief search (docs/agent.md): the agent keeps the object belief of
// object_belief.hpp and, each step,
//   1. claims `found` when a candidate in reach is the target with
//      probability at least claim_threshold, or, with none, when the
//      belief's mass in reach in front is at least view_claim_threshold;
//   2. else walks to the candidate whose probability per action is highest,
//      among those at least go_threshold likely;
//   3. else looks from where the expected find per action is highest: the
//      belief's peaks (mass within goal_spacing / 2) over the actions to
//      reach within `approach` of them (path cost by Dijkstra on the cost
//      grid, turns included), then faces the peak so the view tests it.
#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>

#include "daf/agent/search_policy.hpp"

namespace daf::agent {
namespace {

// Path cost (m, step costs included) from `start` to every belief cell, over
// the cost grid's traversable places at the belief cells' centres, 8-connected.
// Each cell's traversability and step cost are looked up once, on first use.
std::vector<double> costs_from(const ObjectBelief& belief, const CostGrid& grid, const Eigen::Vector2d& start) {
  const int w = belief.width(), h = belief.height();
  std::vector<double> cost(static_cast<std::size_t>(w * h), INFINITY);
  const auto at = belief.cell_of(start);
  const int c0 = at.x(), r0 = at.y();
  if (c0 < 0 || r0 < 0 || c0 >= w || r0 >= h) return cost;
  std::vector<std::int8_t> open(cost.size(), -1);  // -1 unknown yet, 0 blocked, 1 traversable
  std::vector<double> step(cost.size(), -1.0);      // -1 not looked up yet
  const auto traversable = [&](int c, int r) {
    auto& o = open[static_cast<std::size_t>(r * w + c)];
    if (o < 0) o = grid.traversable(belief.centre(c, r)) ? 1 : 0;
    return o == 1;
  };
  const auto step_cost = [&](int c, int r) {
    auto& s = step[static_cast<std::size_t>(r * w + c)];
    if (s < 0) {
      const auto cell = grid.grid().cell_of(belief.centre(c, r));
      s = cell ? grid.step_cost(cell->x(), cell->y()) : 1.0;
    }
    return s;
  };
  double length[3][3];  // the step's length (m), by (dr, dc)
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc) length[dr + 1][dc + 1] = belief.resolution() * std::hypot(dc, dr);
  using Item = std::pair<double, int>;
  std::vector<Item> heap;
  heap.reserve(cost.size());
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue(std::greater<>{}, std::move(heap));
  cost[static_cast<std::size_t>(r0 * w + c0)] = 0;
  queue.emplace(0.0, r0 * w + c0);
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > cost[static_cast<std::size_t>(i)]) continue;
    const int c = i % w, r = i / w;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        const int nc = c + dc, nr = r + dr;
        if ((dc == 0 && dr == 0) || nc < 0 || nr < 0 || nc >= w || nr >= h || !traversable(nc, nr)) continue;
        if (dc != 0 && dr != 0 && !(traversable(c + dc, r) && traversable(c, r + dr))) continue;  // no corner cutting
        const double nd = d + length[dr + 1][dc + 1] * step_cost(nc, nr);
        const auto j = static_cast<std::size_t>(nr * w + nc);
        if (nd < cost[j]) {
          cost[j] = nd;
          queue.emplace(nd, static_cast<int>(j));
        }
      }
  }
  return cost;
}

// The belief's mass in a (2k+1)-cell square around every cell, by a summed-area table.
std::vector<double> box_mass(const ObjectBelief& belief, int k) {
  const int w = belief.width(), h = belief.height();
  std::vector<double> sat(static_cast<std::size_t>((w + 1) * (h + 1)), 0.0), out(static_cast<std::size_t>(w * h));
  const auto at = [&](int c, int r) -> double& { return sat[static_cast<std::size_t>(r * (w + 1) + c)]; };
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) at(c + 1, r + 1) = belief.posterior()[static_cast<std::size_t>(r * w + c)] + at(c, r + 1) + at(c + 1, r) - at(c, r);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const int c1 = std::max(0, c - k), r1 = std::max(0, r - k), c2 = std::min(w, c + k + 1), r2 = std::min(h, r + k + 1);
      out[static_cast<std::size_t>(r * w + c)] = at(c2, r2) - at(c1, r2) - at(c2, r1) + at(c1, r1);
    }
  return out;
}

}  // namespace

void SearchPolicy::start_belief(const Grid& occupancy, const SoundBelief& sound, const LossField* loss) {
  belief_.emplace(config_.belief, config_.detection);
  // The loss map is on the bus whichever variant runs: only one that uses it
  // may start from it (modular_belief starting from the DAF's belief whenever
  // the map came in time was the ablation mixed with `full`, by chance).
  const bool has_belief = config_.use_loss_map && loss && !loss->probability.empty() && loss->probability.size() == loss->values.size();
  const double sigma = config_.sound_sigma;
  belief_->reset(occupancy, [&](const Eigen::Vector2d& p) {
    if (has_belief) return loss->density_at(p);
    if (sound.position) return std::exp(-0.5 * (p - *sound.position).squaredNorm() / (sigma * sigma));
    return 0.0;  // no sound: uniform
  });
  // P(detect | range) for this target: the detection model at each likely
  // category's apparent size, fill * (size * focal / range)^2 pixels,
  // weighted by the sound's category probabilities.
  double informed = 0;
  for (int c = 0; c < kNumCategories; ++c) informed += config_.category_size_m[static_cast<std::size_t>(c)] > 0 ? sound.category_prob[static_cast<std::size_t>(c)] : 0.0;
  if (informed <= 0 || config_.detection.size_max_px.empty()) return;
  std::vector<double> curve;
  for (double r = 0.05; r < config_.belief.max_range + 0.1; r += 0.1) {
    double p = 0;
    for (int c = 0; c < kNumCategories; ++c) {
      const double size = config_.category_size_m[static_cast<std::size_t>(c)];
      if (size <= 0) continue;
      const double px = config_.fill_factor * std::pow(size * config_.camera_focal_px / std::max(r, 0.3), 2);
      p += sound.category_prob[static_cast<std::size_t>(c)] * config_.detection.at(r, px);
    }
    curve.push_back(p / informed);
  }
  belief_->set_target_detection(std::move(curve));
}

std::optional<Decision> SearchPolicy::look_from_viewpoint(const CostGrid& grid, const AgentState& a) {
  const auto& b = *belief_;
  const int half = std::max(1, static_cast<int>(std::lround(0.5 * config_.goal_spacing / b.resolution())));
  const auto mass = box_mass(b, half);
  const auto cost = costs_from(b, grid, a.position());
  const int w = b.width(), h = b.height();
  // The cells with their keys beside them, so that the heap's comparisons
  // read no other array (the same comparisons in the same order as on the
  // indices alone, hence the same order).
  struct Ranked {
    double mass, own;
    int cell;
  };
  std::vector<Ranked> ranked(static_cast<std::size_t>(w * h));
  for (int i = 0; i < w * h; ++i)
    ranked[static_cast<std::size_t>(i)] = {mass[static_cast<std::size_t>(i)], b.posterior()[static_cast<std::size_t>(i)], i};
  const auto n_top = std::min<std::size_t>(ranked.size(), 2000);
  std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(n_top), ranked.end(),
                    [](const Ranked& x, const Ranked& y) {
                      // Boxes of equal mass (one sharp cell inside several): the one whose own cell holds more.
                      if (std::abs(x.mass - y.mass) > 1e-9 * std::max(x.mass, y.mass)) return x.mass > y.mass;
                      return x.own > y.own;
                    });
  // Path cost (m) to stand within `approach` of p; infinite when no such place is reachable.
  const int reach = static_cast<int>(std::ceil(config_.approach / b.resolution()));
  const auto metres_to = [&](const Eigen::Vector2d& p) {
    const auto at = b.cell_of(p);
    const int pc = at.x(), pr = at.y();
    double metres = INFINITY;
    for (int r = std::max(0, pr - reach); r <= std::min(h - 1, pr + reach); ++r)
      for (int c = std::max(0, pc - reach); c <= std::min(w - 1, pc + reach); ++c)
        if ((b.centre(c, r) - p).norm() <= config_.approach) metres = std::min(metres, cost[static_cast<std::size_t>(r * w + c)]);
    return metres;
  };
  // The peaks: reachable cells whose box mass is the largest within goal_spacing, not yet looked at;
  // each scored by its mass over the actions to reach within `approach` of it and face it.
  // The cells within goal_spacing of a peak or of a place looked at, marked as each is known.
  std::vector<std::uint8_t> near(ranked.size(), 0);
  const int spread = static_cast<int>(std::ceil(config_.goal_spacing / b.resolution())) + 1;
  const auto mark_near = [&](const Eigen::Vector2d& q) {
    const auto at = b.cell_of(q);
    for (int r = std::max(0, at.y() - spread); r <= std::min(h - 1, at.y() + spread); ++r)
      for (int c = std::max(0, at.x() - spread); c <= std::min(w - 1, at.x() + spread); ++c)
        if ((q - b.centre(c, r)).norm() < config_.goal_spacing) near[static_cast<std::size_t>(r * w + c)] = 1;
  };
  for (const auto& q : looked_) mark_near(q);
  std::optional<Eigen::Vector2d> best;
  double best_score = 0, current_score = 0;
  int peaks = 0;
  for (std::size_t k = 0; k < n_top && peaks < config_.goals; ++k) {
    const int cell = ranked[k].cell;
    const auto i = static_cast<std::size_t>(cell);
    const auto p = b.centre(cell % w, cell / w);
    if (near[i]) continue;
    const double metres = metres_to(p);
    if (!std::isfinite(metres)) continue;
    ++peaks;
    mark_near(p);
    const double actions = metres / config_.step_length + std::abs(bearing_to(a, p)) / config_.turn_angle;
    const double score = mass[i] / (actions + 1.0);
    if (view_goal_ && (*view_goal_ - p).norm() < 0.5 * config_.goal_spacing) current_score = score;
    if (score > best_score) best_score = score, best = p;
  }
  if (!best) return std::nullopt;
  // Keep the current goal unless another is clearly better: no dithering between two peaks.
  if (!(view_goal_ && current_score > 0 && best_score < config_.switch_gain * current_score)) view_goal_ = best;
  const Eigen::Vector2d goal = *view_goal_;
  if ((a.position() - goal).norm() <= config_.approach + 0.05) {
    if (auto turn = face(a, goal, config_.found_angle)) return Decision{*turn, "facing a belief peak", std::nullopt, goal};
    looked_.push_back(goal);  // faced from near: its cells are in this view
    view_goal_.reset();
    return Decision{Move::Left, "looked at a belief peak", std::nullopt, goal};
  }
  if (auto d = go_to(grid, a, goal, config_.approach, "to a belief peak")) {
    if (!d->path) {
      looked_.push_back(goal);  // unreachable: not a place to look from
      view_goal_.reset();
    }
    return d;
  }
  return std::nullopt;
}

// A claim with no candidate: when the belief holds at least
// view_claim_threshold of its mass in the claim's reach in front.
std::optional<Decision> SearchPolicy::claim_by_view(const AgentState& a, const Grid& occupancy) {
  if (claims_left_ <= 0 || config_.view_claim_threshold >= 1) return std::nullopt;
  const double reach = config_.view_claim_distance > 0 ? config_.view_claim_distance : config_.claim_distance;
  const double angle = config_.view_claim_angle > 0 ? config_.view_claim_angle : config_.found_angle;
  std::vector<Eigen::Vector2d> kept;  // the cells in reach in front, for the claim's record
  const double in_front = belief_->mass_within(a.position(), reach, [&](const Eigen::Vector2d& p) {
    const bool in = (p - a.position()).norm() >= 0.3 && std::abs(bearing_to(a, p)) <= angle && !blocked(p) &&
                    belief_->line_of_sight(occupancy, a.position(), p);
    if (in) kept.push_back(p);
    return in;
  });
  if (!(in_front >= claim_scale() * config_.view_claim_threshold && in_front > 0)) return std::nullopt;
  --claims_left_;
  // Where the belief holds the object in front: its mean over those cells.
  Eigen::Vector2d mean(0, 0);
  for (const auto& q : kept) {
    const auto c = belief_->cell_of(q);
    mean += belief_->posterior()[static_cast<std::size_t>(c.y() * belief_->width() + c.x())] * q;
  }
  const ClaimEvidence e{"view", mean / in_front, in_front, 0.0, in_front, -1};
  return Decision{Move::Found, "found: the belief holds the object in front", std::nullopt, a.position(), e};
}

// 1 until the last late_claim_actions actions, then down to 0 at the episode's last.
double SearchPolicy::claim_scale() const {
  if (config_.late_claim_actions <= 0 || max_steps_ <= 0) return 1.0;
  const int left = max_steps_ - steps_ + 1;  // this action included
  return std::clamp(static_cast<double>(left - 1) / config_.late_claim_actions, 0.0, 1.0);
}

Decision SearchPolicy::decide_belief(const AgentState& a, const Grid& occupancy, const std::vector<CandidateObs>& candidates,
                                     const SoundBelief& sound, const LossField* loss) {
  if (!belief_) start_belief(occupancy, sound, loss);
  std::vector<Eigen::Vector2d> seen;
  for (const auto& c : candidates) seen.push_back(c.position);
  belief_->observe(a, occupancy, seen);
  if (last_move_ == Move::Found) belief_->observe_failed_claim(a, occupancy);  // still running: the claim failed
  belief_->update_posterior(occupancy, a.position());
  CostGrid grid(occupancy, config_.cost);
  for (const auto& bump : bumps_) grid.add_obstacle(bump, 0.12);
  const auto wanted = targets(sound);
  double sound_total = 0;
  for (const float p : sound.category_prob) sound_total += p;
  const auto p_category = [&](const CandidateObs& c) {
    if (!config_.category_by_sound || !(sound_total > 0)) return c.probability_of(wanted);
    double same = 0;
    for (int k = 0; k < kNumCategories; ++k) same += sound.category_prob[static_cast<std::size_t>(k)] * c.probability(k);
    return same / sound_total;
  };
  const auto p_target = [&](const CandidateObs& c) {
    const double m = belief_->mass_within(c.position, config_.claim_radius), pc = p_category(c);
    if (!config_.claim_by_both) return 1.0 - (1.0 - pc) * (1.0 - m);
    const double ml = m * pc / config_.category_chance;
    return ml > 0 ? ml / (ml + 1.0 - m) : 0.0;
  };
  // 1. Claim the likeliest candidate in reach.
  const CandidateObs* claim = nullptr;
  const double scale = claim_scale();
  double claim_p = scale * config_.claim_threshold;
  for (const auto& c : candidates) {
    if (blocked(c.position) || claims_left_ <= 0) continue;
    if ((c.position - a.position()).norm() > config_.claim_distance || std::abs(bearing_to(a, c.position)) > config_.found_angle) continue;
    if (const double p = p_target(c); p >= claim_p && p > 0) claim_p = p, claim = &c;
  }
  if (claim) {
    --claims_left_;
    const ClaimEvidence e{"candidate", claim->position, claim_p, p_category(*claim), belief_->mass_within(claim->position, config_.claim_radius),
                          claim->category};
    return {Move::Found, "found: a candidate likely the target in front", std::nullopt, claim->position, e};
  }
  // ...or, with no such candidate, the place in front when the belief holds
  // the object there: small objects are often missed by the segmenter
  // (docs/vision.md), and the sound and the views around may still say where it is.
  if (auto d = claim_by_view(a, occupancy)) return *d;
  // 2. The candidate with the highest probability per action.
  std::vector<std::pair<double, const CandidateObs*>> ranked;
  for (const auto& c : candidates) {
    const double p = p_target(c);
    const auto near = [&](const Eigen::Vector2d& q) { return (q - c.position).norm() < 0.5; };
    if (p < config_.go_threshold || blocked(c.position) || claims_left_ <= 0 || std::any_of(passed_.begin(), passed_.end(), near)) continue;
    const double actions = (c.position - a.position()).norm() / config_.step_length + std::abs(bearing_to(a, c.position)) / config_.turn_angle;
    ranked.emplace_back(p / (actions + 1.0), &c);
  }
  std::sort(ranked.begin(), ranked.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  for (const auto& [score, c] : ranked) {
    if ((c->position - a.position()).norm() <= config_.approach + 0.05) {
      if (auto turn = face(a, c->position, config_.found_angle)) return {*turn, "facing a likely candidate", std::nullopt, c->position};
      passed_.push_back(c->position);  // in reach and faced, below the claim threshold: walk to it no more
      continue;
    }
    if (auto d = go_to(grid, a, c->position, config_.approach, "to a likely candidate"); d && d->path) return *d;
  }
  // 3. Where looking pays most.
  if (auto d = look_from_viewpoint(grid, a)) return *d;
  return {Move::Left, "no belief peak reachable: turning to look", std::nullopt, std::nullopt};
}

}  // namespace daf::agent
