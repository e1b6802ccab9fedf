#include "sim_bridge_node.hpp"

#include <thread>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>

#include <nlohmann/json.hpp>

#include "daf/io/atomic_file.hpp"
#include "daf/runtime/free_memory.hpp"
#include "daf/sim/episode_config.hpp"

namespace daf::sim_bridge {
SimBridge::SimBridge(int argc, char** argv) : Component("sim_bridge", argc, argv) {}

void SimBridge::on_start() {
  allow_config_keys({"episodes", "seed", "split", "families", "camera", "body", "max_steps", "max_found_claims",
                     "min_target_pixels", "success_distance", "step_timeout", "start_timeout", "wait_for_agent", "start_delay", "repeat_period",
                     "records", "labels", "publish_truth", "sim_config_dir", "render_threads", "shard", "reward"});
  const auto& c = config();
  episode_config_ = sim::episode_config_from(c);
  episodes_ = c.get_or<std::size_t>("episodes", 1);
  seed_ = c.get_or<std::uint64_t>("seed", 1);
  shard_ = sim::Shard::parse(c.get_or<std::string>("shard", "0/1"));
  step_timeout_s_ = c.get_or<double>("step_timeout", step_timeout_s_);
  start_timeout_s_ = c.get_or<double>("start_timeout", start_timeout_s_);
  wait_for_agent_s_ = c.get_or<double>("wait_for_agent", wait_for_agent_s_);
  start_delay_s_ = c.get_or<double>("start_delay", start_delay_s_);
  repeat_period_s_ = c.get_or<double>("repeat_period", repeat_period_s_);
  if (!(repeat_period_s_ >= 0)) throw config::ConfigError("repeat_period must be >= 0 s (0: never), got " + std::to_string(repeat_period_s_));
  if (!(start_delay_s_ >= 0)) throw config::ConfigError("start_delay must be >= 0 s, got " + std::to_string(start_delay_s_));
  publish_labels_ = c.get_or<bool>("labels", true);
  publish_truth_ = c.get_or<bool>("publish_truth", false);
  records_path_ = c.get_or<std::string>("records", "");
  world_ = std::make_unique<sim::EpisodeWorld>(
      sim::EpisodeWorld::load(c.get_or<std::string>("sim_config_dir", DAF_SIM_CONFIG_DIR), episode_config_.families));
  for (const auto& f : world_->families) f.split_instances(episode_config_.split);  // an unknown split fails now
  if (!records_path_.empty()) {
    io::make_parent_directories(records_path_);
    records_.open(records_path_, std::ios::app);
    if (!records_) throw config::ConfigError(records_path_ + ": cannot write the episode records");
  }
  start_out_ = output<daf_msgs::EpisodeStart>("episode_start", "latched");
  pose_out_ = output<daf_msgs::Pose2D>("pose", "latched");
  audio_out_ = output<daf_msgs::BinauralAudio>("audio", "latched");
  rgbd_out_ = output<daf_msgs::RgbdFrame>("rgbd", "frames");
  check_frame_bound();
  status_out_ = output<daf_msgs::EpisodeStatus>("episode_status", "command");
  // The role is always there (a launch file's declared graph holds whatever the
  // params); the truth is published only when asked for (the oracle bound).
  truth_out_ = output<daf_msgs::SoundInference>("truth", "latched");
  action_in_ = input<daf_msgs::AgentAction>("action", "command");
  action_in_->on_invalid([this](const std::string& why) {
    ++invalid_actions_;
    report_error("ignored an invalid action: " + why);
  });
  worker_ = std::thread([this] { play_all(); });
}

void SimBridge::on_stop() {
  if (worker_.joinable()) worker_.join();
  action_in_.reset();
}

// Waits in slices of kWaitSlice so that SIGTERM or SIGINT ends any wait within it.
constexpr std::chrono::milliseconds kWaitSlice{100};

bool SimBridge::wait_until(const std::function<bool(std::chrono::milliseconds)>& ready, double timeout_s) const {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!shutdown_requested()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    if (ready(std::min(left, kWaitSlice))) return true;
  }
  return false;
}

