#include "topic_graph.hpp"

#include <algorithm>
#include <sstream>

#include "daf/runtime/dds_names.hpp"
#include "daf/config/joined.hpp"

namespace daf::launch {
namespace {

// The topic a role names: its remap, else the role, resolved as the
// process's Node will (an empty remap fails in the process).
std::string topic_of(const ComponentSpec& c, const std::string& role, const std::string& prefix) {
  std::string topic = role;
  for (const auto& [r, t] : c.remap)
    if (r == role) topic = t;
  return runtime::resolved_topic(topic, prefix);
}

std::string joined(const std::set<std::string>& s, const char* none) { return s.empty() ? none : config::joined(s); }

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

}  // namespace

TopicGraph topic_graph(const LaunchSpec& spec) {
  TopicGraph g;
  for (const auto& c : spec.components) {
    if (!c.inputs && !c.outputs) {
      g.undeclared.insert(c.name);
      continue;
    }
    for (const auto& r : c.outputs.value_or(std::vector<std::string>{}))
      g.topics[topic_of(c, r, spec.topic_prefix)].writers.insert(c.name);
    for (const auto& r : c.inputs.value_or(std::vector<std::string>{}))
      g.topics[topic_of(c, r, spec.topic_prefix)].readers.insert(c.name);
  }
  return g;
}

std::string graph_text(const TopicGraph& g, const LaunchSpec& spec) {
  std::size_t width = 5;
  for (const auto& [topic, ends] : g.topics) width = std::max(width, topic.size());
  std::ostringstream out;
  out << "topics of " << spec.file << (spec.topic_prefix.empty() ? "" : " (prefix " + spec.topic_prefix + ")") << "\n";
  const auto row = [&](const std::string& a, const std::string& b, const std::string& c) {
    out << a << std::string(width + 2 - a.size(), ' ') << b << std::string(b.size() < 28 ? 28 - b.size() : 1, ' ') << c << "\n";
  };
  row("topic", "written by", "read by");
  for (const auto& [topic, ends] : g.topics)
    row(topic, joined(ends.writers, "(nobody)"), joined(ends.readers, "(nobody)"));
  if (!g.undeclared.empty())
    out << "not drawn (no inputs: or outputs: in the file): " << joined(g.undeclared, "") << "\n";
  return out.str();
}

std::string graph_dot(const TopicGraph& g, const LaunchSpec& spec) {
  std::ostringstream out;
  out << "digraph " << quoted(spec.file) << " {\n  rankdir=LR;\n  node [shape=box, style=rounded];\n";
  std::set<std::string> components;
  for (const auto& [topic, ends] : g.topics) {
    components.insert(ends.writers.begin(), ends.writers.end());
    components.insert(ends.readers.begin(), ends.readers.end());
  }
  for (const auto& c : components) out << "  " << quoted(c) << ";\n";
  out << "  node [shape=ellipse, style=solid, fontsize=10];\n";
  for (const auto& [topic, ends] : g.topics) {
    out << "  " << quoted("topic:" + topic) << " [label=" << quoted(topic) << "];\n";
    for (const auto& w : ends.writers) out << "  " << quoted(w) << " -> " << quoted("topic:" + topic) << ";\n";
    for (const auto& r : ends.readers) out << "  " << quoted("topic:" + topic) << " -> " << quoted(r) << ";\n";
  }
  out << "}\n";
  return out.str();
}

}  // namespace daf::launch
