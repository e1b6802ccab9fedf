#pragma once
// The agent's belief over where the object lies, kept for a whole episode on
// a grid aligned with the occupancy map (cells `coarsen` x its cells):
//
//   b(x) ∝ room(x) · prior(x) · Π_views miss(x, view)
//
// - prior: the sound's belief (the DAF's calibrated posterior, or a Gaussian
//   around a point estimate), mixed with a uniform share `floor_mass`, since
//   the sound can be wrong and the search must not stop where it ends;
// - room: the room as mapped now. An object rests on free floor, so a cell
//   inside furniture or a wall keeps `occupied_weight` of its probability,
//   and one that cannot be reached from the agent without crossing an
//   occupied cell (beyond the walls seen; gaps narrower than a door closed)
//   keeps `outside_weight`;
// - miss: each view lowers the cells it saw (in the field of view, within
//   range, on known floor, in line of sight) by the detector's probability of
//   missing an object there, 1 - rho · P(detect | range), the detector model
//   measured by the segmenter's evaluation (docs/vision.md). Views of one
//   place are not independent (the same object at the same distance is missed
//   the same way), hence rho = `view_independence` < 1. Cells near an object
//   candidate are not lowered: something was seen there, and whether it is
//   the target is the claim's question, not the belief's;
// - a failed claim: the benchmark's rule says the target was not within
//   `claim_reach` of the agent with a pixel in view (success_rule.hpp), so
//   every cell that view saw within that reach may keep `failed_claim_miss`
//   of its probability (not 0: the map or the object's height may hide it).
#include <Eigen/Core>

#include <functional>
#include <vector>

#include "daf/agent/cost_grid.hpp"
#include "daf/agent/path_follower.hpp"

namespace daf::agent {

// P(an object in view is detected | its range), by range bins, and, when
// measured, | its range and apparent size in pixels.
struct DetectionModel {
  std::vector<double> range_max_m;  // increasing upper edges of the bins
  std::vector<double> p_detected;   // one per bin
  std::vector<double> size_max_px;  // increasing upper edges of the size bins; empty: by range only
  std::vector<double> p_cell;       // range bin * sizes + size bin; < 0 where no object was measured
  double at(double range_m) const;
  // By range and size where that cell was measured, else by range.
  double at(double range_m, double pixels) const;
  // A readable error unless the bins are increasing and the probabilities in [0, 1].
  void check() const;
};

struct BeliefOptions {
  int coarsen = 2;                  // belief cell = coarsen x coarsen occupancy cells
  double floor_mass = 0.05;         // uniform share of the prior
  double occupied_weight = 0.05;
  double outside_weight = 1e-3;
  double wall_gap = 0.2;            // m: gaps in a wall up to twice this are closed for the room's flood fill
  double view_independence = 0.2;   // rho, tuned on validation rooms (docs/agent.md; 0.5 before)
  double fov = M_PI / 2;            // the camera's horizontal field of view
  double max_range = 5.0;           // m, farthest cell a view lowers
  double candidate_radius = 0.4;    // m around a candidate left as it is
  double claim_reach = 2.0;         // m: a claim succeeds with the target this near and in view
  // 1 (as shipped): a failed claim says nothing. 0.3, 0.1 and 0.02 were
  // no better on validation rooms (docs/agent.md).
  double failed_claim_miss = 1.0;
};

class ObjectBelief {
 public:
  ObjectBelief(const BeliefOptions& options, DetectionModel detection);
  // A new episode on the geometry of `map`; `prior_density(p)` is the sound's
  // density at world point p (any scale; all zero: a uniform prior).
  void reset(const Grid& map, const std::function<double(const Eigen::Vector2d&)>& prior_density);
  bool ready() const { return !log_evidence_.empty(); }
  // P(the target is detected | range), per 0.1 m of range from 0, for this
  // episode's target (its likely sizes); empty: the detection model by range.
  void set_target_detection(std::vector<double> by_decimetre) { target_detection_ = std::move(by_decimetre); }
  double p_detect(double range_m) const;
  // One view from `camera` on the current map; `candidates` are the
  // positions of the objects the map holds.
  void observe(const AgentState& camera, const Grid& map, const std::vector<Eigen::Vector2d>& candidates);
  // A `found` claim from `camera` that did not end the episode.
  void observe_failed_claim(const AgentState& camera, const Grid& map);
  // The posterior on the current map (room applied), normalised.
  void update_posterior(const Grid& map, const Eigen::Vector2d& agent);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  Eigen::Vector2d centre(int c, int r) const { return origin_ + resolution_ * Eigen::Vector2d(c + 0.5, r + 0.5); }
  // The (column, row) of the cell holding `p`; may lie off the grid.
  Eigen::Vector2i cell_of(const Eigen::Vector2d& p) const;
  const std::vector<double>& posterior() const { return posterior_; }
  // Posterior mass of the cells whose centres lie within `radius` of p (and pass `keep`, if given).
  double mass_within(const Eigen::Vector2d& p, double radius, const std::function<bool(const Eigen::Vector2d&)>& keep = {}) const;
  // Views observed since the reset.
  std::size_t views() const { return views_; }
  const DetectionModel& detection() const { return detection_; }
  const BeliefOptions& options() const { return options_; }

  // No occupied map cell on the segment between the two places.
  bool line_of_sight(const Grid& map, const Eigen::Vector2d& from, const Eigen::Vector2d& to) const;

 private:
  // Calls f(cell index, centre, range) for every cell the view from `camera` saw within `range`.
  void for_seen_cells(const AgentState& camera, const Grid& map, double range,
                      const std::function<void(std::size_t, const Eigen::Vector2d&, double)>& f) const;
  std::vector<std::uint8_t> reachable(const Grid& map, const Eigen::Vector2d& agent) const;

  BeliefOptions options_;
  DetectionModel detection_;
  int width_ = 0, height_ = 0;
  double resolution_ = 0.2;
  Eigen::Vector2d origin_{0, 0};
  std::vector<double> target_detection_;
  std::vector<double> log_evidence_;  // log prior + log misses
  std::vector<double> posterior_;
  std::size_t views_ = 0;
};

}  // namespace daf::agent