void SimBridge::play_all() {
  if (!wait_until([this](auto slice) { return action_in_->wait_for_publishers(1, slice); }, wait_for_agent_s_) &&
      !shutdown_requested())
    spdlog::warn("{}: no agent joined within {} s; playing anyway", name(), wait_for_agent_s_);
  // Observers that joined with the stack (a recorder, a viewer) find every
  // writer before the first episode, so they get its messages live rather
  // than as late joiners (late-joiner delivery of latched samples is not
  // reliable in Fast DDS 2.9: eProsima/Fast-DDS#3822).
  if (start_delay_s_ > 0)
    wait_until(
        [](auto slice) {
          std::this_thread::sleep_for(slice);
          return false;
        },
        start_delay_s_);
  std::optional<std::pair<std::size_t, std::uint64_t>> last;  // the last episode recorded: index, id
  for (std::size_t i = recover_interrupted(); i < episodes_ && !shutdown_requested(); ++i) {
    if (!shard_.holds(i)) continue;  // another part's (dafctl eval-nav --shard)
    try {
      last = {i, play(i)};
    } catch (const std::exception& e) {
      report_error("episode " + std::to_string(i) + " could not be played: " + e.what());
    }
  }
  // Stopped mid-run: the note says so, and a next run goes on after the last episode recorded.
  if (shutdown_requested() && last) write_note(last->first, last->second, "stopped");
  if (!records_path_.empty() && !shutdown_requested()) std::filesystem::remove(records_path_ + ".playing");
  // Exiting drops what is unacknowledged: the last status, lost once on UDP,
  // would never be re-sent. A stop request leaves it half a second.
  const bool acknowledged = shutdown_requested()
                                ? status_out_->wait_for_acknowledgments(std::chrono::milliseconds(500))
                                : wait_until([this](auto slice) { return status_out_->wait_for_acknowledgments(slice); }, 5.0);
  if (!acknowledged) spdlog::warn("{}: the last episode status was not acknowledged by every agent in time", name());
  const auto m = sim::aggregate(scores_);
  spdlog::info("{}: {} episodes, SR {:.3f}, SPL {:.3f}, SNA {:.3f} (toolkit SPL {:.3f}, SNA {:.3f})", name(), m.episodes, m.sr,
               m.spl, m.sna, m.spl_toolkit, m.sna_toolkit);
  request_shutdown(0);
}

daf_msgs::MessageHeader SimBridge::header(const sim::Episode& ep, std::uint32_t seq, const char* frame) const {
  daf_msgs::MessageHeader h;
  h.stamp_ns(runtime::monotonic_ns());
  h.frame_id(frame);
  h.episode_id(ep.plan().episode_id);
  h.seq(seq);
  return h;
}

namespace {

// What identifies a records file: its size and the episode id of its last line.
nlohmann::json records_identity(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::uint64_t last_id = 0;
  try {
    if (!last.empty()) last_id = nlohmann::json::parse(last).value("episode_id", std::uint64_t{0});
  } catch (const nlohmann::json::exception&) {
  }
  return {{"records_bytes", ec ? 0 : size}, {"last_episode_id", last_id}};
}

}  // namespace

void SimBridge::write_note(std::size_t index, std::uint64_t episode_id, const char* state) {
  if (records_path_.empty()) return;
  records_.flush();
  auto note = records_identity(records_path_);
  note.update({{"state", state}, {"index", index}, {"episode_id", episode_id}, {"seed", seed_}, {"episodes", episodes_}, {"shard", shard_.str()}});
  io::write_file_atomically(records_path_ + ".playing", note.dump());
}

