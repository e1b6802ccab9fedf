#pragma once
// The uncertainty-aware search of the paper (section III-C), one decision per
// simulator step:
//   1. found: a candidate of a target category (the sound's top-k; with a
//      learned segmenter, likely enough to be one of them), or any
//      object candidate within near_prediction of the predicted position,
//      within found_distance and found_angle of the heading (Gan et al.,
//      CVPR 2022);
//   2. go to a target-category candidate, the best first: ranked by the DAF
//      loss map's value at its place when the loss map is used (the
//      percentile of the cell among the map's cells: lower is likelier), else
//      by the category's probability and distance;
//   3. with no candidate, go to the sound's predicted position, and look
//      around there (a full turn) on arrival;
//   4. then explore: the frontier (known free cells next to unknown ones) not
//      yet visited, the lowest loss-map percentile first when the loss map
//      is used, else the nearest (random: any).
// Paths are planned on the occupancy grid with the chosen planner and
// replanned when the goal changes, the path is blocked by new cells, or
// every few steps; a move that did not happen marks an obstacle ahead.
#include <Eigen/Core>

#include <array>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "daf/agent/cost_grid.hpp"
#include "daf/agent/object_belief.hpp"
#include "daf/agent/path_follower.hpp"
#include "daf/agent/path_planner.hpp"
#include "daf/taxonomy.hpp"

namespace daf::agent {

struct SoundBelief {
  std::array<float, kNumCategories> category_prob{};  // empty (all 0): no category information
  std::optional<Eigen::Vector2d> position;  // world
};

// A loss map over a grid rotated by `yaw` (LossMap.info).
struct LossField {
  double resolution = 0.1, yaw = 0;
  Eigen::Vector2d origin{0, 0};
  int width = 0, height = 0;
  std::vector<float> values;
  std::vector<float> probability;  // the sound's belief per cell (sums to 1), or empty
  // The belief's density (per m^2) at `p`: 0 outside the grid or without a belief.
  double density_at(const Eigen::Vector2d& p) const;
  // Percentile of the cell at `p` among all cells (0: the lowest loss), 0.5 outside.
  double percentile_at(const Eigen::Vector2d& p) const;
  bool contains(const Eigen::Vector2d& p) const;
  // The cell holding `p`, row-major, if inside.
  std::optional<std::size_t> cell_at(const Eigen::Vector2d& p) const;
  // The belief's mass in the cells whose centres lie within `radius` of p
  // (0 without a belief), and in the cells less probable than p's (0 outside).
  double mass_within(const Eigen::Vector2d& p, double radius) const;
  double mass_below(const Eigen::Vector2d& p) const;
  void prepare();  // sorts a copy of the values for percentile_at

 private:
  std::vector<float> sorted_;
};

struct CandidateObs {
  Eigen::Vector2d position{0, 0};
  int category = 0;                       // the likeliest
  float score = 0;
  int cells = 0;
  std::array<float, kNumCategories> category_prob{};  // P(category | object); all 0: sure of `category`
  // The probability that its category is one of `categories`.
  double probability_of(const std::vector<int>& categories) const;
  // Of category c.
  double probability(int c) const;
};

struct PolicyConfig {
  bool use_loss_map = true;
  bool random = false;            // no sound: explore at random, any object is a target
  int top_k = 3;
  // A candidate is of a target category when its probability of being one
  // of the top_k is at least this (with sure labels: when it is one).
  double min_target_match = 0.25;
  double found_distance = 1.5;    // m
  double found_angle = 20.0 * M_PI / 180;
  double approach = 1.0;          // m from a candidate before facing it
  double arrive = 0.6;            // m from the predicted position
  // An object of another category this near the predicted position is a
  // target too: the sound says where, the segmenter that something is
  // there, and its category is the least reliable of the three (docs/agent.md).
  double near_prediction = 1.5;   // m; 0 turns it off
  int look_around_turns = 11;
  double visited_radius = 1.0;    // m around the path that counts as visited
  int replan_every = 5;
  std::string planner = "astar";
  double ompl_time_limit_s = 0.05;
  CostOptions cost;
  FollowOptions follow;
  std::uint64_t seed = 1;

