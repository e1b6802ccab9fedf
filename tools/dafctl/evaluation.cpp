#include "evaluation.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include "daf/config/config.hpp"
#include "daf/io/atomic_file.hpp"
#include "daf/sim/episode.hpp"
#include "daf/sim/episode_metrics.hpp"
#include "daf/sim/shard.hpp"
#include "daf/sim/success_rule.hpp"

#include <Eigen/Core>

namespace daf::dafctl {

namespace fs = std::filesystem;
using config::ConfigError;

namespace {
double ratio(std::size_t a, std::size_t b) { return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0; }

// The upper median (0 of none).
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}
}  // namespace

void add_live_figures(nlohmann::json& figures, const nlohmann::json& live) {
  const auto& steps = live.at("steps");
  auto of = [&](const char* part) { return median(steps.at(part).get<std::vector<double>>()); };
  figures["step_clock"] = {{"steps", steps.at("step_ms").size()}, {"step_ms", of("step_ms")}, {"frame_to_maps_ms", of("frame_to_maps_ms")},
                           {"maps_to_action_ms", of("maps_to_action_ms")}, {"action_to_next_frame_ms", of("action_to_next_frame_ms")}};
  std::vector<double> found_mass, failed_mass, found_rank, failed_rank;
  std::size_t failed_low = 0;
  for (const auto& e : live.at("start_belief")) {
    const bool found = e.at("found").get<bool>();
    const double mass = e.at("mass_within_1m").get<double>();
    (found ? found_mass : failed_mass).push_back(mass);
    (found ? found_rank : failed_rank).push_back(e.at("mass_below_target").get<double>());
    failed_low += !found && mass < 0.05;
  }
  if (found_mass.empty() && failed_mass.empty()) return;
  figures["start_belief"] = {{"episodes", found_mass.size() + failed_mass.size()}, {"found", found_mass.size()}, {"failed", failed_mass.size()},
                             {"mass_within_1m_median_found", median(found_mass)}, {"mass_within_1m_median_failed", median(failed_mass)},
                             {"mass_below_target_median_found", median(found_rank)},
                             {"mass_below_target_median_failed", median(failed_rank)}, {"failed_with_under_0.05_within_1m", failed_low}};
}

// A target seen from within 2 m with fewer pixels than this in its best view is "small" (docs/agent.md).
constexpr std::size_t kSmallViewPixels = 50;

nlohmann::json summarise_variant(const std::vector<nlohmann::json>& records, const FusionCount& fusion, double seconds,
                                 const std::string& records_file) {
  std::vector<sim::EpisodeScore> scores;
  double wall = 0, wall_full = 0;
  std::size_t full = 0;  // episodes that used every action (200)
  std::size_t wrong_claims = 0, never_claimed = 0, failures = 0, claims_exhausted = 0, possible = 0;
  std::size_t all_claims = 0, beyond_reach = 0, on_other = 0, small_seen = 0;
  std::map<std::string, std::size_t> by_kind;
  const double reach = sim::SuccessRule{}.distance;
  for (const auto& r : records) {
    const auto& o = r["outcome"];
    if (!o["success"].get<bool>()) {
      ++failures;
      claims_exhausted += o["reason"].get<std::string>() == "claims_exhausted";
      // The benchmark's rule (success_rule.hpp): within 2 m, a pixel in view.
      const auto& objects = r.value("objects", nlohmann::json::array());
      const std::size_t seen = objects.empty() ? 0 : objects[0]["close_view_pixels"].get<std::size_t>();
      possible += seen >= 1;
      small_seen += seen >= 1 && seen < kSmallViewPixels;
    }
    wall += r.value("wall_seconds", 0.0);
    if (o["reason"].get<std::string>() == "max_steps") {
      wall_full += r.value("wall_seconds", 0.0);
      ++full;
    }
    std::size_t claims = 0;
    for (const auto& claim : r.value("found_claims", nlohmann::json::array())) {
      ++claims;
      wrong_claims += claim["success"] == false;
      beyond_reach += claim.value("distance", 0.0) > reach;
      if (claim.contains("agent")) ++by_kind[claim["agent"]["kind"].get<std::string>()];
      if (claim.contains("claimed_object")) on_other += claim["claimed_object"]["index"].get<int>() != 0;
    }
    never_claimed += claims == 0;
    all_claims += claims;
    scores.push_back({o["success"].get<bool>(), o["spl"].get<double>(), o["sna"].get<double>(), o["spl_toolkit"].get<double>(),
                      o["sna_toolkit"].get<double>()});
  }
  const double n = std::max<double>(1.0, static_cast<double>(records.size()));
  const double full_mean = full ? wall_full / static_cast<double>(full) : 0.0;
  const auto m = sim::aggregate(scores);
  return {{"sr", m.sr}, {"spl", m.spl}, {"sna", m.sna}, {"spl_toolkit", m.spl_toolkit}, {"sna_toolkit", m.sna_toolkit},
          {"episodes", records.size()}, {"seconds", seconds}, {"episode_seconds_mean", wall / n}, {"full_length_episodes", full},
          {"full_length_episode_seconds_mean", full_mean}, {"timeouts", full}, {"wrong_claims", wrong_claims},
          {"episodes_without_claim", never_claimed}, {"claims", all_claims}, {"claims_beyond_reach", beyond_reach},
          {"claims_beyond_reach_share", ratio(beyond_reach, all_claims)}, {"claims_on_other_object", on_other},
          {"claims_by_kind", by_kind}, {"failures", failures}, {"failures_claims_exhausted", claims_exhausted},
          {"failures_claim_was_possible", possible}, {"failures_seen_small_within_2m", small_seen}, {"seconds_per_full_episode", full_mean}, {"records", records_file},
          {"objects_seen_within_2m", fusion.seen}, {"objects_with_candidate_within_2m", fusion.found},
          {"objects_with_top1_within_2m", fusion.right}, {"fusion_episodes_missed", fusion.missed}, {"candidate_found_within_2m", ratio(fusion.found, fusion.seen)},
          {"candidate_top1_within_2m", ratio(fusion.right, fusion.seen)}};
}

