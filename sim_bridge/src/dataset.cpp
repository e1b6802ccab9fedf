#include "daf/sim/dataset.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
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
  const nlohmann::json description = {{"families", config.families}, {"rooms", config.all_rooms ? "all" : "split"},
                                      {"count", config.count}, {"seed", config.seed}, {"split", config.split},
                                      {"config", config.source}};
  io::write_file_atomically(out_dir + "/dataset.json", description.dump(2) + "\n");
  const std::string index_file = out_dir + "/index.jsonl";
  const auto done = read_done(index_file);
  std::vector<std::size_t> todo;
  for (std::size_t k = 0; k < config.count; ++k)
    if (!done.count(k)) todo.push_back(k);
  progress.total = config.count;
  progress.already = config.count - todo.size();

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

}  // namespace daf::sim
