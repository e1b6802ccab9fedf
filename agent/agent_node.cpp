#include "agent_node.hpp"

#include "daf/agent/from_messages.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

namespace daf::agent_node {

AgentNode::AgentNode(int argc, char** argv) : Component("agent", argc, argv) {}

void AgentNode::on_start() {
  allow_config_keys({"position_source", "category_source", "use_loss_map", "random", "planner", "ompl_time_limit", "top_k",
                     "min_target_match", "map_timeout", "sound_timeout", "seed", "radius", "belief_search", "detector", "sound_sigma",
                     "approach", "claim_threshold", "claim_distance", "claim_radius", "late_claim_actions", "go_threshold", "view_claim_threshold", "view_claim_distance", "view_claim_angle_deg", "view_independence", "floor_mass", "failed_claim_miss", "objects",
                     "fill_factor", "detection_by_size", "category_by_sound", "claim_evidence", "category_chance", "claim_records"});
  const auto& c = config();
  position_source_ = c.get_or<std::string>("position_source", position_source_);
  category_source_ = c.get_or<std::string>("category_source", category_source_);
  for (const auto& [key, v] : {std::pair{"position_source", position_source_}, std::pair{"category_source", category_source_}})
    if (v != "daf" && v != "modular" && v != "truth" && v != "none")
      throw config::ConfigError(c.where(key) + ": expected daf, modular, truth or none, got '" + v + "'");
  policy_config_.use_loss_map = c.get_or<bool>("use_loss_map", true);
  policy_config_.random = c.get_or<bool>("random", false);
  policy_config_.planner = c.get_or<std::string>("planner", "astar");
  policy_config_.ompl_time_limit_s = c.get_or<double>("ompl_time_limit", 0.05);
  policy_config_.top_k = c.get_or<int>("top_k", 3);
  policy_config_.min_target_match = c.get_or<double>("min_target_match", policy_config_.min_target_match);
  if (policy_config_.top_k < 1 || policy_config_.top_k > kNumCategories || !(policy_config_.min_target_match >= 0 && policy_config_.min_target_match <= 1))
    throw config::ConfigError(c.where() + ": top_k must be 1.." + std::to_string(kNumCategories) + " and min_target_match in [0, 1]");
  policy_config_.seed = c.get_or<std::uint64_t>("seed", 1);
  policy_config_.cost.radius = c.get_or<double>("radius", 0.2);
  configure_belief_search();
  if (const auto path = c.get_or<std::string>("claim_records", ""); !path.empty()) {
    claim_records_.open(path, std::ios::app);
    if (!claim_records_) throw config::ConfigError(c.where("claim_records") + ": cannot write " + path);
  }
  map_timeout_s_ = c.get_or<double>("map_timeout", map_timeout_s_);
  sound_timeout_s_ = c.get_or<double>("sound_timeout", sound_timeout_s_);
  try {
    policy_ = std::make_unique<agent::SearchPolicy>(policy_config_);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(c.where("planner") + ": " + e.what());
  }
  action_out_ = output<daf_msgs::AgentAction>("action", "command");
  belief_out_ = output<daf_msgs::LossMap>("belief", "latched");  // published by the belief search only
  subscribe();
  spdlog::info("{}: position from {}, categories from {}, loss map {}, planner {}, {}{}", name(), position_source_, category_source_,
               policy_config_.use_loss_map ? "on" : "off", policy_config_.planner,
               policy_config_.belief_search ? "belief search" : "the paper's rules", policy_config_.random ? ", random" : "");
}

// Every input feeds the step join; each new pose is a step (on_step).
void AgentNode::subscribe() {
  start_in_ = input<daf_msgs::EpisodeStart>("episode_start", "latched");
  start_in_->on_message([this](const daf_msgs::EpisodeStart& m) { join_.start(m); });
  pose_in_ = input<daf_msgs::Pose2D>("pose", "latched");
  pose_in_->on_message(join_.feeder(pose_));
  occupancy_in_ = input<daf_msgs::OccupancyGrid>("occupancy", "latched");
  occupancy_in_->on_message(join_.feeder(occupancy_));
  candidates_in_ = input<daf_msgs::ObjectCandidates>("candidates", "latched");
  candidates_in_->on_message(join_.feeder(candidates_));
  loss_in_ = input<daf_msgs::LossMap>("loss_map", "latched");
  loss_in_->on_message(join_.feeder(loss_map_));
  daf_in_ = input<daf_msgs::SoundInference>("inference", "latched");
  daf_in_->on_message(join_.feeder(*inference_.at("daf")));
  modular_in_ = input<daf_msgs::SoundInference>("modular_inference", "latched");
  modular_in_->on_message(join_.feeder(*inference_.at("modular")));
  truth_in_ = input<daf_msgs::SoundInference>("truth", "latched");
  truth_in_->on_message(join_.feeder(*inference_.at("truth")));
  join_.run<daf_msgs::Pose2D>(pose_, [this](runtime::StepJoin::Step& s, const daf_msgs::Pose2D& p) { on_step(s, p); });
}

// The belief search's settings and the detector model it needs, read from
// the segmenter's manifest (key `detector`, written by eval-seg --store-detector).
void AgentNode::configure_belief_search() {
  const auto& c = config();
  auto& p = policy_config_;
  p.belief_search = c.get_or<bool>("belief_search", false);
  p.sound_sigma = c.get_or<double>("sound_sigma", p.sound_sigma);
  p.claim_threshold = c.get_or<double>("claim_threshold", p.claim_threshold);
  p.approach = c.get_or<double>("approach", p.approach);
  if (!(p.approach >= 0.3 && p.approach <= 2.0))
    throw config::ConfigError(c.where("approach") + ": must be from 0.3 to 2 m, not " + fmt::format("{:g}", p.approach));
  p.claim_distance = c.get_or<double>("claim_distance", p.claim_distance);
  // Nearer than approach, a candidate faced from there could never be claimed;
  // beyond 2 m (the benchmark's success distance) no claim succeeds.
  if (!(p.claim_distance >= p.approach && p.claim_distance <= 2.0))
    throw config::ConfigError(c.where("claim_distance") + ": must be from " + fmt::format("{:g}", p.approach) + " to 2 m, not " +
                              fmt::format("{:g}", p.claim_distance));
  p.claim_radius = c.get_or<double>("claim_radius", p.claim_radius);
  if (!(p.claim_radius > 0)) throw config::ConfigError(c.where("claim_radius") + ": must be > 0 m");
  p.late_claim_actions = c.get_or<int>("late_claim_actions", p.late_claim_actions);
  if (p.late_claim_actions < 0) throw config::ConfigError(c.where("late_claim_actions") + ": must be 0 (off) or more actions");
  p.go_threshold = c.get_or<double>("go_threshold", p.go_threshold);
  p.view_claim_threshold = c.get_or<double>("view_claim_threshold", p.view_claim_threshold);
  p.view_claim_distance = c.get_or<double>("view_claim_distance", p.view_claim_distance);
  if (!(p.view_claim_distance >= 0 && p.view_claim_distance <= 2.0))
    throw config::ConfigError(c.where("view_claim_distance") + ": must be from 0 (the claim_distance) to 2 m, not " +
                              fmt::format("{:g}", p.view_claim_distance));
  const double view_angle_deg = c.get_or<double>("view_claim_angle_deg", p.view_claim_angle * 180 / M_PI);
  if (!(view_angle_deg >= 0 && view_angle_deg <= 45))
    throw config::ConfigError(c.where("view_claim_angle_deg") + ": must be from 0 (the found angle) to 45 degrees (the camera's half view), not " +
                              fmt::format("{:g}", view_angle_deg));
  p.view_claim_angle = view_angle_deg * M_PI / 180;
  p.fill_factor = c.get_or<double>("fill_factor", p.fill_factor);
  p.category_by_sound = c.get_or<bool>("category_by_sound", p.category_by_sound);
  const auto evidence = c.get_or<std::string>("claim_evidence", p.claim_by_both ? "both" : "either");
  if (evidence != "both" && evidence != "either")
    throw config::ConfigError(c.where("claim_evidence") + ": expected both or either, got '" + evidence + "'");
  p.claim_by_both = evidence == "both";
  p.category_chance = c.get_or<double>("category_chance", p.category_chance);
  if (!(p.category_chance > 0 && p.category_chance <= 1))
    throw config::ConfigError(c.where("category_chance") + ": must be in (0, 1], not " + fmt::format("{:g}", p.category_chance));
  p.belief.view_independence = c.get_or<double>("view_independence", p.belief.view_independence);
  p.belief.floor_mass = c.get_or<double>("floor_mass", p.belief.floor_mass);
  p.belief.failed_claim_miss = c.get_or<double>("failed_claim_miss", p.belief.failed_claim_miss);
  if (!(p.belief.failed_claim_miss > 0 && p.belief.failed_claim_miss <= 1))
    throw config::ConfigError(c.where("failed_claim_miss") + ": must be in (0, 1] (1: a failed claim says nothing), not " +
                              fmt::format("{:g}", p.belief.failed_claim_miss));
  const auto in_unit = [](double v) { return v >= 0 && v <= 1; };
  if (!(p.sound_sigma > 0) || !(p.fill_factor > 0) || !in_unit(p.claim_threshold) || !in_unit(p.go_threshold) ||
      !in_unit(p.view_claim_threshold) || !in_unit(p.belief.view_independence) || !(p.belief.floor_mass > 0 && p.belief.floor_mass <= 1))
    throw config::ConfigError(c.where() + ": sound_sigma and fill_factor must be > 0, claim_threshold, go_threshold, "
                               "view_claim_threshold and view_independence in [0, 1], floor_mass in (0, 1]");
  if (!p.belief_search) return;
  const auto path = c.get_or<std::string>("detector", std::string(DAF_MODELS_DIR) + "/seg/manifest.json");
  std::ifstream in(path);
  if (!in) throw config::ConfigError(c.where("detector") + ": cannot read " + path);
  try {
    const auto j = nlohmann::json::parse(in);
    if (!j.contains("detector")) throw config::ConfigError(path + ": no 'detector' (run dafctl eval-seg --store-detector)");
    const auto& d = j.at("detector");
    for (const auto& bin : d.at("by_range")) {
      p.detection.range_max_m.push_back(bin.at("range_max_m").get<double>());
      p.detection.p_detected.push_back(bin.at("p_detected").get<double>());
    }
    // By range and size: cells of fewer than 5 objects are not measured (the range's figure stands in).
    if (d.contains("cells") && d.contains("size_edges_px")) {
      p.detection.size_max_px = d.at("size_edges_px").get<std::vector<double>>();
      p.detection.p_cell.assign(p.detection.range_max_m.size() * p.detection.size_max_px.size(), -1.0);
      for (const auto& cell : d.at("cells")) {
        const auto& r = p.detection.range_max_m;
        const auto& z = p.detection.size_max_px;
        const auto ri = std::find(r.begin(), r.end(), cell.at("range_max_m").get<double>()) - r.begin();
        const auto zi = std::find(z.begin(), z.end(), cell.at("size_max_px").get<double>()) - z.begin();
        if (ri == static_cast<std::ptrdiff_t>(r.size()) || zi == static_cast<std::ptrdiff_t>(z.size()))
          throw config::ConfigError(path + ": a detector cell outside the range and size bins");
        if (cell.at("objects").get<int>() >= 5)
          p.detection.p_cell[static_cast<std::size_t>(ri) * z.size() + static_cast<std::size_t>(zi)] = cell.at("p_detected").get<double>();
      }
    }
    p.detection.check();
  } catch (const nlohmann::json::exception& e) {
    throw config::ConfigError(path + ": detector model: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(path + ": " + e.what());
  }
  // Off by default: on the validation rooms it found 14 of 30 objects against 16 by range alone (docs/agent.md).
  if (c.get_or<bool>("detection_by_size", false))
    load_category_sizes(c.get_or<std::string>("objects", std::string(DAF_SIM_CONFIG_DIR) + "/objects.yaml"));
}

// Each category's largest dimension, the middle of its catalogue range
// (the category order is the catalogue's, as in SoundInference).
void AgentNode::load_category_sizes(const std::string& path) {
  try {
    const auto cats = YAML::LoadFile(path)["categories"];
    if (!cats || cats.size() != static_cast<std::size_t>(kNumCategories))
      throw config::ConfigError(path + ": expected " + std::to_string(kNumCategories) + " categories");
    for (std::size_t k = 0; k < static_cast<std::size_t>(kNumCategories); ++k) {
      const auto size = cats[k]["size"].as<std::vector<double>>();
      if (size.size() != 2 || !(size[0] > 0 && size[1] >= size[0]))
        throw config::ConfigError(path + ": category " + std::to_string(k) + ": size must be [min, max] metres");
      policy_config_.category_size_m[k] = 0.5 * (size[0] + size[1]);
    }
  } catch (const YAML::Exception& e) {
    throw config::ConfigError(path + ": " + e.what());
  }
}

void AgentNode::on_stop() {
  start_in_.reset();
  pose_in_.reset();
  occupancy_in_.reset();
  candidates_in_.reset();
  loss_in_.reset();
  daf_in_.reset();
  modular_in_.reset();
  truth_in_.reset();
  join_.stop();
}

// The sound's inferences and, when the policy uses it, its loss map: the
// first decision waits for all of them, so it never depends on which
// arrived first (the loss map comes after the inference it is rendered from).
bool AgentNode::sound_ready(runtime::StepJoin::Step& s) const {
  if (policy_config_.random) return true;
  for (const auto& src : {position_source_, category_source_}) {
    if (src == "none") continue;
    if (!s.of(*inference_.at(src))) return false;
  }
  return !policy_config_.use_loss_map || s.of(loss_map_);
}

agent::SoundBelief AgentNode::belief(runtime::StepJoin::Step& s) const {
  agent::SoundBelief b;
  if (policy_config_.random) return b;
  const auto fresh = [&](const std::string& src) { return src == "none" ? nullptr : s.of(*inference_.at(src)); };
  if (const auto* m = fresh(position_source_)) b.position = Eigen::Vector2d(m->global_x(), m->global_y());
  if (const auto* m = fresh(category_source_))
    std::copy(m->category_prob().begin(), m->category_prob().end(), b.category_prob.begin());
  return b;
}

// This step's maps, and at the first step the sound; each waited for up to
// its timeout, and what did not come is reported.
void AgentNode::await_step_inputs(runtime::StepJoin::Step& s, std::uint32_t step) {
  const auto id = s.episode();
  const bool maps = s.wait(map_timeout_s_, [&] {
    const auto* o = s.of(occupancy_);
    const auto* c = s.of(candidates_);
    return o && c && o->header().seq() >= step && c->header().seq() >= step;
  });
  if (!maps) {
    // Which map is late, and how late, tells a slow mapper from one never matched.
    const auto seen = [](const auto* m) { return m ? "step " + std::to_string(m->header().seq()) : std::string("none"); };
    const auto late = s.locked([&] { return "latest occupancy: " + seen(s.of(occupancy_)) + ", candidates: " + seen(s.of(candidates_)); });
    report_error("episode " + std::to_string(id) + " step " + std::to_string(step) + ": no maps of this view within " +
                 std::to_string(map_timeout_s_) + " s (" + late + "); acting on older ones");
  }
  if (step == 0 && !s.wait(sound_timeout_s_, [&] { return sound_ready(s); }))
    report_error("episode " + std::to_string(id) + ": no sound inference within " + std::to_string(sound_timeout_s_) +
                 " s; searching without it");
}

void AgentNode::on_step(runtime::StepJoin::Step& s, const daf_msgs::Pose2D& pose) {
  const auto id = s.episode();
  const auto step = pose.header().seq();
  if (id == episode_ && static_cast<std::int64_t>(step) <= answered_) return;  // sent again: answered already
  if (id != episode_) {
    episode_ = id;
    answered_ = -1;
    const auto [claims, max_steps] = s.locked([&] {
      const auto* start = s.episode_start();
      return start ? std::pair{static_cast<int>(start->max_found_claims()), static_cast<int>(start->max_steps())} : std::pair{2, 0};
    });
    policy_->reset(claims, id, max_steps);
  }
  await_step_inputs(s, step);
  agent::Grid grid;
  std::vector<agent::CandidateObs> cands;
  agent::SoundBelief sound;
  const agent::LossField* loss = nullptr;
  s.locked([&] {
    if (const auto* map = s.of(occupancy_)) {
      grid = agent::grid_of(*map);
    } else {  // no map yet: an unknown 20 m square around the agent
      grid.width = grid.height = 200;
      grid.origin = {pose.x() - 10, pose.y() - 10};
      grid.cells.assign(200 * 200, agent::kUnknown);
    }
    if (const auto* seen = s.of(candidates_)) cands = agent::candidates_of(*seen);
    sound = belief(s);
    if (const auto* field = s.of(loss_map_)) {
      const auto& h = field->header();
      const std::tuple<std::uint64_t, std::uint32_t, std::int64_t> key{h.episode_id(), h.seq(), h.stamp_ns()};
      if (!loss_field_ || key != loss_key_) loss_field_ = agent::loss_field_of(*field), loss_key_ = key;
      loss = &*loss_field_;
    }
  });
  // The belief search starts from the sound's belief at its first decision: say so when there is none.
  if (policy_config_.belief_search && !policy_config_.random && !policy_->belief() && policy_config_.use_loss_map &&
      (!loss || loss->probability.empty()))
    report_error("episode " + std::to_string(id) + ": " + (loss ? "the loss map carries no belief" : "no loss map") +
                 "; the belief search starts from " + (sound.position ? "a Gaussian around the point estimate" : "a uniform belief"));
  const auto d = policy_->decide({pose.x(), pose.y(), pose.yaw()}, grid, cands, sound, loss);
  if (d.claim) record_claim(id, step, pose, *d.claim);
  answer(id, step, d.move);
  answered_ = step;
  publish_belief(id, step);
  spdlog::debug("{}: episode {} step {}: {} ({})", name(), id, step, static_cast<int>(d.move), d.reason);
}

// One JSON line per found claim (config claim_records): what the claim rested
// on, joined by eval-nav with the simulator's record of the same step.
void AgentNode::record_claim(std::uint64_t episode, std::uint32_t step, const daf_msgs::Pose2D& pose, const agent::ClaimEvidence& e) {
  if (!claim_records_.is_open()) return;
  const nlohmann::json line = {{"episode_id", episode}, {"step", step}, {"kind", e.kind},
                               {"position", {e.position.x(), e.position.y()}}, {"agent", {pose.x(), pose.y(), pose.yaw()}},
                               {"probability", e.probability}, {"category_probability", e.category}, {"mass", e.mass},
                               {"candidate_category", e.candidate_category}};
  claim_records_ << line.dump() << "\n" << std::flush;
}

void AgentNode::answer(std::uint64_t episode, std::uint32_t step, agent::Move move) {
  daf_msgs::AgentAction a;
  a.header().stamp_ns(runtime::monotonic_ns());
  a.header().frame_id("agent");
  a.header().episode_id(episode);
  a.header().seq(step);
  a.step(step);
  a.action(static_cast<daf_msgs::ActionType>(static_cast<int>(move)));
  // A restarted agent hears the latched step at once: an answer written
  // before the simulator's action reader matched would be lost (volatile).
  if (action_out_->matched() == 0 && !action_out_->wait_for_subscribers(1, std::chrono::seconds(5)))
    report_error("no simulator reads the actions (none matched within 5 s); sending the action for step " +
                 std::to_string(step) + " anyway");
  if (!action_out_->publish(a)) report_error("could not publish the action for step " + std::to_string(step));
}

// After the action: watchers (eval-nav's figures) see what the agent believed.
void AgentNode::publish_belief(std::uint64_t episode, std::uint32_t step) {
  const auto* b = policy_->belief();
  if (!belief_out_ || !b) return;
  daf_msgs::LossMap m;
  m.header().stamp_ns(runtime::monotonic_ns());
  m.header().frame_id("world");
  m.header().episode_id(episode);
  m.header().seq(step);
  const Eigen::Vector2d corner = b->centre(0, 0) - 0.5 * b->resolution() * Eigen::Vector2d::Ones();
  m.info().resolution(b->resolution());
  m.info().origin_x(corner.x());
  m.info().origin_y(corner.y());
  m.info().width(static_cast<std::uint32_t>(b->width()));
  m.info().height(static_cast<std::uint32_t>(b->height()));
  std::size_t top = 0;
  m.probability().reserve(b->posterior().size());
  m.values().reserve(b->posterior().size());
  for (std::size_t i = 0; i < b->posterior().size(); ++i) {
    const double p = b->posterior()[i];
    m.probability().push_back(static_cast<float>(p));
    m.values().push_back(static_cast<float>(-std::log(std::max(p, 1e-30))));
    if (p > b->posterior()[top]) top = i;
  }
  const auto peak = b->centre(static_cast<int>(top) % b->width(), static_cast<int>(top) / b->width());
  m.belief_x(peak.x());
  m.belief_y(peak.y());
  if (!belief_out_->publish(m)) report_error("could not publish the belief of step " + std::to_string(step));
}

}  // namespace daf::agent_node