void join_claim_records(std::vector<nlohmann::json>& records, const std::string& claims_file) {
  if (!fs::exists(claims_file)) return;
  std::map<std::pair<std::uint64_t, long>, nlohmann::json> claims;  // the last line of a step wins (a restarted agent)
  for (const auto& c : read_records(claims_file)) claims[{c.at("episode_id").get<std::uint64_t>(), c.at("step").get<long>()}] = c;
  for (auto& r : records) {
    const auto id = r.at("episode_id").get<std::uint64_t>();
    const auto& objects = r.value("objects", nlohmann::json::array());
    for (auto& claim : r["found_claims"]) {
      const auto it = claims.find({id, claim.at("step").get<long>()});
      if (it == claims.end()) continue;
      auto agent = it->second;
      for (const char* key : {"episode_id", "step"}) agent.erase(key);
      const Eigen::Vector2d at(agent["position"][0].get<double>(), agent["position"][1].get<double>());
      const auto where = [&](const nlohmann::json& o) { return Eigen::Vector2d(o["position"][0].get<double>(), o["position"][1].get<double>()); };
      claim["agent"] = agent;
      if (objects.empty()) continue;
      claim["estimate_error"] = (at - where(objects[0])).norm();
      std::size_t nearest = 0;
      for (std::size_t k = 1; k < objects.size(); ++k)
        if ((at - where(objects[k])).norm() < (at - where(objects[nearest])).norm()) nearest = k;
      claim["claimed_object"] = {{"index", nearest}, {"category", objects[nearest]["category"]}, {"distance", (at - where(objects[nearest])).norm()}};
    }
  }
}

std::vector<nlohmann::json> read_records(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": cannot read the episode records");
  std::vector<nlohmann::json> records;
  std::size_t line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.empty()) continue;
    try {
      records.push_back(nlohmann::json::parse(line));
    } catch (const nlohmann::json::exception& e) {
      throw ConfigError(file + ":" + std::to_string(line_no) + ": not a JSON record (" + e.what() + ")");
    }
  }
  return records;
}

