#pragma once
// The agent process: at each simulator step it takes the step's pose, the
// maps of that step's view (vision_mapper), the sound's inferences and the
// loss map, decides with the search policy, and answers with the action.
//
//   in  episode_start      EpisodeStart      latched: resets the policy
//   in  pose               Pose2D            latched, seq = step
//   in  occupancy          OccupancyGrid     latched, seq = step of the view
//   in  candidates         ObjectCandidates  latched
//   in  inference          SoundInference    latched: the DAF's
//   in  modular_inference  SoundInference    latched: the modular predictor's
//   in  truth              SoundInference    latched: the true target (oracle variant)
//   in  loss_map           LossMap           latched
//   out action             AgentAction       command
//   out belief             LossMap           latched: the belief search's object belief after each step
//                                            (values -ln p, probability p; axis-aligned, seq = step)
//
// Which inference gives the position and which the categories, and whether
// the loss map is used, is the variant (config: position_source,
// category_source, use_loss_map, random). Inputs that do not come within
// their timeout are waited for no longer: the agent acts on what it has and
// reports it on its health. Inputs that fail validation are dropped. With
// claim_records set, each found claim's evidence is appended to that file
// as a JSON line (eval-nav's per-claim records).
#include <fstream>
#include <map>
#include <optional>
#include <tuple>

#include "daf/agent/search_policy.hpp"
#include "daf/runtime/component.hpp"
#include "daf/runtime/step_join.hpp"
#include "daf/runtime/messages.hpp"

namespace daf::agent_node {

class AgentNode : public runtime::Component {
 public:
  AgentNode(int argc, char** argv);

 private:
  void on_start() override;
  void on_stop() override;
  void configure_belief_search();
  void load_category_sizes(const std::string& path);
  void subscribe();
  // One step: the step's pose came (the join's trigger).
  void on_step(runtime::StepJoin::Step& s, const daf_msgs::Pose2D& pose);
  void await_step_inputs(runtime::StepJoin::Step& s, std::uint32_t step);
  agent::SoundBelief belief(runtime::StepJoin::Step& s) const;
  bool sound_ready(runtime::StepJoin::Step& s) const;
  void answer(std::uint64_t episode, std::uint32_t step, agent::Move move);
  void record_claim(std::uint64_t episode, std::uint32_t step, const daf_msgs::Pose2D& pose, const agent::ClaimEvidence& e);
  void publish_belief(std::uint64_t episode, std::uint32_t step);

  agent::PolicyConfig policy_config_;
  std::unique_ptr<agent::SearchPolicy> policy_;
  std::string position_source_ = "daf", category_source_ = "daf";
  double map_timeout_s_ = 5, sound_timeout_s_ = 30;
  std::ofstream claim_records_;  // config claim_records: a JSON line per found claim
  std::uint64_t episode_ = 0;   // of the last step served (the worker's own)
  std::int64_t answered_ = -1;  // its last step answered
  // The loss map as a field, converted (and its values sorted) once per
  // message rather than at every step; keyed by its episode, seq and stamp.
  std::optional<agent::LossField> loss_field_;
  std::tuple<std::uint64_t, std::uint32_t, std::int64_t> loss_key_{};

  std::unique_ptr<runtime::Publisher<daf_msgs::AgentAction>> action_out_;
  std::unique_ptr<runtime::Publisher<daf_msgs::LossMap>> belief_out_;
  // The latched inputs of the episode being played, joined per step (step_join.hpp).
  runtime::StepJoin join_{[this](const std::string& e) { report_error(e); }, [this] { return shutdown_requested(); }};
  runtime::StepJoin::Latch<daf_msgs::Pose2D>& pose_ = join_.latch<daf_msgs::Pose2D>("pose");
  runtime::StepJoin::Latch<daf_msgs::OccupancyGrid>& occupancy_ = join_.latch<daf_msgs::OccupancyGrid>("occupancy");
  runtime::StepJoin::Latch<daf_msgs::ObjectCandidates>& candidates_ = join_.latch<daf_msgs::ObjectCandidates>("candidates");
  runtime::StepJoin::Latch<daf_msgs::LossMap>& loss_map_ = join_.latch<daf_msgs::LossMap>("loss_map");
  std::map<std::string, runtime::StepJoin::Latch<daf_msgs::SoundInference>*> inference_{
      {"daf", &join_.latch<daf_msgs::SoundInference>("daf inference")},
      {"modular", &join_.latch<daf_msgs::SoundInference>("modular inference")},
      {"truth", &join_.latch<daf_msgs::SoundInference>("truth inference")}};
  // Declared last, so destroyed first: no callback reaches a join that is gone.
  std::unique_ptr<runtime::Subscriber<daf_msgs::EpisodeStart>> start_in_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::Pose2D>> pose_in_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::OccupancyGrid>> occupancy_in_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::ObjectCandidates>> candidates_in_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::SoundInference>> daf_in_, modular_in_, truth_in_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::LossMap>> loss_in_;
};

}  // namespace daf::agent_node
