#include "sound_perception.hpp"

#include <chrono>
#include <cmath>
#include <thread>

#include "daf/frames.hpp"
#include "daf/model/clip_check.hpp"
#include "daf/model/inference.hpp"
#include "daf/model/inversion.hpp"
#include "daf/model/sound_metrics.hpp"

namespace daf::perception {

SoundPerception::SoundPerception(const std::string& default_name, const std::string& method, int argc, char** argv)
    : Component(default_name, argc, argv), method_(method) {}

void SoundPerception::on_start() {
  allow_config_keys({"model", "threads", "pose_wait"});
  const auto dir = config().get_or<std::string>("model", std::string(DAF_MODELS_DIR) + "/daf");
  model::configure_torch(config().get_or<int>("threads", 1));
  pose_wait_s_ = config().get_or<double>("pose_wait", 2.0);
  try {
    model_ = std::make_unique<model::DafModel>(model::DafModel::load(dir));
    // The modular predictor has no generator: it answers with an inference
    // and no loss map (the baseline plans without one).
    if (model_->generator) {
      // The belief is published beside the loss map: a DAF without its calibration cannot serve.
      if (!model_->belief || !model_->belief->has(model::published_recipe(*model_)))
        throw model::ModelError(dir + "/manifest.json: no belief calibration with a '" + model::published_recipe(*model_) +
                                "' recipe (train the model again, or run dafctl calibrate)");
      renderer_ = std::make_unique<model::BeliefRenderer>(*model_);
    }
    if (!model_->generator && method_ != "daf")
      throw runtime::ConfigError(dir + ": gradient inversion needs a model with a generator");
  } catch (const model::ModelError& e) {
    throw runtime::ConfigError(e.what());  // no model: the process cannot serve
  }
  inference_out_ = output<daf_msgs::SoundInference>("inference", "latched");
  loss_map_out_ = output<daf_msgs::LossMap>("loss_map", "latched");
  // Latched inputs: a perception process that starts late, or restarts,
  // still gets the episode's sound and the pose it was heard at.
  pose_in_ = input<daf_msgs::Pose2D>("pose", "latched");
  pose_in_->on_message([this](const daf_msgs::Pose2D& p) { on_pose(p); });
  audio_in_ = input<daf_msgs::BinauralAudio>("audio", "latched");
  audio_in_->on_message([this](const daf_msgs::BinauralAudio& a) { on_audio(a); });
  start_in_ = input<daf_msgs::EpisodeStart>("episode_start", "latched");
  start_in_->on_message([this](const daf_msgs::EpisodeStart& s) { on_episode_start(s); });
  worker_ = std::thread([this] { work(); });
  spdlog::info("{}: {} from {} ({} kB weights)", name(), method_, dir,
               model_->manifest.at("weights").at("bytes").get<std::size_t>() / 1024);
}

void SoundPerception::on_stop() {
  start_in_.reset();
  audio_in_.reset();
  pose_in_.reset();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void SoundPerception::work() {
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || (audio_.get() && handled_ != audio_.version()); });
      if (stopping_) return;
    }
    handle_current_audio();
  }
}

void SoundPerception::on_pose(const daf_msgs::Pose2D& p) {
  std::string why;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    why = latest_pose_.offer(p);
    if (p.header().seq() == 0) start_pose_.offer(p);  // refused for the same reason, said once
  }
  if (!why.empty()) report_error("pose: " + why);
}

void SoundPerception::on_audio(const daf_msgs::BinauralAudio& a) {
  std::string why;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    why = audio_.offer(a);
  }
  if (!why.empty()) report_error("audio: " + why);
  wake_.notify_one();
}

void SoundPerception::on_episode_start(const daf_msgs::EpisodeStart& s) {
  std::vector<std::string> dropped;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto id = s.header().episode_id();
    if (auto refused = runtime::refuse_episode_start(audio_.episode(), id); !refused.empty()) {
      dropped.push_back(refused);
    } else {
      if (auto why = latest_pose_.start(id); !why.empty()) dropped.push_back("pose: " + why);
      start_pose_.start(id);
      if (auto why = audio_.start(id); !why.empty()) dropped.push_back("audio: " + why);
    }
  }
  for (const auto& d : dropped) report_error(d);
  wake_.notify_one();  // a held audio of this episode may have become current
}

void SoundPerception::handle_current_audio() {
  std::optional<daf_msgs::BinauralAudio> audio;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto& a = audio_.get();
    if (!a || handled_ == audio_.version()) return;
    handled_ = audio_.version();
    audio = a;
  }
  handle(*audio);
}