  // Belief search (belief_search.cpp) instead of the paper's rules above.
  bool belief_search = false;
  BeliefOptions belief;
  DetectionModel detection;
  // Without the sound's belief, a Gaussian of this deviation (m) around its
  // point estimate is the prior (the modular predictor's, fitted on validation).
  double sound_sigma = 1.4;
  // P(a candidate is the target), from M, the belief's mass within
  // claim_radius of it, and C, P(target category) below:
  //   both (claim_by_both): M L / (M L + 1 - M), L = C / category_chance,
  //     Bayes' rule with the belief as the prior that the target lies there
  //     and the category's agreement as the likelihood ratio against another
  //     object (category_chance: the C an object of another category
  //     scores, 0.01; tuned on validation rooms, docs/agent.md): a
  //     look-alike where the sound and the views leave the object no
  //     chance is not claimed, one where they leave it a little is;
  //   either: 1 - (1 - C) (1 - M), an OR: a look-alike anywhere scores at
  //     least C (the rule before: 36 % of its claims on the validation
  //     rooms were made with the target beyond 2 m, docs/agent.md).
  double claim_radius = 1.0;     // m
  bool claim_by_both = true;
  double category_chance = 0.01;
  // P(target category): that the sound and the view name the same category,
  // sum over c of P_sound(c) P_view(c) / sum of P_sound (true; tuned on
  // validation rooms, docs/agent.md), or the segmenter's probability that the
  // candidate is one of the sound's top_k categories (false, before).
  bool category_by_sound = true;
  // The belief search's reach for a claim (m; the paper's rules use
  // found_distance): at least approach, where it faces a candidate.
  // claim_distance and claim_threshold tuned on validation rooms for the
  // segmenter with the mask head (docs/agent.md; 1.5 m and 0.25 before);
  // both thresholds 0.10 with category_by_sound (0.15 before it).
  double claim_distance = 1.2;
  double claim_threshold = 0.10;  // to claim one in reach
  double go_threshold = 0.10;     // to walk to one
  // Belief mass in the claim's reach in front to claim with no candidate
  // there; 1 turns it off. The reach: within view_claim_distance (0: the
  // claim_distance) and view_claim_angle of the heading (0: found_angle),
  // in the line of sight. 1.5 m and 40 degrees, with 0.35 of the mass,
  // tuned on validation rooms with claim_by_both (docs/agent.md; 1.8 m and
  // 0.25 before: the mass counted out to 1.8 m put the claim's object 1.0
  // to 1.5 m off, beyond the benchmark's 2 m, in most failed view claims).
  double view_claim_threshold = 0.35;
  double view_claim_distance = 1.5;               // m
  double view_claim_angle = 40.0 * M_PI / 180;    // rad
  // A claim still held when the episode ends is worth nothing: over its
  // last late_claim_actions actions both claim thresholds fall linearly to
  // 0 at the last (the episode's max_steps, given to reset). 0: off. 20,
  // tuned on validation rooms with the claims by both (docs/agent.md: two
  // more found on each of two draws of 100, the timeouts' held claims).
  int late_claim_actions = 20;
  // The target's detection by its likely apparent size: the largest
  // dimension of each category (m; all 0: unknown, detection by range only),
  // the camera's focal length (px) and the share of the square of that
  // dimension an object on the floor fills in the image.
  std::array<double, kNumCategories> category_size_m{};
  double camera_focal_px = 150;   // 300 px across 90 degrees (config/sim/serve.yaml; 128 at 256 px)
  double fill_factor = 0.3;
  int goals = 12;                // belief peaks scored as places to look from
  double goal_spacing = 1.5;     // m between two peaks
  double step_length = 0.25;     // m per forward action
  double turn_angle = M_PI / 6;  // per turn action
  double switch_gain = 1.3;      // a new goal must score this much more than the current one
};

// What a found claim rested on, for the per-claim records (eval-nav joins
// them with the simulator's: the estimate's error, the true distance).
struct ClaimEvidence {
  std::string kind;                 // candidate (an object seen) | view (the belief's mass in front) | rule (the paper's)
  Eigen::Vector2d position{0, 0};   // where the agent believed the claimed object was (world)
  double probability = 0;           // the claim's P(target)
  double category = 0;              // P(target category) of the candidate (0 for a view claim)
  double mass = 0;                  // the belief's mass near the candidate, or in the view's reach
  int candidate_category = -1;      // the candidate's likeliest category (-1: none)
};

struct Decision {
  Move move = Move::Left;
  std::string reason;   // what the agent is doing, for logs and health
  std::optional<Path> path;
  std::optional<Eigen::Vector2d> goal;
  std::optional<ClaimEvidence> claim;  // with move Found
};

class SearchPolicy {
 public:
  explicit SearchPolicy(const PolicyConfig& config);
  // A new episode: forgets everything; `claims` found claims are allowed.
  // The random draws start again from the seed and the episode's id, so an
  // episode plays the same whichever episodes came before it (a part of a
  // sharded evaluation, dafctl eval-nav --shard, equals the whole run).
  // `max_steps`: the episode's action budget (0: unknown).
  void reset(int claims = 2, std::uint64_t episode_id = 0, int max_steps = 0);
  Decision decide(const AgentState& agent, const Grid& occupancy, const std::vector<CandidateObs>& candidates,
                  const SoundBelief& sound, const LossField* loss);
  const PolicyConfig& config() const { return config_; }
  // The object belief of the episode (belief search only; null before its first step).
  const ObjectBelief* belief() const { return belief_ && belief_->ready() ? &*belief_ : nullptr; }

