#pragma once
// dafctl eval-nav --jobs J: J stacks side by side on this machine. Each is
// a dafctl eval-nav of its own (its own processes, leased DDS domain and topics)
// playing part K + M j of M J of the episodes (--shard K/M, 0/1 by
// default), and the parts are merged as dafctl merge does: the records and
// metrics of one stack's run, and itself part K of M. Worth it because a
// lockstep step is mostly serial: one stack leaves about half of two cores
// idle (docs/performance.md). Each episode is slower; more are played per
// second.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "daf/sim/shard.hpp"

namespace daf::dafctl {

// The command line of one part: its shard and its --out directory.
using PartCommand = std::function<std::vector<std::string>(const sim::Shard& part, const std::string& out)>;

// Runs the parts in out/jobs/J (their logs in out/jobs/J/eval-nav.log), waits
// for all (SIGINT or SIGTERM to this process stops them), merges them into
// out and returns the result, each variant's "seconds" the longest part's
// (they ran side by side). config::ConfigError naming the part that failed
// and its log.
nlohmann::json run_eval_jobs(std::size_t jobs, const sim::Shard& shard, const std::string& out, const PartCommand& command);

}  // namespace daf::dafctl
