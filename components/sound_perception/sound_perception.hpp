#pragma once
// The sound-perception process: each BinauralAudio heard at the agent's
// latest pose becomes a SoundInference and a LossMap. The inputs are joined
// per sound (step_join.hpp): audio or a pose of a stale step or of an
// episode that is not being played is never used. One class serves
// both methods: "daf" (encoder + loss map, sound_perception) and
// "gradient_inversion" (the Ceres baseline, the inversion process).
#include <memory>
#include <optional>

#include "daf/model/daf_model.hpp"
#include "daf/model/belief_renderer.hpp"
#include "daf/runtime/component.hpp"
#include "daf/runtime/step_join.hpp"
#include "daf/runtime/messages.hpp"

namespace daf::perception {

class SoundPerception : public runtime::Component {
 public:
  SoundPerception(const std::string& default_name, const std::string& method, int argc, char** argv);

 private:
  void on_start() override;
  void on_stop() override;
  void on_pose(const daf_msgs::Pose2D& pose);
  // One sound: the join's trigger, served on its worker thread.
  void handle(runtime::StepJoin::Step& s, const daf_msgs::BinauralAudio& audio);
  std::optional<model::AgentPose> pose_for_listening(runtime::StepJoin::Step& s);

  std::string method_;
  std::unique_ptr<model::DafModel> model_;
  std::unique_ptr<model::BeliefRenderer> renderer_;  // a DAF's loss map and belief
  std::unique_ptr<runtime::Publisher<daf_msgs::SoundInference>> inference_out_;
  std::unique_ptr<runtime::Publisher<daf_msgs::LossMap>> loss_map_out_;
  double pose_wait_s_ = 2.0;
  std::uint32_t seq_ = 0;
  // Inference runs on the join's thread: the input threads only fill the
  // latches, so an episode start or a pose is never held up behind an
  // inference or the wait for a pose (and lost when the next one replaces it).
  runtime::StepJoin join_{[this](const std::string& e) { report_error(e); }, [this] { return shutdown_requested(); }};
  runtime::StepJoin::Latch<daf_msgs::Pose2D>& latest_pose_ = join_.latch<daf_msgs::Pose2D>("pose");  // any step
  runtime::StepJoin::Latch<daf_msgs::Pose2D>& start_pose_ = join_.latch<daf_msgs::Pose2D>("pose", false);  // step 0
  runtime::StepJoin::Latch<daf_msgs::BinauralAudio>& audio_ = join_.latch<daf_msgs::BinauralAudio>("audio");
  // Declared last, so destroyed first: no callback reaches a join that is gone.
  std::unique_ptr<runtime::Subscriber<daf_msgs::Pose2D>> pose_in_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::BinauralAudio>> audio_in_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::EpisodeStart>> start_in_;
};

}  // namespace daf::perception
