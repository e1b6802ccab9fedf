#pragma once
// The vision_mapper process: every RgbdFrame (its depth, and its camera pose
// in the world) is segmented, back-projected and fused into the episode's
// top-down maps, which are published after each frame.
//
//   in  rgbd        RgbdFrame         latched (the simulator's last view)
//   in  episode_start EpisodeStart    latched (which episode's frames to map)
//   out occupancy   OccupancyGrid     latched, seq = the frame's step
//   out semantic    SemanticGrid      latched
//   out candidates  ObjectCandidates  latched
//
// Segmentation: "model" (models/seg, the trained segmenter) or "oracle" (the
// frame's own category labels, for ablations). The model's probabilities are
// used at its 1/2-resolution output (segmentation_scale 2, the default) or
// upsampled to the frame's (1). A frame of a new episode
// resets the maps, centred where the camera stands. A frame that fails
// validation (sizes that disagree with the buffers, NaN or negative depth, a
// non-unit quaternion) never reaches the maps: it is dropped and reported.
#include <memory>
#include <optional>
#include <utility>

#include "daf/runtime/component.hpp"
#include "daf/runtime/step_join.hpp"
#include "daf/runtime/messages.hpp"
#include "daf/vision/segmenter.hpp"
#include "daf/vision/top_down_map.hpp"

namespace daf::vision_mapper {

class VisionMapper : public runtime::Component {
 public:
  VisionMapper(int argc, char** argv);

 private:
  void on_start() override;
  void on_stop() override;
  // Frames are joined per step (step_join.hpp): a stale step or another
  // episode's frame is never mapped; the next episode's first frame,
  // arriving before its EpisodeStart, is mapped when that start comes.
  // Mapping runs on the join's thread, never on a subscriber's.
  void on_frame(runtime::StepJoin::Step& s, const daf_msgs::RgbdFrame& frame);
  void handle(const daf_msgs::RgbdFrame& frame);
  void publish(const daf_msgs::MessageHeader& header);

  bool oracle_ = false;
  int seg_scale_ = 2;  // probabilities at the network's 1/2 resolution: the maps sample every 2nd pixel
  std::unique_ptr<vision::Segmenter> segmenter_;
  vision::MapConfig map_config_;
  std::unique_ptr<vision::TopDownMap> map_;
  std::optional<std::uint64_t> episode_;
  std::optional<std::pair<std::uint64_t, std::uint32_t>> mapped_step_;  // the episode and step of the last frame mapped
  std::unique_ptr<runtime::Publisher<daf_msgs::OccupancyGrid>> occupancy_out_;
  std::unique_ptr<runtime::Publisher<daf_msgs::SemanticGrid>> semantic_out_;
  std::unique_ptr<runtime::Publisher<daf_msgs::ObjectCandidates>> candidates_out_;
  runtime::StepJoin join_{[this](const std::string& e) { report_error(e); }, [this] { return shutdown_requested(); }};
  runtime::StepJoin::Latch<daf_msgs::RgbdFrame>& frames_ = join_.latch<daf_msgs::RgbdFrame>("rgbd");
  // Declared last, so destroyed first: no callback reaches a join that is gone.
  std::unique_ptr<runtime::Subscriber<daf_msgs::RgbdFrame>> rgbd_in_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::EpisodeStart>> start_in_;
};

}  // namespace daf::vision_mapper
