#include "daf/sim/dataset.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "daf/io/atomic_file.hpp"
#include "daf/audio/wav.hpp"
#include "daf/config/config.hpp"
#include "daf/sim/parallel_jobs.hpp"
#include "daf/sim/trial.hpp"

namespace daf::sim {

namespace fs = std::filesystem;
using config::Config;
using config::ConfigError;

DatasetConfig DatasetConfig::load(const std::string& yaml_file, const std::string& sim_config_dir) {
  const auto c = Config::load_file(yaml_file);
  c.require_only({"families", "rooms", "count", "seed"});
  DatasetConfig d;
  d.source = yaml_file;
  d.sim_config_dir = sim_config_dir;
  d.families = c.get<std::vector<std::string>>("families");
  if (d.families.empty()) c.fail("families", "expected at least one family");
  const auto rooms = c.get_or<std::string>("rooms", "split");
  if (rooms != "split" && rooms != "all") c.fail("rooms", "expected split or all, got '" + rooms + "'");
  d.all_rooms = rooms == "all";
  d.count = c.get_or<std::size_t>("count", 8000);
  d.seed = c.get_or<std::uint64_t>("seed", 1);
  return d;
}

DatasetItem plan_item(const DatasetConfig& config, const std::vector<RoomFamily>& families, std::size_t index) {
  std::mt19937_64 rng(stable_seed("dataset/" + std::to_string(config.seed), index));
  DatasetItem item;
  item.index = index;
  item.split = !config.split.empty() ? config.split : (index % 8 < 6 ? "train" : index % 8 == 6 ? "val" : "test");
  const auto& family = families[std::uniform_int_distribution<std::size_t>(0, families.size() - 1)(rng)];
  item.family = family.name;
  std::vector<int> rooms;
  if (config.all_rooms)
    for (int i = 0; i < family.instances; ++i) rooms.push_back(i);
  else
    rooms = family.split_instances(item.split);
  item.room = rooms[std::uniform_int_distribution<std::size_t>(0, rooms.size() - 1)(rng)];
  item.trial_seed = rng();
  return item;
}

namespace {

std::string item_name(std::size_t index) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06zu", index);
  return buf;
}

// Indices already in the index; a torn last line (an interrupted write) is cut off.
std::set<std::size_t> read_done(const std::string& index_file) {
  std::set<std::size_t> done;
  std::ifstream in(index_file);
  if (!in) return done;
  std::string line;
  std::streamoff good_end = 0;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline: torn
    try {
      done.insert(nlohmann::json::parse(line).at("index").get<std::size_t>());
    } catch (const std::exception&) {
      break;
    }
    good_end = in.tellg();
  }
  in.close();
  if (static_cast<std::uintmax_t>(good_end) != fs::file_size(index_file)) fs::resize_file(index_file, static_cast<std::uintmax_t>(good_end));
  return done;
}

}  // namespace

std::size_t generate_dataset(const DatasetConfig& config, const std::string& out_dir, int jobs,
                             DatasetProgress& progress, const std::function<void()>& report) {
  std::error_code ec;
  fs::create_directories(out_dir + "/audio", ec);
  if (ec) throw ConfigError(out_dir + ": cannot create the output directory (" + ec.message() + ")");
  std::vector<RoomFamily> families;
  for (const auto& f : config.families) families.push_back(RoomFamily::load(config.sim_config_dir + "/" + f + ".yaml"));
  if (!config.split.empty())
    for (const auto& f : families) f.split_instances(config.split);  // unknown split: ConfigError now
  const auto catalog = ObjectCatalog::load(config.sim_config_dir + "/objects.yaml");
  // What made this directory, for the manifests of models trained on it.
  nlohmann::json description = {{"families", config.families}, {"rooms", config.all_rooms ? "all" : "split"},
                                {"count", config.count}, {"seed", config.seed}, {"split", config.split},
                                {"config", config.source}};
  if (!config.shard.whole()) description["shard"] = config.shard.str();  // a whole run's stays as it was
  io::write_file_atomically(out_dir + "/dataset.json", description.dump(2) + "\n");
  const std::string index_file = out_dir + "/index.jsonl";
  const auto done = read_done(index_file);
  std::vector<std::size_t> todo;
  std::size_t held = 0;
  for (std::size_t k = 0; k < config.count; ++k) {
    if (!config.shard.holds(k)) continue;
    ++held;
    if (!done.count(k)) todo.push_back(k);
  }
  progress.total = held;
  progress.already = held - todo.size();

  std::ofstream index(index_file, std::ios::app);
  if (!index) throw ConfigError(index_file + ": cannot write");
  std::mutex index_mutex;
  run_parallel(
      todo.size(), jobs,
      [&] {
        auto hrtf = std::make_shared<const Hrtf>();  // one per thread: libmysofa lookups are serialised per handle
        return std::function<void(std::size_t)>([&, hrtf](std::size_t i) {
          const auto item = plan_item(config, families, todo[i]);
          const auto& family = *std::find_if(families.begin(), families.end(), [&](const RoomFamily& f) { return f.name == item.family; });
          const auto scene = make_scene(family, item.room);
          const auto trial = sample_trial(scene, catalog, item.trial_seed);
          const auto sound = render_trial_sound(trial, scene, catalog, *hrtf);
          auto meta = trial_metadata(trial, scene, catalog, sound);
          const std::string wav = "audio/" + item_name(item.index) + ".wav";
          // The WAV is in place before its line: a line always has its file.
          audio::write_wav(out_dir + "/" + wav, audio::Audio{sound.sample_rate, 2, sound.interleaved});
          meta["index"] = item.index;
          meta["split"] = item.split;
          meta["wav"] = wav;
          const std::string line = meta.dump() + "\n";
          std::lock_guard<std::mutex> lock(index_mutex);
          index << line;
          index.flush();
          ++progress.done;
        });
      },
      report);
  return progress.done;
}

