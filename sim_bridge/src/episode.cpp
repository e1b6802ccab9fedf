#include "daf/sim/episode.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "daf/config/config.hpp"

namespace daf::sim {

EpisodeWorld EpisodeWorld::load(const std::string& dir, const std::vector<std::string>& families) {
  EpisodeWorld w;
  if (families.empty()) throw config::ConfigError("episodes: no room families given");
  for (const auto& f : families) w.families.push_back(RoomFamily::load(dir + "/" + f + ".yaml"));
  w.catalog = ObjectCatalog::load(dir + "/objects.yaml");
  w.hrtf = std::make_unique<Hrtf>();
  return w;
}

const RoomFamily& EpisodeWorld::family(const std::string& name) const {
  for (const auto& f : families)
    if (f.name == name) return f;
  throw config::ConfigError("episodes: unknown room family '" + name + "'");
}

std::uint64_t episode_id_of(std::uint64_t seed, std::size_t index) { return seed * 100000 + index + 1; }

EpisodePlan plan_episode(const EpisodeConfig& c, const EpisodeWorld& w, std::uint64_t seed, std::size_t index) {
  std::mt19937_64 rng(stable_seed("episode:" + std::to_string(seed), index));
  EpisodePlan p;
  p.episode_id = episode_id_of(seed, index);
  p.family = c.families[std::uniform_int_distribution<std::size_t>(0, c.families.size() - 1)(rng)];
  const auto rooms = w.family(p.family).split_instances(c.split);
  p.room = rooms[std::uniform_int_distribution<std::size_t>(0, rooms.size() - 1)(rng)];
  p.trial_seed = rng();
  return p;
}

std::vector<RenderObject> trial_objects(const Trial& trial) {
  std::mt19937_64 rng(trial.seed ^ 0x5EE1F00Dull);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
  auto make = [&](const ObjectInstance& o, const Eigen::Vector2d& at, std::uint16_t instance) {
    RenderObject r;
    r.category = o.category;
    r.instance = instance;
    r.shape = o.shape;
    r.extent = o.extent;
    r.position = at;
    r.yaw = yaw(rng);
    r.look = object_look(o.material, rng);
    return r;
  };
  std::vector<RenderObject> out{make(trial.target, trial.rest(), kInstanceTarget)};
  for (std::size_t i = 0; i < trial.distractors.size(); ++i)
    out.push_back(make(trial.distractors[i].object, trial.distractors[i].position, static_cast<std::uint16_t>(kInstanceTarget + 1 + i)));
  return out;
}

void EpisodeConfig::validate() const {
  camera.validate();
  body.torso.validate();
  if (camera.mount_height < body.torso.min_height || camera.mount_height > body.torso.max_height)
    throw std::invalid_argument("the camera's mount_height " + std::to_string(camera.mount_height) + " m is outside the torso's range [" +
                                std::to_string(body.torso.min_height) + ", " + std::to_string(body.torso.max_height) + "] m");
  auto positive = [](const char* name, auto v) {
    if (!(v > 0)) throw std::invalid_argument(std::string(name) + " must be positive, got " + std::to_string(v));
  };
  positive("max_steps", max_steps);
  positive("max_found_claims", max_found_claims);
  positive("min_target_pixels", success.min_pixels);
  positive("success_distance", success.distance);
  positive("render_threads", render_threads);
  reward.validate();
}

Episode::Episode(const EpisodeWorld& world, const EpisodeConfig& config, std::uint64_t seed, std::size_t index)
    : config_(config), world_(&world) {
  config_.validate();
  if (config_.render_threads > 1) render_pool_ = std::make_shared<WorkerPool>(config_.render_threads);
  reset(seed, index);
}

void Episode::reset(std::uint64_t seed, std::size_t index) {
  plan_ = plan_episode(config_, *world_, seed, index);
  scene_ = make_scene(world_->family(plan_.family), plan_.room);
  const auto look = scene_look(scene_);
  // A trial whose target cannot be reached and seen within the action budget
  // is redrawn: such an episode would only measure the simulator.
  for (int attempt = 0;; ++attempt) {
    trial_ = sample_trial(scene_, world_->catalog, plan_.trial_seed + static_cast<std::uint64_t>(attempt), config_.trial);
    objects_ = trial_objects(trial_);
    renderer_ = std::make_unique<RgbdRenderer>(scene_, objects_, look);
    oracle_ = std::make_unique<SuccessOracle>(*renderer_, config_.camera, objects_.front(), config_.success);
    reference_ = optimal_reference(scene_, config_.body, *oracle_, trial_.agent, config_.max_steps);
    if (reference_.least_actions > 0 && std::isfinite(reference_.shortest_path)) break;
    if (attempt == 19) throw AcousticsError(scene_.id + ": no solvable trial in 20 draws");
  }
  sound_ = render_trial_sound(trial_, scene_, world_->catalog, *world_->hrtf, config_.trial);
  pose_ = trial_.agent;
  camera_height_ = config_.camera.mount_height;
  result_ = EpisodeResult{};
  walked_ = 0;
  first_possible_step_ = -1;
  first_possible_path_ = 0;
  actions_.clear();
  path_.assign(1, pose_);
  heights_.assign(1, camera_height_);
  close_view_pixels_.assign(objects_.size(), 0);
  claims_ = nlohmann::json::array();
  ignored_.clear();
  result_.shortest_path = reference_.shortest_path;
  result_.min_actions = reference_.least_actions;
  observe();
}

void Episode::observe() {
  renderer_->render(config_.camera, camera(), view_, render_pool_.get());
  result_.final_distance = target_distance(pose_, target());
  // Every object's pixels in one pass over the labels (instances 1..n).
  pixels_.assign(objects_.size() + 1, 0);
  for (const std::uint16_t id : view_.instance)
    if (id - 1u < objects_.size()) ++pixels_[id];
  for (std::size_t i = 0; i < objects_.size(); ++i)
    if (target_distance(pose_, objects_[i]) <= kCloseViewRange)
      close_view_pixels_[i] = std::max(close_view_pixels_[i], pixels_[objects_[i].instance]);
  if (first_possible_step_ < 0 && claim_succeeds(config_.success, pose_, target(), pixels_[kInstanceTarget])) {
    first_possible_step_ = result_.actions;
    first_possible_path_ = walked_;
  }
}

Episode::StepOutcome Episode::act(Action action) {
  if (result_.done) throw std::logic_error("episode " + std::to_string(plan_.episode_id) + " is over");
  StepOutcome out;
  const AgentPose before = pose_;
  ++result_.actions;
  actions_.push_back(action_name(action));
  if (action == Action::Found) {
    out.claim = true;
    ++result_.found_claims;
    out.claim_succeeded = claim_succeeds(config_.success, pose_, target(), pixels_[kInstanceTarget]);
    claims_.push_back({{"step", result_.actions - 1},
                       {"success", out.claim_succeeded},
                       {"distance", target_distance(pose_, target())},
                       {"target_pixels", pixels_[kInstanceTarget]}});
    if (out.claim_succeeded)
      finish(true, "found");
    else if (result_.found_claims >= config_.max_found_claims)
      finish(false, "claims_exhausted");
  } else if (action == Action::TorsoUp || action == Action::TorsoDown) {
    const auto height = torso_height_after(config_.body.torso, camera_height_, action);
    out.torso_limit = !height;
    result_.torso_limits += out.torso_limit;
    if (height) {
      ++result_.height_adjustments;
      camera_height_ = *height;
      observe();
    }
    path_.push_back(pose_);
    heights_.push_back(camera_height_);
  } else {
    const auto m = apply_action(scene_, config_.body, pose_, action);
    out.collided = m.collided;
    result_.collisions += m.collided;
    walked_ += m.travelled;
    pose_ = m.pose;
    path_.push_back(pose_);
    heights_.push_back(camera_height_);
    observe();
  }
  out.terminated = result_.done;
  if (!result_.done && result_.actions >= config_.max_steps) {
    finish(false, "max_steps");
    out.truncated = true;
  }
  out.reward = find_fallen_reward(config_.reward, before, pose_, target(), out.claim_succeeded);
  return out;
}

void Episode::abort(const std::string& reason) {
  if (!result_.done) finish(false, reason);
}

void Episode::finish(bool success, const std::string& reason) {
  result_.done = true;
  result_.success = success;
  result_.reason = reason;
  result_.path_length = walked_;
  auto& s = result_.score;
  s.success = success;
  s.spl = spl_term(success, reference_.shortest_path, walked_);
  s.sna = sna_term(success, reference_.least_actions, result_.actions);
  if (first_possible_step_ >= 0) {
    s.spl_toolkit = spl_term(success, first_possible_path_, walked_);
    s.sna_toolkit = sna_term(success, first_possible_step_ + 1, result_.actions);
  }
}

nlohmann::json Episode::record() const {
  nlohmann::json path = nlohmann::json::array();
  for (const auto& p : path_) path.push_back({p.x, p.y, p.yaw});
  const auto& t = target();
  const auto& r = result_;
  nlohmann::json objects = nlohmann::json::array();  // the target first, then the distractors
  for (std::size_t i = 0; i < objects_.size(); ++i)
    objects.push_back({{"category", objects_[i].category},
                       {"position", {objects_[i].position.x(), objects_[i].position.y()}},
                       {"close_view_pixels", close_view_pixels_[i]}});
  return {{"episode_id", plan_.episode_id},
          {"scene", scene_.id},
          {"family", plan_.family},
          {"room", plan_.room},
          {"trial_seed", trial_.seed},
          {"target", {{"category", t.category},
                      {"name", world_->catalog.categories[static_cast<std::size_t>(t.category)].name},
                      {"material", trial_.target.material},
                      {"position", {t.position.x(), t.position.y()}}}},
          {"start", {trial_.agent.x, trial_.agent.y, trial_.agent.yaw}},
          {"objects", objects},
          {"close_view_range", kCloseViewRange},
          {"actions", actions_},
          {"path", path},
          {"camera_heights", heights_},
          {"found_claims", claims_},
          {"ignored_actions", ignored_},
          {"outcome", {{"done", r.done},
                       {"success", r.success},
                       {"reason", r.reason},
                       {"spl", r.score.spl},
                       {"sna", r.score.sna},
                       {"spl_toolkit", r.score.spl_toolkit},
                       {"sna_toolkit", r.score.sna_toolkit},
                       {"path_length", r.path_length},
                       {"shortest_path", r.shortest_path},
                       {"actions", r.actions},
                       {"min_actions", r.min_actions},
                       {"collisions", r.collisions},
                       {"height_adjustments", r.height_adjustments},
                       {"torso_limits", r.torso_limits},
                       {"final_distance", r.final_distance}}}};
}

}  // namespace daf::sim
