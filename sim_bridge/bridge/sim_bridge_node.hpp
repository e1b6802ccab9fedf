#pragma once
// The sim_bridge process: plays episodes of the embedded simulator over DDS
// in lockstep with any agent (docs/simulator-contract.md).
//
//   out episode_start  EpisodeStart    latched, once per episode
//   out pose           Pose2D          latched, after every action (seq = step)
//   out audio          BinauralAudio   latched, once per episode (heard at the step-0 pose)
//   out rgbd           RgbdFrame       latched, after every action (seq = step)
//   out episode_status EpisodeStatus   command, when an episode ends, with its metrics
//   out truth          SoundInference  latched, the true target (publish_truth: for oracle bounds only)
//   in  action         AgentAction     command: must name the episode and the current step
//
// Actions for another episode or step, duplicates and unknown actions are
// ignored with a warning and counted; an agent that stays silent for
// step_timeout seconds ends the episode as a failure and the next one starts.
//
// With `records` set, the episode being played is noted in RECORDS.playing,
// with the size and last episode id of RECORDS when the note was written.
// A sim_bridge restarted after a crash (kill -9) finds the note, records
// that episode as failed ("interrupted: ..."), and goes on with the next
// one; after SIGTERM the stopped episode is recorded ("shutdown") and the
// note says so, so a next run goes on after it. A note that does not match
// its records file is reported and ignored. The note is removed when every
// episode has been played. SIGTERM/SIGINT end every wait within 100 ms.
#include <atomic>
#include <cstdint>
#include <fstream>
#include <functional>
#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "daf/runtime/component.hpp"
#include "daf/runtime/messages.hpp"
#include "daf/sim/episode.hpp"
#include "daf/sim/shard.hpp"

namespace daf::sim_bridge {

class SimBridge : public runtime::Component {
 public:
  SimBridge(int argc, char** argv);

  // Episodes played and won so far (for dafctl sim serve's summary).
  const std::vector<sim::EpisodeScore>& scores() const { return scores_; }

 private:
  void on_start() override;
  void on_stop() override;
  void play_all();
  // After a crash mid-episode: the index to go on from (0 without one).
  std::size_t recover_interrupted();
  // RECORDS.playing: episode `index` is "playing", or the run "stopped" after it.
  void write_note(std::size_t index, std::uint64_t episode_id, const char* state);
  // Polls `ready(slice)` until it is true (true), `timeout_s` passes or a stop is requested (false).
  bool wait_until(const std::function<bool(std::chrono::milliseconds)>& ready, double timeout_s) const;
  // Plays and records episode `index`; returns its episode id.
  std::uint64_t play(std::size_t index);
  void check_frame_bound();
  void publish_step(const sim::Episode& ep);
  void publish_status(const sim::Episode& ep);
  // The action answering the current step, or nothing on timeout.
  std::optional<sim::Action> wait_for_action(sim::Episode& ep, double timeout_s);
  daf_msgs::MessageHeader header(const sim::Episode& ep, std::uint32_t seq, const char* frame) const;

  sim::EpisodeConfig episode_config_;
  std::unique_ptr<sim::EpisodeWorld> world_;
  std::size_t episodes_ = 1;
  std::uint64_t seed_ = 1;
  sim::Shard shard_;  // the episodes this run plays: index mod N == K
  double step_timeout_s_ = 10, start_timeout_s_ = 60, wait_for_agent_s_ = 30, start_delay_s_ = 0, repeat_period_s_ = 2;
  bool publish_labels_ = true, publish_truth_ = false;
  std::string records_path_;
  std::ofstream records_;

  std::unique_ptr<runtime::Publisher<daf_msgs::EpisodeStart>> start_out_;
  std::unique_ptr<runtime::Publisher<daf_msgs::Pose2D>> pose_out_;
  std::unique_ptr<runtime::Publisher<daf_msgs::BinauralAudio>> audio_out_;
  std::unique_ptr<runtime::Publisher<daf_msgs::RgbdFrame>> rgbd_out_;
  std::unique_ptr<runtime::Publisher<daf_msgs::EpisodeStatus>> status_out_;
  std::unique_ptr<runtime::Publisher<daf_msgs::SoundInference>> truth_out_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::AgentAction>> action_in_;
  std::atomic<int> invalid_actions_{0};
  std::vector<sim::EpisodeScore> scores_;
  std::thread worker_;
};

}  // namespace daf::sim_bridge