std::size_t SimBridge::recover_interrupted() {
  if (records_path_.empty()) return 0;
  const std::string note_path = records_path_ + ".playing";
  std::ifstream in(note_path);
  if (!in) return 0;
  nlohmann::json note;
  try {
    in >> note;
  } catch (const nlohmann::json::exception&) {
    report_error(note_path + " is unreadable: ignored; starting from episode 0");
    return 0;
  }
  const auto index = note.value("index", std::size_t{0});
  if (note.value("seed", seed_ + 1) != seed_ || note.value("episodes", std::size_t{0}) != episodes_ || index >= episodes_ ||
      note.value("shard", std::string("0/1")) != shard_.str()) {
    report_error(note_path + " belongs to another run (seed, episode count or shard differ): ignored; starting from episode 0");
    return 0;
  }
  // The note must describe the records file as it is now: a file deleted,
  // truncated or written by another run since makes the note worthless.
  const auto now = records_identity(records_path_);
  if (note.value("records_bytes", std::uintmax_t{0}) != now["records_bytes"].get<std::uintmax_t>() ||
      note.value("last_episode_id", std::uint64_t{0}) != now["last_episode_id"].get<std::uint64_t>()) {
    report_error(fmt::format("{} does not match {} (the note expects {} bytes ending with episode {}, the file has {} bytes "
                             "ending with episode {}): ignored; starting from episode 0",
                             note_path, records_path_, note.value("records_bytes", 0), note.value("last_episode_id", 0),
                             now["records_bytes"].get<std::uintmax_t>(), now["last_episode_id"].get<std::uint64_t>()));
    return 0;
  }
  if (note.value("state", std::string("playing")) == "stopped") {
    spdlog::info("{}: the last run was stopped after episode {}; going on with episode {}", name(), index, index + 1);
    return index + 1;
  }
  sim::Episode ep(*world_, episode_config_, seed_, index);
  ep.abort("interrupted: the simulator restarted mid-episode");
  publish_status(ep);
  scores_.push_back(ep.result().score);
  records_ << ep.record().dump() << "\n" << std::flush;
  report_error("episode " + std::to_string(index) + " was interrupted by a restart: recorded as failed; going on with episode " +
               std::to_string(index + 1));
  return index + 1;
}

