#pragma once
// The topic graph of a launch file: which component writes and which reads
// each topic, from the inputs: and outputs: its components declare (each
// process checks its declaration when it starts, so the graph is the one
// that runs). `dafctl launch FILE --graph [--dot]`.
#include <map>
#include <set>
#include <string>

#include "launch_file.hpp"

namespace daf::launch {

struct TopicGraph {
  struct Ends {
    std::set<std::string> writers, readers;
  };
  std::map<std::string, Ends> topics;   // resolved topic name (the prefix applied) -> its ends
  std::set<std::string> undeclared;     // components whose roles the file does not declare
};

TopicGraph topic_graph(const LaunchSpec& spec);
// A table: topic, writers, readers; then the components left out.
std::string graph_text(const TopicGraph& g, const LaunchSpec& spec);
// Graphviz DOT: components as boxes, topics as ellipses, an edge per writer and reader.
std::string graph_dot(const TopicGraph& g, const LaunchSpec& spec);

}  // namespace daf::launch