 private:
  Decision decide_paper(const AgentState& agent, const Grid& occupancy, const std::vector<CandidateObs>& candidates,
                        const SoundBelief& sound, const LossField* loss);
  // belief_search.cpp
  Decision decide_belief(const AgentState& agent, const Grid& occupancy, const std::vector<CandidateObs>& candidates,
                         const SoundBelief& sound, const LossField* loss);
  void start_belief(const Grid& occupancy, const SoundBelief& sound, const LossField* loss);
  std::optional<Decision> look_from_viewpoint(const CostGrid& grid, const AgentState& agent);
  std::optional<Decision> claim_by_view(const AgentState& agent, const Grid& occupancy);
  std::vector<int> targets(const SoundBelief& sound) const;
  std::optional<Decision> go_to(const CostGrid& grid, const AgentState& agent, const Eigen::Vector2d& goal, double tolerance,
                                const std::string& why);
  void remember(const AgentState& agent);
  bool visited(const Eigen::Vector2d& p) const;
  bool blocked(const Eigen::Vector2d& p) const;

  PolicyConfig config_;
  std::unique_ptr<PathPlanner> planner_;
  std::mt19937_64 rng_;
  int claims_left_ = 2, max_steps_ = 0, steps_ = 0, look_around_left_ = -1, since_plan_ = 0;
  double claim_scale() const;  // belief_search.cpp: late_claim_actions' factor on the thresholds
  bool reached_prediction_ = false;
  std::optional<AgentState> last_pose_;
  std::optional<Move> last_move_;
  std::vector<Eigen::Vector2d> trail_, bumps_, rejected_, unreachable_;
  std::optional<Path> path_;
  std::optional<Eigen::Vector2d> path_goal_;
  std::optional<Eigen::Vector2d> explore_goal_;
  std::optional<ObjectBelief> belief_;
  std::optional<Eigen::Vector2d> view_goal_;
  std::vector<Eigen::Vector2d> looked_;  // belief peaks looked at from near
  std::vector<Eigen::Vector2d> passed_;  // candidates faced from near and not claimed
};

}  // namespace daf::agent
