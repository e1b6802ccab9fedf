#pragma once
// Messages as JSON, for `dafctl topic echo`, logs and reports. Long arrays are
// summarised (size, first values, min, max) unless `full` is set.
#include <nlohmann/json.hpp>

#include "daf/runtime/messages.hpp"

namespace daf::runtime {

struct JsonOptions {
  bool full = false;         // every element of every array
  std::size_t head = 8;      // elements shown of a summarised array
};

nlohmann::json to_json(const daf_msgs::Pose2D& m, const JsonOptions& o = {});
nlohmann::json to_json(const daf_msgs::BinauralAudio& m, const JsonOptions& o = {});
nlohmann::json to_json(const daf_msgs::RgbdFrame& m, const JsonOptions& o = {});
nlohmann::json to_json(const daf_msgs::OccupancyGrid& m, const JsonOptions& o = {});
nlohmann::json to_json(const daf_msgs::SemanticGrid& m, const JsonOptions& o = {});
nlohmann::json to_json(const daf_msgs::ObjectCandidates& m, const JsonOptions& o = {});
nlohmann::json to_json(const daf_msgs::LossMap& m, const JsonOptions& o = {});
nlohmann::json to_json(const daf_msgs::SoundInference& m, const JsonOptions& o = {});
nlohmann::json to_json(const daf_msgs::AgentAction& m, const JsonOptions& o = {});
nlohmann::json to_json(const daf_msgs::EpisodeStart& m, const JsonOptions& o = {});
nlohmann::json to_json(const daf_msgs::EpisodeStatus& m, const JsonOptions& o = {});
nlohmann::json to_json(const daf_msgs::ComponentHealth& m, const JsonOptions& o = {});
nlohmann::json to_json(const daf_msgs::Blob& m, const JsonOptions& o = {});
nlohmann::json to_json(const daf_msgs::PlainBlob& m, const JsonOptions& o = {});

// JSON rendered as block YAML (what `topic echo` prints by default).
std::string to_yaml(const nlohmann::json& j);

const char* action_name(daf_msgs::ActionType a);
const char* health_state_name(daf_msgs::HealthState s);

}  // namespace daf::runtime
