#pragma once
// `dafctl record` and `dafctl play`: topics to an SQLite recording
// (bag_file.hpp) and back onto the domain, with the original timing.
#include <iosfwd>
#include <string>
#include <vector>

#include "daf/runtime/node.hpp"

namespace daf::dafctl {

struct RecordOptions {
  std::string out;                  // the .db3 or .mcap file (must not exist)
  std::string format = "sqlite";    // or "mcap" (recording.hpp)
  std::vector<std::string> topics;  // full names, prefix included (as topic list shows them)
  double duration_s = 0;            // 0: until SIGINT/SIGTERM
  double wait_s = 10;               // for each topic's first writer, from the start
};

struct PlayOptions {
  std::string file;
  std::vector<std::string> topics;  // empty: every recorded topic
  double rate = 1.0;                // 2: twice as fast
  double wait_s = 5;                // for readers to match before the first message
  // Closed-loop replay: the recorded AgentActions on this topic are not
  // played; each is a wait, of up to lockstep_timeout_s, for the agent under
  // test to send its own action for the same step, and the messages after it
  // go out only then. Timing then follows the agent, not the recording.
  std::string lockstep;
  double lockstep_timeout_s = 10;
  // In lockstep: every action the agent under test sent, first one per
  // step, as JSON lines {"episode", "step", "action"} in step order. It is
  // the player's own reader that waited for them: nothing it paced on is
  // missing, as a second recorder joining late could miss some.
  std::string answers;
};

// Records until stopped; prints per-topic counts. 0 on success.
int record(const runtime::NodeOptions& options, const RecordOptions& r, std::ostream& out);
// Publishes the recorded messages in timestamp order, spaced as recorded /
// rate (or, with `lockstep`, as the agent answers). 1 when a message could
// not be published or the agent did not answer a step in time.
int play(const runtime::NodeOptions& options, const PlayOptions& p, std::ostream& out);

}  // namespace daf::dafctl