namespace {

nlohmann::json read_json(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": cannot read it (is its folder a dataset part?)");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(file + ": not JSON (" + std::string(e.what()) + ")");
  }
}

// Index -> line of a part's index.jsonl (a torn last line is not counted).
std::map<std::size_t, std::string> index_lines(const std::string& dir) {
  std::map<std::size_t, std::string> lines;
  std::ifstream in(dir + "/index.jsonl");
  for (std::string line; std::getline(in, line) && !in.eof();) {
    try {
      lines[nlohmann::json::parse(line).at("index").get<std::size_t>()] = line;
    } catch (const std::exception&) {
      break;
    }
  }
  return lines;
}

}  // namespace

std::size_t merge_datasets(const std::vector<std::string>& parts, const std::string& out_dir) {
  if (parts.empty()) throw ConfigError("merge: no parts given");
  nlohmann::json common;
  std::vector<Shard> shards(parts.size());
  for (std::size_t p = 0; p < parts.size(); ++p) {
    auto d = read_json(parts[p] + "/dataset.json");
    if (!d.contains("shard")) throw ConfigError(parts[p] + ": not a shard (its dataset.json has no \"shard\")");
    shards[p] = Shard::parse(d["shard"].get<std::string>());
    d.erase("shard");
    if (p == 0) common = d;
    for (const auto& [key, value] : common.items())
      if (d.value(key, nlohmann::json()) != value)
        throw ConfigError(parts[p] + " was made with another " + key + " than " + parts[0] + ": " + d.value(key, nlohmann::json()).dump() +
                          " against " + value.dump());
  }
  check_every_shard_once(parts, shards);
  const std::size_t count = common.at("count").get<std::size_t>();
  std::map<std::size_t, std::pair<std::string, std::string>> merged;  // index -> (part, line)
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const std::size_t expected = shards[p].size_of(count);
    const auto lines = index_lines(parts[p]);
    std::size_t have = 0;
    for (const auto& [k, line] : lines) {
      if (k >= count || !shards[p].holds(k))
        throw ConfigError(parts[p] + ": instance " + std::to_string(k) + " does not belong to shard " + shards[p].str());
      merged[k] = {parts[p], line};
      ++have;
    }
    if (have != expected)
      throw ConfigError(parts[p] + " holds " + std::to_string(have) + " of its " + std::to_string(expected) +
                        " instances: rerun `dafctl dataset ... --shard " + shards[p].str() + " --out " + parts[p] + "` to finish it");
  }
  for (const auto& [k, part_line] : merged) {
    const auto wav = part_line.first + "/" + nlohmann::json::parse(part_line.second).at("wav").get<std::string>();
    if (!fs::is_regular_file(wav)) throw ConfigError(wav + ": missing, though its index line is there");
  }
  if (fs::exists(out_dir + "/index.jsonl") || fs::exists(out_dir + "/dataset.json"))
    throw ConfigError(out_dir + ": already holds a dataset; merge into a new folder");

  fs::create_directories(out_dir + "/audio");
  std::string index;
  for (const auto& [k, part_line] : merged) {
    const auto wav = nlohmann::json::parse(part_line.second).at("wav").get<std::string>();
    const auto from = part_line.first + "/" + wav, to = out_dir + "/" + wav;
    std::error_code ec;
    fs::remove(to, ec);
    fs::create_hard_link(from, to, ec);
    if (ec) fs::copy_file(from, to, fs::copy_options::overwrite_existing);  // another file system
    index += part_line.second + "\n";
  }
  io::write_file_atomically(out_dir + "/index.jsonl", index);
  io::write_file_atomically(out_dir + "/dataset.json", common.dump(2) + "\n");
  return merged.size();
}

}  // namespace daf::sim
