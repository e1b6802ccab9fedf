#include "daf/sim/vector_env.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace daf::sim {

std::uint64_t vector_env_seed(std::uint64_t seed, std::size_t k) { return seed * 1024 + k; }

void VectorEnvConfig::validate() const {
  if (envs < 1 || envs > kMaxVectorEnvs)
    throw std::invalid_argument("vector env: envs must be in 1.." + std::to_string(kMaxVectorEnvs) + ", got " + std::to_string(envs));
  if (threads < 1) throw std::invalid_argument("vector env: threads must be at least 1, got " + std::to_string(threads));
  const auto& cam = episode.camera;
  const bool supported = std::find(std::begin(kVectorEnvResolutions), std::end(kVectorEnvResolutions), cam.width) !=
                         std::end(kVectorEnvResolutions);
  if (cam.width != cam.height || !supported)
    throw std::invalid_argument("vector env: resolution " + std::to_string(cam.width) + " x " + std::to_string(cam.height) +
                                " not supported (square: 64, 128, 256 or 300)");
  if (max_audio_frames < 1) throw std::invalid_argument("vector env: max_audio_frames must be positive");
  episode.validate();
}

VectorEnv::VectorEnv(const EpisodeWorld& world, const VectorEnvConfig& config)
    : world_(&world), config_(config), pool_((config.validate(), config.threads)) {
  config_.episode.render_threads = 1;  // the environments share the pool, one each
  const std::size_t n = config_.envs, pixels = static_cast<std::size_t>(width()) * static_cast<std::size_t>(height());
  episodes_.resize(n);
  finals_.resize(n);
  buf_.rgb.assign(n * pixels * 3, 0);
  buf_.depth.assign(n * pixels, 0.0f);
  if (config_.labels) {
    buf_.category.assign(n * pixels, 0);
    buf_.instance.assign(n * pixels, 0);
  }
  buf_.pose.assign(n * 3, 0.0);
  buf_.camera_height.assign(n, 0.0f);
  buf_.audio.assign(n * config_.max_audio_frames * 2, 0.0f);
  buf_.audio_frames.assign(n, 0);
  buf_.reward.assign(n, 0.0f);
  for (auto* v : {&buf_.terminated, &buf_.truncated, &buf_.reset_mask, &buf_.collided, &buf_.torso_limit, &buf_.claim, &buf_.claim_succeeded})
    v->assign(n, 0);
  buf_.episode_step.assign(n, 0);
  buf_.index.assign(n, 0);
  buf_.episode_id.assign(n, 0);
}

void VectorEnv::reset(std::uint64_t seed) {
  seed_ = seed;
  pool_.run(config_.envs, [&](std::size_t k) {
    const auto s = vector_env_seed(seed, k);
    if (episodes_[k])
      episodes_[k]->reset(s, 0);
    else
      episodes_[k] = std::make_unique<Episode>(*world_, config_.episode, s, 0);
    buf_.index[k] = 0;
    buf_.reward[k] = 0;
    buf_.terminated[k] = buf_.truncated[k] = buf_.collided[k] = buf_.torso_limit[k] = buf_.claim[k] = buf_.claim_succeeded[k] = 0;
    buf_.reset_mask[k] = 1;
    start_episode(k);
    write_observation(k);
  });
}

void VectorEnv::step(const std::int64_t* actions, std::size_t count) {
  if (!episodes_.front()) throw std::logic_error("vector env: call reset() before step()");
  if (count != config_.envs)
    throw std::invalid_argument("vector env: " + std::to_string(count) + " actions for " + std::to_string(config_.envs) + " environments");
  for (std::size_t k = 0; k < count; ++k)
    if (actions[k] < 0 || actions[k] >= kNumActions)
      throw std::invalid_argument("vector env: action " + std::to_string(actions[k]) + " of environment " + std::to_string(k) +
                                  " is not one of 0..5 (move_forward, turn_left, turn_right, found, torso_up, torso_down)");
  // The environments that may end now first: an ending one also resets (20
  // ms against a 1 ms step), and taken last it would hold one thread while
  // the other waits at the step's end. A claim or the last action may end
  // an episode; the others cannot.
  order_.clear();
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t k = 0; k < count; ++k)
      if (may_end(k, actions[k]) == (pass == 0)) order_.push_back(k);
  pool_.run(count, [&](std::size_t i) { step_one(order_[i], actions[order_[i]]); });
}

