#pragma once
// What a navigation evaluation (dafctl eval-nav) writes and reads back: the
// figures of one variant on one split from its per-episode records, the
// paper's table of them, and the merge of the parts of a sharded evaluation
// (eval-nav --shard K/N) into what one run would have made.
//
// OUT/evaluation.json is {"splits": {SPLIT: {VARIANT: figures}}, "episodes",
// "seed", "segmentation", "planner", "variants" (the table's order), the
// settings, "shard"}; OUT/SPLIT_VARIANT.jsonl the records, one line each.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "daf/sim/shard.hpp"

namespace daf::dafctl {

// Objects seen close in an episode's views and what the candidates made of
// them (docs/vision.md); sums over episodes, so parts add up. `missed`:
// episodes left out because eval-nav did not get their last candidates.
struct FusionCount {
  std::size_t seen = 0, found = 0, right = 0, missed = 0;
};

// The figures of one variant: SR, SPL, SNA, timeouts, claims, timings,
// fusion, and the failures broken down: how many ended by spending every
// claim, and how many had a step where a claim would have succeeded (the
// target within 2 m with a pixel in view; the records list the target
// first among the trial's objects, with the most pixels it had in one view
// from within 2 m; of them, "failures_seen_small_within_2m" those whose
// best such view held fewer than 50 of its pixels). The claims: all of them, those made with the target
// beyond the success distance (2 m: "claims_beyond_reach", none of which
// can succeed) and, with the agent's records joined, those whose claimed
// place was nearest another object ("claims_on_other_object") and by kind.
nlohmann::json summarise_variant(const std::vector<nlohmann::json>& records, const FusionCount& fusion, double seconds,
                                 const std::string& records_file);

// What eval-nav measures live rather than reads off the records, kept per
// step and per episode in SPLIT_VARIANT.live.json beside them, so that a
// merge remakes the figures: {"steps": {"step_ms", "frame_to_maps_ms",
// "maps_to_action_ms", "action_to_next_frame_ms": a value per step},
// "start_belief": [{"episode_id", "found", "mass_within_1m",
// "mass_below_target"}]}. Adds "step_clock" (the medians) and, with any
// episode's first belief, "start_belief" (medians over the found and the
// failed episodes, and the failures whose target held under 0.05 within
// 1 m: the sound's miss, not the search's) to `figures`.
void add_live_figures(nlohmann::json& figures, const nlohmann::json& live);

// The agent's claim records (its claim_records file, a JSON line per found
// claim) joined into the episodes' by episode and step: each found claim
// gains "agent" (what it rested on: kind, the place the agent believed the
// claimed object at, its probability, the category's and the belief's
// shares), "estimate_error" (m from that place to the target) and
// "claimed_object" (the trial's object nearest that place: its index in
// "objects", 0 the target, its category and distance). A missing file
// joins nothing; config::ConfigError naming a line that is not JSON.
void join_claim_records(std::vector<nlohmann::json>& records, const std::string& claims_file);
// One line per record of a JSON-lines file; config::ConfigError naming the
// file and line when one is not JSON.
std::vector<nlohmann::json> read_records(const std::string& file);

// The paper's table IV layout, a table per split, the rows in result["variants"]'s order.
void print_tables(const nlohmann::json& result);

// Joins the parts (eval-nav --out directories, each made with --shard K/N,
// every K of one N once, the same settings) into out_dir: evaluation.json and
// the records, whose metrics are those of the unsharded run. Returns the
// result. With `whole` a shard K/M, the parts are those of that shard
// (K + M j of M J for every j of J once: eval-nav --jobs) and the result is
// that shard. A variant's "seconds" is the sum of the parts' (machine
// time), or the longest part's with `side_by_side` (parts run at once).
// config::ConfigError naming what is wrong (a part of other settings, a
// missing or doubled shard, a part short of episodes, a live-samples file
// that is not one), with nothing written.
nlohmann::json merge_evaluations(const std::vector<std::string>& parts, const std::string& out_dir, const sim::Shard& whole = {},
                                 bool side_by_side = false);

}  // namespace daf::dafctl
