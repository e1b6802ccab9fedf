#pragma once
// The sound-perception process: each BinauralAudio heard at the agent's
// latest pose becomes a SoundInference and a LossMap. Inputs go through
// EpisodeSlots (episode_slot.hpp): audio or a pose of a stale step or of an
// episode that is not being played is never used. One class serves
// both methods: "daf" (encoder + loss map, sound_perception) and
// "gradient_inversion" (the Ceres baseline, the inversion process).
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "daf/model/daf_model.hpp"
#include "daf/model/belief_renderer.hpp"
#include "daf/runtime/component.hpp"
#include "daf/runtime/episode_slot.hpp"
#include "daf/runtime/messages.hpp"

namespace daf::perception {

class SoundPerception : public runtime::Component {
 public:
  SoundPerception(const std::string& default_name, const std::string& method, int argc, char** argv);

 private:
  void on_start() override;
  void on_stop() override;
  void on_pose(const daf_msgs::Pose2D& pose);
  void on_audio(const daf_msgs::BinauralAudio& audio);
  void on_episode_start(const daf_msgs::EpisodeStart& start);
  void work();                  // the worker thread: each new current audio, once
  void handle_current_audio();  // once per audio message
  void handle(const daf_msgs::BinauralAudio& audio);
  std::optional<model::AgentPose> pose_for_listening(std::uint64_t episode);

  std::string method_;
  std::unique_ptr<model::DafModel> model_;
  std::unique_ptr<model::BeliefRenderer> renderer_;  // a DAF's loss map and belief
  std::unique_ptr<runtime::Publisher<daf_msgs::SoundInference>> inference_out_;
  std::unique_ptr<runtime::Publisher<daf_msgs::LossMap>> loss_map_out_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::Pose2D>> pose_in_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::BinauralAudio>> audio_in_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::EpisodeStart>> start_in_;
  // Inference runs on its own thread: the input threads only fill the slots,
  // so an episode start or a pose is never held up behind an inference or
  // the wait for a pose (and lost when the next episode's replaces it).
  std::mutex mutex_;  // the slots, handled_, stopping_
  std::condition_variable wake_;
  runtime::EpisodeSlot<daf_msgs::Pose2D> latest_pose_, start_pose_;  // any step; step 0
  runtime::EpisodeSlot<daf_msgs::BinauralAudio> audio_;
  std::optional<std::uint64_t> handled_;  // audio_.version() of the last audio handled
  bool stopping_ = false;
  std::thread worker_;
  double pose_wait_s_ = 2.0;
  std::uint32_t seq_ = 0;
};

}  // namespace daf::perception
