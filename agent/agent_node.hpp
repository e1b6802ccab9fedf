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
// reports it on its health. Inputs that fail validation are dropped.
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "daf/agent/search_policy.hpp"
#include "daf/runtime/component.hpp"
#include "daf/runtime/episode_slot.hpp"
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
  void decide_loop();
  void on_episode_start(const daf_msgs::EpisodeStart& m);
  void restart_slots(std::uint64_t episode, std::vector<std::string>& dropped);
  // Waits (up to `timeout`) until `ready` holds under the lock.
  bool wait(std::unique_lock<std::mutex>& lock, double timeout_s, const std::function<bool()>& ready);
  agent::SoundBelief belief(std::uint64_t episode) const;
  bool sound_ready(std::uint64_t episode) const;

  agent::PolicyConfig policy_config_;
  std::unique_ptr<agent::SearchPolicy> policy_;
  std::string position_source_ = "daf", category_source_ = "daf";
  double map_timeout_s_ = 5, sound_timeout_s_ = 30;

  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<daf_msgs::EpisodeStart> start_;
  // The latched inputs of the episode being played (episode_slot.hpp).
  runtime::EpisodeSlot<daf_msgs::Pose2D> pose_;
  runtime::EpisodeSlot<daf_msgs::OccupancyGrid> occupancy_;
  runtime::EpisodeSlot<daf_msgs::ObjectCandidates> candidates_;
  runtime::EpisodeSlot<daf_msgs::LossMap> loss_map_;
  std::map<std::string, runtime::EpisodeSlot<daf_msgs::SoundInference>> inference_{{"daf", {}}, {"modular", {}}, {"truth", {}}};

  void publish_belief(std::uint64_t episode, std::uint32_t step);
  std::unique_ptr<runtime::Publisher<daf_msgs::AgentAction>> action_out_;
  std::unique_ptr<runtime::Publisher<daf_msgs::LossMap>> belief_out_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::EpisodeStart>> start_in_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::Pose2D>> pose_in_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::OccupancyGrid>> occupancy_in_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::ObjectCandidates>> candidates_in_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::SoundInference>> daf_in_, modular_in_, truth_in_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::LossMap>> loss_in_;
  std::thread worker_;
};

}  // namespace daf::agent_node
