#include "daf/runtime/message_json.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>

namespace daf::runtime {
namespace {

using nlohmann::json;

template <class Seq>
json array(const Seq& values, const JsonOptions& o) {
  if (o.full || values.size() <= o.head) return json(std::vector<typename Seq::value_type>(values.begin(), values.end()));
  json head = json::array();
  for (std::size_t i = 0; i < o.head; ++i) head.push_back(values[i]);
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  return {{"size", values.size()}, {"head", head}, {"min", *lo}, {"max", *hi}};
}

json header(const daf_msgs::MessageHeader& h) {
  return {{"stamp_ns", h.stamp_ns()}, {"frame_id", h.frame_id()}, {"episode_id", h.episode_id()}, {"seq", h.seq()}};
}

json grid(const daf_msgs::GridInfo& g) {
  return {{"resolution", g.resolution()}, {"origin_x", g.origin_x()}, {"origin_y", g.origin_y()},
          {"origin_yaw", g.origin_yaw()}, {"width", g.width()}, {"height", g.height()}};
}

void emit(YAML::Emitter& out, const json& j) {
  if (j.is_object()) {
    out << YAML::BeginMap;
    for (auto it = j.begin(); it != j.end(); ++it) {
      out << YAML::Key << it.key() << YAML::Value;
      emit(out, it.value());
    }
    out << YAML::EndMap;
  } else if (j.is_array()) {
    const bool flat = std::all_of(j.begin(), j.end(), [](const json& e) { return e.is_primitive(); });
    if (flat) out << YAML::Flow;
    out << YAML::BeginSeq;
    for (const auto& e : j) emit(out, e);
    out << YAML::EndSeq;
  } else if (j.is_string()) {
    out << j.get<std::string>();
  } else {
    out << j.dump();
  }
}

}  // namespace

const char* action_name(daf_msgs::ActionType a) {
  switch (a) {
    case daf_msgs::MOVE_FORWARD: return "move_forward";
    case daf_msgs::TURN_LEFT: return "turn_left";
    case daf_msgs::TURN_RIGHT: return "turn_right";
    case daf_msgs::FOUND: return "found";
    case daf_msgs::TORSO_UP: return "torso_up";
    case daf_msgs::TORSO_DOWN: return "torso_down";
  }
  return "unknown";
}

const char* health_state_name(daf_msgs::HealthState s) {
  switch (s) {
    case daf_msgs::STARTING: return "starting";
    case daf_msgs::OK: return "ok";
    case daf_msgs::DEGRADED: return "degraded";
    case daf_msgs::ERROR: return "error";
    case daf_msgs::STOPPING: return "stopping";
  }
  return "unknown";
}

json to_json(const daf_msgs::Pose2D& m, const JsonOptions&) {
  return {{"header", header(m.header())}, {"x", m.x()}, {"y", m.y()}, {"yaw", m.yaw()}};
}

json to_json(const daf_msgs::BinauralAudio& m, const JsonOptions& o) {
  json j = {{"header", header(m.header())}, {"sample_rate", m.sample_rate()}, {"channels", m.channels()},
            {"samples", array(m.samples(), o)}, {"listener_valid", m.listener_valid()}};
  if (m.listener_valid()) j["listener"] = {{"x", m.listener_x()}, {"y", m.listener_y()}, {"yaw", m.listener_yaw()}};
  return j;
}

json to_json(const daf_msgs::RgbdFrame& m, const JsonOptions& o) {
  const auto& k = m.intrinsics();
  const auto& p = m.camera_pose();
  return {{"header", header(m.header())}, {"width", m.width()}, {"height", m.height()},
          {"intrinsics", {{"fx", k.fx()}, {"fy", k.fy()}, {"cx", k.cx()}, {"cy", k.cy()}}},
          {"camera_pose", {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}, {"qw", p.qw()}, {"qx", p.qx()}, {"qy", p.qy()}, {"qz", p.qz()}}},
          {"rgb", array(m.rgb(), o)}, {"depth", array(m.depth(), o)}, {"category", array(m.category(), o)},
          {"instance", array(m.instance(), o)}};
}

