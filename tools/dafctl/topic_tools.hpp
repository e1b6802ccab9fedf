#pragma once
// `dafctl topic list | echo | hz`: look at a live stack from outside.
#include <iosfwd>
#include <string>

#include "daf/runtime/node.hpp"

namespace daf::dafctl {

struct EchoOptions {
  bool json = false;        // JSON lines instead of YAML documents
  bool full = false;        // every array element
  long count = 0;           // stop after this many messages (0 = until Ctrl-C)
  double timeout_s = 0;     // stop after this long (0 = never)
};

// Prints every topic seen in `wait_s` seconds: name, type, writers, readers.
int topic_list(const runtime::NodeOptions& options, double wait_s, std::ostream& out);
// Prints messages of a topic of a known type as YAML (or JSON lines).
int topic_echo(const runtime::NodeOptions& options, const std::string& topic, const EchoOptions& echo,
               std::ostream& out);
// Prints the message rate of a topic every `window_s` seconds.
int topic_hz(const runtime::NodeOptions& options, const std::string& topic, double window_s, double timeout_s,
             std::ostream& out);

}  // namespace daf::dafctl