// The pose the sound was heard at. In an episode (id != 0) that is the
// episode's first pose (seq 0); failing it within pose_wait, the episode's
// latest one. Outside episodes, the latest pose.
std::optional<model::AgentPose> SoundPerception::pose_for_listening(std::uint64_t episode) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(pose_wait_s_);
  for (;;) {
    const bool late = std::chrono::steady_clock::now() >= deadline || shutdown_requested();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) return std::nullopt;
      // Another episode started: this sound is stale, its pose will not come.
      if (episode != 0 && audio_.episode() && *audio_.episode() != episode) return std::nullopt;
      const auto pose = [](const daf_msgs::Pose2D& p) { return model::AgentPose{p.x(), p.y(), p.yaw()}; };
      const auto& latest = latest_pose_.get();
      if (episode == 0 && latest) return pose(*latest);
      if (const auto* start = episode != 0 ? start_pose_.of(episode) : nullptr) return pose(*start);
      if (late) {
        if (episode != 0 && latest_pose_.of(episode)) {
          spdlog::warn("{}: episode {}: no step-0 pose, using the latest one", name(), episode);
          return pose(*latest);
        }
        return std::nullopt;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void SoundPerception::handle(const daf_msgs::BinauralAudio& msg) {
  const auto started = std::chrono::steady_clock::now();
  audio::Audio clip{static_cast<int>(msg.sample_rate()), static_cast<int>(msg.channels()), msg.samples()};
  try {
    model::check_clip(clip);
  } catch (const model::ClipError& e) {
    report_error("dropped audio seq " + std::to_string(msg.header().seq()) + ": " + e.what());
    return;
  }
  const auto pose = pose_for_listening(msg.header().episode_id());
  if (!pose) {
    if (shutdown_requested()) return;
    bool superseded = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      superseded = audio_.episode() && *audio_.episode() != msg.header().episode_id();
    }
    report_error(fmt::format("dropped audio seq {} of episode {}: {}", msg.header().seq(), msg.header().episode_id(),
                             superseded ? "another episode started before its pose came"
                                        : fmt::format("no agent pose within {:g} s", pose_wait_s_)));
    return;
  }
  const auto input = model::make_sound_input(clip, model_->config.input);
  model::Inference inf = model::infer(*model_, input);
  if (method_ == "gradient_inversion") {
    const auto r = model::invert_generator(*model_, input.psd);
    inf.estimate = r.estimate;
    inf.mu.assign(r.z.begin(), r.z.end());
    inf.logvar.assign(r.z.size(), -std::numeric_limits<float>::infinity());  // a point estimate: no spread
  }

  daf_msgs::MessageHeader header;
  header.stamp_ns(runtime::monotonic_ns());
  header.frame_id("world");
  header.episode_id(msg.header().episode_id());
  header.seq(seq_++);

  daf_msgs::SoundInference out;
  out.header(header);
  out.method(method_);
  const auto pc = model::softmax(inf.estimate.category.data(), model::kCategories);
  const auto pm = model::softmax(inf.estimate.material.data(), model::kMaterials);
  std::copy(pc.begin(), pc.end(), out.category_prob().begin());
  std::copy(pm.begin(), pm.end(), out.material_prob().begin());
  out.ego_x(inf.estimate.ego[0]);
  out.ego_y(inf.estimate.ego[1]);
  const auto world = ego_to_world({inf.estimate.ego[0], inf.estimate.ego[1]}, {pose->x, pose->y}, pose->yaw);
  out.global_x(world.x());
  out.global_y(world.y());
  out.latent_mean(inf.mu);
  std::vector<float> stdev;
  for (float lv : inf.logvar) stdev.push_back(std::exp(0.5f * lv));
  out.latent_std(stdev);

  // The belief is checked before anything is published: a sound yields both messages or neither.
  model::LossMap map;
  model::Belief belief;
  if (renderer_) {
    try {
      belief = renderer_->render(inf, input.psd, *pose, model::published_recipe(*model_), &map);
      model::check_belief(belief.probability, map.values.size());
    } catch (const model::ModelError& e) {
      report_error(fmt::format("dropped audio seq {}: its belief: {}", msg.header().seq(), e.what()));
      return;
    }
  }
  if (!inference_out_->publish(out)) report_error("could not publish the inference");
  if (!renderer_) {
    spdlog::info("{}: audio seq {} -> ({:.2f}, {:.2f}) in {:.1f} ms (no generator: no loss map)", name(), msg.header().seq(), world.x(),
                 world.y(), std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count());
    return;
  }
  daf_msgs::LossMap lm;
  lm.header(header);
  const auto origin = map.origin_world();
  lm.info().resolution(map.grid.resolution);
  lm.info().origin_x(origin[0]);
  lm.info().origin_y(origin[1]);
  lm.info().origin_yaw(pose->yaw);
  lm.info().width(static_cast<std::uint32_t>(map.grid.cells));
  lm.info().height(static_cast<std::uint32_t>(map.grid.cells));
  lm.values(map.values);
  for (const auto& m : map.minima) {
    daf_msgs::LossMinimum mm;
    mm.x(m.world[0]);
    mm.y(m.world[1]);
    mm.value(m.value);
    lm.minima().push_back(mm);
  }
  lm.probability(belief.probability);
  const auto point = ego_to_world({belief.point[0], belief.point[1]}, {pose->x, pose->y}, pose->yaw);
  lm.belief_x(point.x());
  lm.belief_y(point.y());
  if (!loss_map_out_->publish(lm)) report_error("could not publish the loss map");
  spdlog::info("{}: audio seq {} -> ({:.2f}, {:.2f}) in {:.1f} ms", name(), msg.header().seq(), world.x(), world.y(),
               std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count());
}

}  // namespace daf::perception