void print_tables(const nlohmann::json& result) {
  for (const auto& [split, table] : result["splits"].items()) {
    std::printf("\n%s (%zu episodes per variant, seed %llu, %s segmentation, %s)\n", split.c_str(), result["episodes"].get<std::size_t>(),
                result["seed"].get<unsigned long long>(), result["segmentation"].get<std::string>().c_str(),
                result["planner"].get<std::string>().c_str());
    std::printf("%-18s %6s %6s %6s   %12s %12s   %8s %12s %19s %20s\n", "variant", "SR", "SPL", "SNA", "SPL toolkit", "SNA toolkit", "timeouts",
                "wrong claims", "failed, could claim", "claims beyond reach");
    for (const auto& v : result["variants"]) {
      const auto name = v.get<std::string>();
      if (!table.contains(name)) continue;
      const auto& t = table[name];
      const auto beyond = std::to_string(t.value("claims_beyond_reach", std::size_t{0})) + " of " + std::to_string(t.value("claims", std::size_t{0}));
      std::printf("%-18s %6.3f %6.3f %6.3f   %12.3f %12.3f   %8zu %12zu %19zu %20s\n", name.c_str(), t["sr"].get<double>(), t["spl"].get<double>(),
                  t["sna"].get<double>(), t["spl_toolkit"].get<double>(), t["sna_toolkit"].get<double>(), t["timeouts"].get<std::size_t>(),
                  t["wrong_claims"].get<std::size_t>(), t.value("failures_claim_was_possible", std::size_t{0}), beyond.c_str());
    }
  }
}

namespace {

nlohmann::json read_evaluation(const std::string& part) {
  const auto file = part + "/evaluation.json";
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": missing (not an eval-nav --out directory)");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(file + ": not JSON (" + e.what() + ")");
  }
}

// What every part must share: everything but the shard, the figures and
// how the part was itself made (merged from parts side by side: --jobs).
nlohmann::json settings_of(nlohmann::json e) {
  for (const char* how : {"shard", "jobs", "merged_from"}) e.erase(how);
  for (auto& [split, table] : e["splits"].items())
    for (auto& [variant, figures] : table.items()) figures = nullptr;
  return e;
}

// The records of one variant of one part, checked to be its shard's episodes, all of them.
std::vector<nlohmann::json> part_records(const std::string& part, const nlohmann::json& figures, const sim::Shard& shard,
                                         std::size_t episodes, std::uint64_t seed) {
  const auto file = part + "/" + fs::path(figures.at("records").get<std::string>()).filename().string();
  auto records = read_records(file);
  std::set<std::uint64_t> expected, seen;
  for (std::size_t k = 0; k < episodes; ++k)
    if (shard.holds(k)) expected.insert(sim::episode_id_of(seed, k));
  for (const auto& r : records) {
    const auto id = r.at("episode_id").get<std::uint64_t>();
    if (!expected.count(id)) throw ConfigError(file + ": episode " + std::to_string(id) + " does not belong to shard " + shard.str());
    if (!seen.insert(id).second) throw ConfigError(file + ": episode " + std::to_string(id) + " is recorded twice");
  }
  if (seen.size() != expected.size())
    throw ConfigError(file + " holds " + std::to_string(seen.size()) + " of its shard's " + std::to_string(expected.size()) +
                      " episodes: rerun its eval-nav --shard " + shard.str());
  return records;
}

// The parts' live samples of one variant (add_live_figures) joined, the
// first beliefs in episode order; none when a part has none (made by an
// older dafctl: the figures are then left out); config::ConfigError naming
// a file that is not such samples.
std::optional<nlohmann::json> joined_live(const std::vector<std::string>& parts, const std::string& name) {
  nlohmann::json steps = nlohmann::json::object(), beliefs = nlohmann::json::array();
  for (const auto& p : parts) {
    std::ifstream in(p + "/" + name);
    if (!in) return std::nullopt;
    const auto live = nlohmann::json::parse(in, nullptr, false);
    if (live.is_discarded() || !live.contains("steps") || !live.contains("start_belief"))
      throw ConfigError(p + "/" + name + ": not eval-nav's live samples (JSON with \"steps\" and \"start_belief\")");
    for (const auto& [part, values] : live["steps"].items())
      for (const auto& v : values) steps[part].push_back(v);
    for (const auto& b : live["start_belief"]) beliefs.push_back(b);
  }
  for (const char* part : {"step_ms", "frame_to_maps_ms", "maps_to_action_ms", "action_to_next_frame_ms"})
    if (!steps.contains(part)) steps[part] = nlohmann::json::array();
  std::sort(beliefs.begin(), beliefs.end(), [](const auto& a, const auto& b) { return a["episode_id"] < b["episode_id"]; });
  return nlohmann::json{{"steps", steps}, {"start_belief", beliefs}};
}