bool VectorEnv::may_end(std::size_t k, std::int64_t action) const {
  return action == static_cast<std::int64_t>(Action::Found) || episodes_[k]->step() + 1 >= config_.episode.max_steps;
}

void VectorEnv::step_one(std::size_t k, std::int64_t action) {
  Episode& ep = *episodes_[k];
  const auto out = ep.act(static_cast<Action>(action));
  buf_.reward[k] = static_cast<float>(out.reward);
  buf_.terminated[k] = out.terminated;
  buf_.truncated[k] = out.truncated;
  buf_.collided[k] = out.collided;
  buf_.torso_limit[k] = out.torso_limit;
  buf_.claim[k] = out.claim;
  buf_.claim_succeeded[k] = out.claim_succeeded;
  buf_.reset_mask[k] = ep.done();
  if (ep.done()) {
    keep_final(k);
    ep.reset(vector_env_seed(seed_, k), static_cast<std::size_t>(++buf_.index[k]));
    start_episode(k);
  }
  write_observation(k);
}

void VectorEnv::start_episode(std::size_t k) {
  write_sound(k);
  if (config_.on_episode_start) config_.on_episode_start(k, *episodes_[k]);
}

void VectorEnv::keep_final(std::size_t k) {
  const Episode& ep = *episodes_[k];
  Final& f = finals_[k];
  f.result = ep.result();
  f.episode_id = ep.plan().episode_id;
  f.rgb = ep.view().rgb;
  f.depth = ep.view().depth;
  f.pose[0] = ep.pose().x;
  f.pose[1] = ep.pose().y;
  f.pose[2] = ep.pose().yaw;
  f.camera_height = static_cast<float>(ep.camera().position.z());
}

void VectorEnv::write_observation(std::size_t k) {
  const Episode& ep = *episodes_[k];
  const RgbdImage& v = ep.view();
  const std::size_t pixels = v.depth.size();
  std::copy(v.rgb.begin(), v.rgb.end(), buf_.rgb.begin() + static_cast<std::ptrdiff_t>(3 * k * pixels));
  std::copy(v.depth.begin(), v.depth.end(), buf_.depth.begin() + static_cast<std::ptrdiff_t>(k * pixels));
  if (config_.labels) {
    std::copy(v.category.begin(), v.category.end(), buf_.category.begin() + static_cast<std::ptrdiff_t>(k * pixels));
    std::copy(v.instance.begin(), v.instance.end(), buf_.instance.begin() + static_cast<std::ptrdiff_t>(k * pixels));
  }
  buf_.pose[3 * k] = ep.pose().x;
  buf_.pose[3 * k + 1] = ep.pose().y;
  buf_.pose[3 * k + 2] = ep.pose().yaw;
  buf_.camera_height[k] = static_cast<float>(ep.camera().position.z());
  buf_.episode_step[k] = ep.step();
  buf_.episode_id[k] = ep.plan().episode_id;
}

void VectorEnv::write_sound(std::size_t k) {
  const auto& s = episodes_[k]->sound().interleaved;
  const std::size_t frames = s.size() / 2, cap = config_.max_audio_frames;
  if (frames > cap)
    throw std::invalid_argument("vector env: episode " + std::to_string(episodes_[k]->plan().episode_id) + "'s sound has " +
                                std::to_string(frames) + " frames, more than max_audio_frames " + std::to_string(cap));
  auto* at = buf_.audio.data() + 2 * k * cap;
  std::copy(s.begin(), s.end(), at);
  std::fill(at + s.size(), at + 2 * cap, 0.0f);
  buf_.audio_frames[k] = static_cast<std::int32_t>(frames);
}

}  // namespace daf::sim
