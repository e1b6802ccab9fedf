#pragma once
// One Find-Fallen episode in the embedded simulator, without DDS: a room of
// the split, a trial (the fall and its sound, the start pose at least 2 m
// from the target), the RGB-D view after every action, the found claims and
// the metrics. Deterministic in (seed, index).
#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "daf/sim/agent_body.hpp"
#include "daf/sim/camera.hpp"
#include "daf/sim/episode_metrics.hpp"
#include "daf/sim/find_fallen_reward.hpp"
#include "daf/sim/hrtf.hpp"
#include "daf/sim/optimal_reference.hpp"
#include "daf/sim/rgbd_renderer.hpp"
#include "daf/sim/success_rule.hpp"
#include "daf/sim/trial.hpp"
#include "daf/sim/worker_pool.hpp"

namespace daf::sim {

struct EpisodeConfig {
  std::vector<std::string> families{"kitchen", "study"};
  std::string split = "test";  // rooms of this split (config/sim/<family>.yaml)
  CameraModel camera;
  BodyConfig body;
  TrialConfig trial;
  SuccessRule success;
  RewardConfig reward;
  int max_steps = 200;         // actions, found claims included
  int max_found_claims = 2;
  int render_threads = 1;      // for each view; the image does not depend on it

  // Throws std::invalid_argument naming the first setting out of range
  // (the camera's and the reward's included); the Episode checks its config
  // with it.
  void validate() const;
};

// What every episode shares: the room families, the objects and the HRTF.
struct EpisodeWorld {
  std::vector<RoomFamily> families;
  ObjectCatalog catalog;
  std::unique_ptr<Hrtf> hrtf;
  // Throws config::ConfigError naming the file.
  static EpisodeWorld load(const std::string& sim_config_dir, const std::vector<std::string>& families);
  const RoomFamily& family(const std::string& name) const;
};

// Where episode `index` of a run with `seed` happens.
struct EpisodePlan {
  std::uint64_t episode_id = 0;  // seed * 100000 + index + 1: never 0
  std::string family;
  int room = 0;
  std::uint64_t trial_seed = 0;
};
// The id of episode `index` of a run with `seed`: seed * 100000 + index + 1.
std::uint64_t episode_id_of(std::uint64_t seed, std::size_t index);
EpisodePlan plan_episode(const EpisodeConfig& config, const EpisodeWorld& world, std::uint64_t seed, std::size_t index);

struct EpisodeResult {
  bool done = false, success = false;
  std::string reason;          // found | claims_exhausted | max_steps | timeout: ...
  EpisodeScore score;
  double path_length = 0, shortest_path = 0, final_distance = 0;
  int actions = 0, min_actions = 0, collisions = 0, found_claims = 0;
  // Torso actions that moved the camera, and those ignored at an end of its range.
  int height_adjustments = 0, torso_limits = 0;
};

// The range within which an object counts as seen close (m), for the records.
constexpr double kCloseViewRange = 2.0;

class Episode {
 public:
  // Throws AcousticsError when no solvable trial is found in the room.
  Episode(const EpisodeWorld& world, const EpisodeConfig& config, std::uint64_t seed, std::size_t index);
  // Becomes episode `index` of `seed` as the constructor makes it, reusing
  // the view's buffers and the render pool (no allocation per step after).
  void reset(std::uint64_t seed, std::size_t index);

  const EpisodePlan& plan() const { return plan_; }
  const Scene& scene() const { return scene_; }
  const Trial& trial() const { return trial_; }
  const TrialSound& sound() const { return sound_; }
  const RenderObject& target() const { return objects_.front(); }
  const std::vector<RenderObject>& objects() const { return objects_; }
  const OptimalReference& reference() const { return reference_; }
  const EpisodeConfig& config() const { return config_; }

  int step() const { return result_.actions; }  // actions taken so far
  const AgentPose& pose() const { return pose_; }
  const RgbdImage& view() const { return view_; }
  double camera_height() const { return camera_height_; }  // m above the floor, as the torso set it
  CameraPose camera() const { return camera_pose(config_.camera, pose_, camera_height_); }
  bool done() const { return result_.done; }

  struct StepOutcome {
    bool collided = false;
    bool torso_limit = false;  // a torso action at an end of its range: ignored
    bool claim = false, claim_succeeded = false;
    double reward = 0;        // Find Fallen's (find_fallen_reward.hpp)
    bool terminated = false;  // ended by a claim: found, or the last claim failed
    bool truncated = false;   // ended by the action budget
  };
  // Applies the agent's action; throws std::logic_error when already done.
  StepOutcome act(Action action);
  // Ends the episode as a failure (the agent went silent, say).
  void abort(const std::string& reason);
  // Actions the bridge ignored (stale, duplicate, unknown), by kind.
  void count_ignored(const std::string& kind) { ++ignored_[kind]; }

  const EpisodeResult& result() const { return result_; }
  // Per-episode record: the plan, target, start, actions, path, claims, outcome.
  nlohmann::json record() const;

 private:
  void observe();
  void finish(bool success, const std::string& reason);

  EpisodeConfig config_;
  const EpisodeWorld* world_;
  std::shared_ptr<WorkerPool> render_pool_;  // when config_.render_threads > 1
  EpisodePlan plan_;
  Scene scene_;
  Trial trial_;
  TrialSound sound_;
  std::vector<RenderObject> objects_;
  std::unique_ptr<RgbdRenderer> renderer_;
  std::unique_ptr<SuccessOracle> oracle_;
  OptimalReference reference_;
  AgentPose pose_;
  double camera_height_ = 0;
  RgbdImage view_;
  EpisodeResult result_;
  double walked_ = 0;
  int first_possible_step_ = -1;  // toolkit reference: actions and path when success first became possible
  double first_possible_path_ = 0;
  std::vector<std::string> actions_;
  std::vector<AgentPose> path_;
  std::vector<double> heights_;  // the camera's height at each place of path_
  // Per object (objects_ order): the most pixels it had in one view taken
  // within kCloseViewRange of it (the record's "objects": what fusion over
  // views is measured on, docs/vision.md).
  std::vector<std::size_t> close_view_pixels_;
  std::vector<std::size_t> pixels_;  // of the current view, by instance id 0..objects_.size()
  nlohmann::json claims_ = nlohmann::json::array();
  std::map<std::string, int> ignored_;
};

// The objects of a trial as the renderer draws them: the target (instance 1)
// first, then the distractors; yaw and look drawn from the trial's seed.
std::vector<RenderObject> trial_objects(const Trial& trial);

}  // namespace daf::sim