// The parts' shards as parts of `whole`: part K + M j of M J is part j of
// J of part K of M; config::ConfigError naming a part that is not in it.
std::vector<sim::Shard> within(const std::vector<std::string>& parts, const std::vector<sim::Shard>& shards, const sim::Shard& whole) {
  std::vector<sim::Shard> out;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const auto& s = shards[p];
    if (s.count % whole.count != 0 || s.index % whole.count != whole.index)
      throw ConfigError(parts[p] + ": shard " + s.str() + " is not a part of shard " + whole.str());
    out.push_back({s.index / whole.count, s.count / whole.count});
  }
  return out;
}

}  // namespace

nlohmann::json merge_evaluations(const std::vector<std::string>& parts, const std::string& out_dir, const sim::Shard& whole,
                                 bool side_by_side) {
  if (parts.empty()) throw ConfigError("merge: no parts given");
  std::vector<nlohmann::json> evals;
  std::vector<sim::Shard> shards;
  for (const auto& p : parts) {
    evals.push_back(read_evaluation(p));
    if (!evals.back().contains("shard")) throw ConfigError(p + "/evaluation.json: no \"shard\" (made by an older dafctl)");
    shards.push_back(sim::Shard::parse(evals.back()["shard"].get<std::string>()));
    if (settings_of(evals.back()) != settings_of(evals[0]))
      throw ConfigError(p + " was evaluated with other settings than " + parts[0] + " (seed, episodes, variants, splits or agent)");
  }
  sim::check_every_shard_once(parts, within(parts, shards, whole));
  if (fs::exists(out_dir + "/evaluation.json")) throw ConfigError(out_dir + ": holds an evaluation already; merge into a new directory");
  auto result = evals[0];
  result.erase("shard");
  if (!whole.whole()) result["shard"] = whole.str();
  const auto episodes = result.at("episodes").get<std::size_t>();
  const auto seed = result.at("seed").get<std::uint64_t>();
  std::map<std::string, std::vector<nlohmann::json>> merged;  // file name -> records in episode order
  std::map<std::string, nlohmann::json> merged_live;           // file name -> the parts' live samples
  for (auto& [split, table] : result["splits"].items())
    for (auto& [variant, figures] : table.items()) {
      std::vector<nlohmann::json> records;
      FusionCount fusion;
      double seconds = 0;
      for (std::size_t p = 0; p < parts.size(); ++p) {
        const auto& f = evals[p]["splits"][split][variant];
        auto r = part_records(parts[p], f, shards[p], episodes, seed);
        records.insert(records.end(), r.begin(), r.end());
        fusion.seen += f.at("objects_seen_within_2m").get<std::size_t>();
        fusion.found += f.at("objects_with_candidate_within_2m").get<std::size_t>();
        fusion.right += f.at("objects_with_top1_within_2m").get<std::size_t>();
        fusion.missed += f.at("fusion_episodes_missed").get<std::size_t>();
        const double t = f.at("seconds").get<double>();  // the sum: machine time; side by side, the longest: wall time
        seconds = side_by_side ? std::max(seconds, t) : seconds + t;
      }
      std::sort(records.begin(), records.end(), [](const auto& a, const auto& b) { return a["episode_id"] < b["episode_id"]; });
      const auto name = split + "_" + variant + ".jsonl";
      figures = summarise_variant(records, fusion, seconds, out_dir + "/" + name);
      if (auto live = joined_live(parts, split + "_" + variant + ".live.json")) {
        add_live_figures(figures, *live);
        merged_live[split + "_" + variant + ".live.json"] = std::move(*live);
      }
      merged[name] = std::move(records);
    }
  result["merged_from"] = parts;
  fs::create_directories(out_dir);
  for (const auto& [name, records] : merged) {
    std::string text;
    for (const auto& r : records) text += r.dump() + "\n";
    io::write_file_atomically(out_dir + "/" + name, text);
  }
  for (const auto& [name, live] : merged_live) io::write_file_atomically(out_dir + "/" + name, live.dump() + "\n");
  io::write_file_atomically(out_dir + "/evaluation.json", result.dump(2) + "\n");
  return result;
}

}  // namespace daf::dafctl
