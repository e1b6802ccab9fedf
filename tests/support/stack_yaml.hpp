#pragma once
// The launch file of the whole stack (simulator, both perception processes,
// vision mapper, full agent) that the multi-process tests run, with what
// each test varies.
#include <map>
#include <sstream>
#include <string>

namespace daf::test {

struct StackYaml {
  int episodes = 1;
  int seed = 1;
  int max_steps = 0;           // 0: the simulator's default
  std::string records;         // the simulator's episode records file
  std::string sim_params;      // more simulator params, ", key: value" each
  std::string per_component;   // added to every component, e.g. ", restart: on-failure"
  std::string agent_params;    // more agent params, ", key: value" each
  std::string header;          // top-level lines before components:
  std::map<std::string, std::string> hosts;  // component -> host
};

inline std::string stack_yaml(const StackYaml& s) {
  const auto host = [&](const std::string& name) {
    const auto it = s.hosts.find(name);
    return it == s.hosts.end() ? std::string() : ", host: " + it->second;
  };
  std::ostringstream y;
  y << s.header << "components:\n"
    << "  - {name: sim_bridge" << host("sim_bridge") << ", executable: daf_sim_bridge, config: " << DAF_SOURCE_DIR
    << "/config/sim/serve.yaml,\n"
    << "     params: {episodes: " << s.episodes << ", seed: " << s.seed
    << (s.max_steps > 0 ? ", max_steps: " + std::to_string(s.max_steps) : "") << ", records: " << s.records << ", labels: false"
    << s.sim_params << "},\n"
    << "     shutdown_on_exit: true" << s.per_component << "}\n"
    << "  - {name: sound_perception" << host("sound_perception") << ", executable: daf_sound_perception, params: {threads: 1}"
    << s.per_component << "}\n"
    << "  - {name: modular_predictor" << host("modular_predictor") << ", executable: daf_sound_perception,\n"
    << "     params: {model: " << DAF_SOURCE_DIR << "/models/modular_predictor, threads: 1},\n"
    << "     remap: {inference: modular_inference, loss_map: modular/loss_map}" << s.per_component << "}\n"
    << "  - {name: vision_mapper" << host("vision_mapper") << ", executable: daf_vision_mapper, params: {segmentation: model, threads: 1}"
    << s.per_component << "}\n"
    << "  - {name: agent" << host("agent")
    << ", executable: daf_agent, params: {position_source: daf, category_source: daf, use_loss_map: true" << s.agent_params << "}" << s.per_component << "}\n";
  return y.str();
}

}  // namespace daf::test
