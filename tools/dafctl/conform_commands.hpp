#pragma once
// dafctl sim conform -- AGENT ...: the simulator contract's conformance kit
// (docs/simulator-contract.md, "Conformance kit"). It starts the embedded
// simulator and the agent command as processes of their own, plays the
// contract's cases against them (a normal episode; duplicate, stale, future
// and invalid actions; an agent that joins late; one that vanishes
// mid-episode and comes back), prints one line per clause and returns 1
// when any clause failed.
#include <iosfwd>
#include <string>
#include <vector>

namespace daf::dafctl {

struct ConformOptions {
  std::string config = "config/sim/serve.yaml";  // the simulator's episode settings
  std::uint64_t seed = 3;                       // of the episodes
  int max_steps = 40;                           // per episode: the kit needs no longer ones
  double step_timeout_s = 20;                   // the simulator's wait for each action
  double start_timeout_s = 60;                  // ... for the first one (models load)
  double wait_for_agent_s = 30;                 // the simulator's wait for an action writer
  double join_delay_s = 3;                      // how late the late joiner joins
  double case_timeout_s = 180;                  // a case that takes longer fails
  std::string out = "results/conform";          // the simulator's and the agent's logs, the records
  std::vector<std::string> agent;               // the command; {domain} and {prefix} are replaced
};

// Runs every case; the agent gets DAF_DOMAIN_ID and DAF_TOPIC_PREFIX too.
int conform(const ConformOptions& options, std::ostream& out);


}  // namespace daf::dafctl