std::uint64_t SimBridge::play(std::size_t index) {
  const auto t0 = std::chrono::steady_clock::now();
  runtime::release_free_memory();  // the last episode's sound and views, before this one's are made
  sim::Episode ep(*world_, episode_config_, seed_, index);
  write_note(index, ep.plan().episode_id, "playing");
  invalid_actions_ = 0;
  daf_msgs::EpisodeStart start;
  start.header(header(ep, static_cast<std::uint32_t>(index), "world"));
  start.scene_id(ep.scene().id);
  start.room_family(ep.plan().family);
  start.seed(seed_);
  start.max_steps(static_cast<std::uint32_t>(episode_config_.max_steps));
  start.max_found_claims(static_cast<std::uint16_t>(episode_config_.max_found_claims));
  if (!start_out_->publish(start)) report_error("could not publish the episode start");
  spdlog::info("{}: episode {} ({}) in {}: target {} at ({:.2f}, {:.2f}), start ({:.2f}, {:.2f}), shortest {:.2f} m / {} actions",
               name(), index, ep.plan().episode_id, ep.scene().id,
               world_->catalog.categories[static_cast<std::size_t>(ep.target().category)].name, ep.target().position.x(),
               ep.target().position.y(), ep.pose().x, ep.pose().y, ep.reference().shortest_path, ep.reference().least_actions);
  publish_step(ep);  // the pose first: the sound is heard there
  daf_msgs::BinauralAudio audio;
  audio.header(header(ep, 0, "agent_head"));
  audio.sample_rate(static_cast<std::uint32_t>(ep.sound().sample_rate));
  audio.channels(2);
  audio.samples(ep.sound().interleaved);
  audio.listener_valid(true);  // heard where the episode starts: no second topic needed to place it
  audio.listener_x(ep.pose().x);
  audio.listener_y(ep.pose().y);
  audio.listener_yaw(ep.pose().yaw);
  if (!audio_out_->publish(audio)) report_error("could not publish the episode's sound");
  if (publish_truth_) {
    daf_msgs::SoundInference t;
    t.header(header(ep, 0, "world"));
    t.method("truth");
    t.category_prob().fill(0.0f);
    t.category_prob()[static_cast<std::size_t>(ep.target().category)] = 1.0f;
    t.material_prob().fill(0.0f);
    t.material_prob()[static_cast<std::size_t>(std::max(0, sim::material_index(ep.trial().target.material)))] = 1.0f;
    const auto ego = ep.trial().egocentric();
    t.ego_x(ego.x());
    t.ego_y(ego.y());
    t.global_x(ep.target().position.x());
    t.global_y(ep.target().position.y());
    if (!truth_out_->publish(t)) report_error("could not publish the truth");
  }
  while (!ep.done() && !shutdown_requested()) {
    const auto action = wait_for_action(ep, ep.step() == 0 ? start_timeout_s_ : step_timeout_s_);
    if (!action) {
      if (shutdown_requested()) ep.abort("shutdown");
      else ep.abort(fmt::format("timeout: no action for step {} within {:g} s", ep.step(),
                                ep.step() == 0 ? start_timeout_s_ : step_timeout_s_));
      break;
    }
    ep.act(*action);
    if (!ep.done()) publish_step(ep);
  }
  if (!ep.done()) ep.abort("shutdown");
  for (int k = 0; k < invalid_actions_; ++k) ep.count_ignored("invalid");
  publish_status(ep);
  scores_.push_back(ep.result().score);
  if (records_) {
    auto rec = ep.record();
    // The episode's wall time, its setup (room, sound, first view) included: the stack's speed.
    rec["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    records_ << rec.dump() << "\n" << std::flush;
  }
  const auto& r = ep.result();
  spdlog::info("{}: episode {} {} ({}) after {} actions, {:.2f} m walked, SPL {:.3f}, SNA {:.3f}", name(), index,
               r.success ? "succeeded" : "failed", r.reason, r.actions, r.path_length, r.score.spl, r.score.sna);
  return ep.plan().episode_id;
}

std::optional<sim::Action> SimBridge::wait_for_action(sim::Episode& ep, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  const auto id = ep.plan().episode_id;
  const auto step = static_cast<std::uint32_t>(ep.step());
  auto next_repeat = std::chrono::steady_clock::now() + std::chrono::duration<double>(repeat_period_s_);
  while (!shutdown_requested()) {
    const auto now = std::chrono::steady_clock::now();
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now);
    if (left.count() <= 0) return std::nullopt;
    // An agent that joined late may never get the latched step (late-joiner
    // delivery is intermittent in Fast DDS 2.9, eProsima/Fast-DDS#3822: seen,
    // a restarted agent waiting 20 s for step 1): while nothing answers, the
    // step goes out again, the same messages, every repeat period.
    if (repeat_period_s_ > 0 && now >= next_repeat) {
      publish_step(ep);
      next_repeat = now + std::chrono::duration<double>(repeat_period_s_);
    }
    const auto msg = action_in_->take(std::min(left, kWaitSlice));
    if (!msg) continue;
    const auto got_id = msg->header().episode_id();
    const auto got_step = msg->step();
    std::string kind;
    if (got_id != id) kind = "stale_episode";
    else if (step > 0 && got_step == step - 1) kind = "duplicate";
    else if (got_step < step) kind = "stale_step";
    else if (got_step > step) kind = "future_step";
    static_assert(static_cast<int>(sim::Action::TorsoDown) == static_cast<int>(daf_msgs::TORSO_DOWN) &&
                      static_cast<int>(sim::Action::Found) == static_cast<int>(daf_msgs::FOUND),
                  "the simulator's actions are the contract's, by number");
    if (kind.empty()) return static_cast<sim::Action>(static_cast<int>(msg->action()));
    ep.count_ignored(kind);
    const auto what = fmt::format("ignored an action ({}): episode {} step {} while at episode {} step {}", kind, got_id, got_step, id, step);
    // A duplicate is a restarted agent re-sending its last action; anything
    // else is a confused or hostile publisher, an error of the stack.
    if (kind == "duplicate") spdlog::warn("{}: {}", name(), what);
    else report_error(what);
  }
  return std::nullopt;
}