json to_json(const daf_msgs::OccupancyGrid& m, const JsonOptions& o) {
  return {{"header", header(m.header())}, {"info", grid(m.info())}, {"cells", array(m.cells(), o)},
          {"confidence", array(m.confidence(), o)}};
}

json to_json(const daf_msgs::SemanticGrid& m, const JsonOptions& o) {
  return {{"header", header(m.header())}, {"info", grid(m.info())}, {"num_categories", m.num_categories()},
          {"category", array(m.category(), o)}, {"confidence", array(m.confidence(), o)}};
}

json to_json(const daf_msgs::ObjectCandidates& m, const JsonOptions&) {
  json list = json::array();
  for (const auto& c : m.candidates())
    list.push_back({{"x", c.x()}, {"y", c.y()}, {"category", c.category()},
                    {"category_prob", array(c.category_prob(), JsonOptions{true})}, {"score", c.score()}, {"cells", c.cells()}});
  return {{"header", header(m.header())}, {"candidates", list}};
}

json to_json(const daf_msgs::LossMap& m, const JsonOptions& o) {
  json minima = json::array();
  for (const auto& mn : m.minima()) minima.push_back({{"x", mn.x()}, {"y", mn.y()}, {"value", mn.value()}});
  return {{"header", header(m.header())}, {"info", grid(m.info())}, {"values", array(m.values(), o)}, {"minima", minima},
          {"probability", array(m.probability(), o)}, {"belief", {m.belief_x(), m.belief_y()}}};
}

json to_json(const daf_msgs::SoundInference& m, const JsonOptions& o) {
  const JsonOptions all{true, o.head};
  return {{"header", header(m.header())}, {"method", m.method()},
          {"category_prob", array(m.category_prob(), all)}, {"material_prob", array(m.material_prob(), all)},
          {"ego", {m.ego_x(), m.ego_y()}}, {"global", {m.global_x(), m.global_y()}},
          {"latent_mean", array(m.latent_mean(), all)}, {"latent_std", array(m.latent_std(), all)}};
}

json to_json(const daf_msgs::AgentAction& m, const JsonOptions&) {
  return {{"header", header(m.header())}, {"action", action_name(m.action())}, {"step", m.step()}};
}

json to_json(const daf_msgs::EpisodeStart& m, const JsonOptions&) {
  return {{"header", header(m.header())}, {"scene_id", m.scene_id()}, {"room_family", m.room_family()},
          {"seed", m.seed()}, {"max_steps", m.max_steps()}, {"max_found_claims", m.max_found_claims()}};
}

json to_json(const daf_msgs::EpisodeStatus& m, const JsonOptions&) {
  const auto& k = m.metrics();
  return {{"header", header(m.header())}, {"scene_id", m.scene_id()}, {"room_family", m.room_family()},
          {"seed", m.seed()}, {"steps", m.steps()}, {"done", m.done()}, {"success", m.success()},
          {"reason", m.reason()},
          {"metrics", {{"spl", k.spl()}, {"sna", k.sna()}, {"spl_toolkit", k.spl_toolkit()},
                       {"sna_toolkit", k.sna_toolkit()}, {"path_length", k.path_length()},
                       {"shortest_path", k.shortest_path()}, {"actions", k.actions()},
                       {"min_actions", k.min_actions()}, {"collisions", k.collisions()},
                       {"found_claims", k.found_claims()}, {"final_distance", k.final_distance()}}}};
}

json to_json(const daf_msgs::ComponentHealth& m, const JsonOptions&) {
  return {{"header", header(m.header())}, {"name", m.name()}, {"state", health_state_name(m.state())},
          {"last_error", m.last_error()}, {"errors", m.errors()}, {"dropped_messages", m.dropped_messages()},
          {"pid", m.pid()}};
}

json to_json(const daf_msgs::Blob& m, const JsonOptions& o) {
  return {{"header", header(m.header())}, {"data", array(m.data(), o)}};
}

json to_json(const daf_msgs::PlainBlob& m, const JsonOptions&) {
  return {{"stamp_ns", m.stamp_ns()}, {"seq", m.seq()}, {"size", m.size()}};
}

std::string to_yaml(const json& j) {
  YAML::Emitter out;
  emit(out, j);
  return out.c_str();
}

}  // namespace daf::runtime
