#include "sound_perception.hpp"

#include <chrono>
#include <cmath>

#include "daf/frames.hpp"
#include "daf/model/clip_check.hpp"
#include "daf/model/inference.hpp"
#include "daf/model/inversion.hpp"
#include "daf/model/sound_metrics.hpp"
#include "daf/runtime/free_memory.hpp"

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
      throw config::ConfigError(dir + ": gradient inversion needs a model with a generator");
  } catch (const model::ModelError& e) {
    throw config::ConfigError(e.what());  // no model: the process cannot serve
  }
  inference_out_ = output<daf_msgs::SoundInference>("inference", "latched");
  loss_map_out_ = output<daf_msgs::LossMap>("loss_map", "latched");
  // Latched inputs: a perception process that starts late, or restarts,
  // still gets the episode's sound and the pose it was heard at.
  pose_in_ = input<daf_msgs::Pose2D>("pose", "latched");
  pose_in_->on_message([this](const daf_msgs::Pose2D& p) { on_pose(p); });
  audio_in_ = input<daf_msgs::BinauralAudio>("audio", "latched");
  audio_in_->on_message(join_.feeder(audio_));
  start_in_ = input<daf_msgs::EpisodeStart>("episode_start", "latched");
  start_in_->on_message([this](const daf_msgs::EpisodeStart& s) { join_.start(s); });
  join_.run<daf_msgs::BinauralAudio>(audio_, [this](runtime::StepJoin::Step& s, const daf_msgs::BinauralAudio& a) { handle(s, a); });
  spdlog::info("{}: {} from {} ({} kB weights)", name(), method_, dir,
               model_->manifest.at("weights").at("bytes").get<std::size_t>() / 1024);
}

void SoundPerception::on_stop() {
  start_in_.reset();
  audio_in_.reset();
  pose_in_.reset();
  join_.stop();
}

void SoundPerception::on_pose(const daf_msgs::Pose2D& p) {
  join_.offer(latest_pose_, p);
  if (p.header().seq() == 0) join_.offer(start_pose_, p);  // refused for the same reason, said once
}

// The pose the sound was heard at. In an episode (id != 0) that is the
// episode's first pose (seq 0); failing it within pose_wait, the episode's
// latest one. Outside episodes, the latest pose.
std::optional<model::AgentPose> SoundPerception::pose_for_listening(runtime::StepJoin::Step& s) {
  const auto episode = s.episode();
  const auto pose = [](const daf_msgs::Pose2D& p) { return model::AgentPose{p.x(), p.y(), p.yaw()}; };
  std::optional<model::AgentPose> found;
  const bool done = s.wait(pose_wait_s_, [&] {
    // Another episode started: this sound is stale, its pose will not come.
    if (episode != 0 && s.superseded()) return true;
    if (episode == 0 && s.latest(latest_pose_)) found = pose(*s.latest(latest_pose_));
    if (const auto* start = episode != 0 ? s.of(start_pose_) : nullptr) found = pose(*start);
    return found.has_value();
  });
  if (done) return found;
  return s.locked([&]() -> std::optional<model::AgentPose> {
    if (s.ended() || episode == 0 || s.superseded() || !s.of(latest_pose_)) return std::nullopt;
    spdlog::warn("{}: episode {}: no step-0 pose, using the latest one", name(), episode);
    return pose(*s.of(latest_pose_));
  });
}

void SoundPerception::handle(runtime::StepJoin::Step& s, const daf_msgs::BinauralAudio& msg) {
  // Once a sound, after everything below is freed (declared first, destroyed last).
  struct ReleaseAtEnd {
    ~ReleaseAtEnd() { runtime::release_free_memory(); }
  } release_at_end;
  const auto started = std::chrono::steady_clock::now();
  audio::Audio clip{static_cast<int>(msg.sample_rate()), static_cast<int>(msg.channels()), msg.samples()};
  try {
    model::check_clip(clip);
  } catch (const model::ClipError& e) {
    report_error("dropped audio seq " + std::to_string(msg.header().seq()) + ": " + e.what());
    return;
  }
  // Where it was heard: the pose the sound carries, else (a simulator that
  // does not fill it) the pose of its step, joined from the pose topic.
  const auto pose = msg.listener_valid()
                        ? std::optional<model::AgentPose>(model::AgentPose{msg.listener_x(), msg.listener_y(), msg.listener_yaw()})
                        : pose_for_listening(s);
  if (!pose) {
    if (shutdown_requested()) return;
    const bool superseded = s.locked([&] { return s.superseded(); });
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
  const auto pc = model::softmax(inf.estimate.category.data(), daf::kNumCategories);
  const auto pm = model::softmax(inf.estimate.material.data(), daf::kNumMaterials);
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