// A frame larger than the node's data-sharing bound could never be sent:
// refuse the camera now, naming both sizes, not at the first step.
void SimBridge::check_frame_bound() {
  const auto bound = node().options().frame_bytes;
  if (bound == 0) return;
  const auto& cam = episode_config_.camera;
  const auto pixels = static_cast<std::size_t>(cam.width) * static_cast<std::size_t>(cam.height);
  daf_msgs::RgbdFrame f;
  f.header().frame_id("head_camera");
  f.rgb().resize(3 * pixels);
  f.depth().resize(pixels);
  if (publish_labels_) {
    f.category().resize(pixels);
    f.instance().resize(pixels);
  }
  const auto bytes = runtime::serialized_bytes(f);
  if (bytes > bound)
    throw config::ConfigError("camera " + std::to_string(cam.width) + " x " + std::to_string(cam.height) +
                              (publish_labels_ ? " with labels" : "") + " makes frames of " + std::to_string(bytes) +
                              " bytes, more than frame_bytes " + std::to_string(bound) +
                              " (DAF_FRAME_BYTES, the launch file's frame_bytes): raise it or use 0");
}

void SimBridge::publish_step(const sim::Episode& ep) {
  const auto seq = static_cast<std::uint32_t>(ep.step());
  daf_msgs::Pose2D pose;
  pose.header(header(ep, seq, "world"));
  pose.x(ep.pose().x);
  pose.y(ep.pose().y);
  pose.yaw(ep.pose().yaw);
  const auto& v = ep.view();
  daf_msgs::RgbdFrame f;
  f.header(header(ep, seq, "head_camera"));
  f.width(static_cast<std::uint32_t>(v.width));
  f.height(static_cast<std::uint32_t>(v.height));
  const auto& cam = episode_config_.camera;
  f.intrinsics().fx(cam.fx());
  f.intrinsics().fy(cam.fy());
  f.intrinsics().cx(cam.cx());
  f.intrinsics().cy(cam.cy());
  const auto cp = ep.camera();
  const auto q = cp.quaternion();
  f.camera_pose().x(cp.position.x());
  f.camera_pose().y(cp.position.y());
  f.camera_pose().z(cp.position.z());
  f.camera_pose().qw(q.w());
  f.camera_pose().qx(q.x());
  f.camera_pose().qy(q.y());
  f.camera_pose().qz(q.z());
  f.rgb(v.rgb);
  f.depth(v.depth);
  if (publish_labels_) {
    f.category(v.category);
    f.instance(v.instance);
  }
  // The frame first: the mapper's segmentation, the longest part of a step, starts on it.
  if (!rgbd_out_->publish(f) || !pose_out_->publish(pose)) report_error("could not publish step " + std::to_string(seq));
}

void SimBridge::publish_status(const sim::Episode& ep) {
  const auto& r = ep.result();
  daf_msgs::EpisodeStatus s;
  s.header(header(ep, static_cast<std::uint32_t>(r.actions), "world"));
  s.scene_id(ep.scene().id);
  s.room_family(ep.plan().family);
  s.seed(seed_);
  s.steps(static_cast<std::uint32_t>(r.actions));
  s.done(true);
  s.success(r.success);
  s.reason(r.reason);
  auto& m = s.metrics();
  m.spl(r.score.spl);
  m.sna(r.score.sna);
  m.spl_toolkit(r.score.spl_toolkit);
  m.sna_toolkit(r.score.sna_toolkit);
  m.path_length(r.path_length);
  m.shortest_path(r.shortest_path);
  m.actions(static_cast<std::uint32_t>(r.actions));
  m.min_actions(static_cast<std::uint32_t>(std::max(r.min_actions, 0)));
  m.collisions(static_cast<std::uint32_t>(r.collisions));
  m.found_claims(static_cast<std::uint16_t>(r.found_claims));
  m.final_distance(r.final_distance);
  if (!status_out_->publish(s)) report_error("could not publish the episode status");
}

}  // namespace daf::sim_bridge
