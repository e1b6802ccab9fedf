#include "daf/sim/mode_table.hpp"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>

#include "daf/sim/materials.hpp"

namespace daf::sim {

std::string default_mode_table_dir() {
  if (const char* d = std::getenv("DAF_MODE_TABLES"); d && *d) return d;
  return DAF_MODE_TABLE_DIR;
}

std::vector<int> available_size_buckets(const std::string& material, const std::string& dir) {
  std::vector<int> out;
  for (int b = 0; b <= 5; ++b)
    if (std::filesystem::exists(dir + "/" + material + "_" + std::to_string(b) + "_mm.json")) out.push_back(b);
  return out;
}

ModeTable load_mode_table(const std::string& material, int size_bucket, const std::string& dir) {
  const auto buckets = available_size_buckets(material, dir);
  if (buckets.empty()) throw AcousticsError("no mode table for material '" + material + "' in " + dir);
  int best = buckets.front();
  for (const int b : buckets)
    if (std::abs(b - size_bucket) < std::abs(best - size_bucket)) best = b;
  const std::string file = dir + "/" + material + "_" + std::to_string(best) + "_mm.json";
  std::ifstream in(file);
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw AcousticsError(file + ": not a mode table (" + e.what() + ")");
  }
  const auto& cf = j.at("cf");
  const auto& op = j.at("op");
  const auto& rt = j.at("rt");
  if (cf.size() != op.size() || cf.size() != rt.size() || cf.empty())
    throw AcousticsError(file + ": cf, op and rt differ in length");
  ModeTable t{material, best, {}};
  for (std::size_t i = 0; i < cf.size(); ++i) t.modes.push_back({cf[i].get<double>(), op[i].get<double>(), rt[i].get<double>()});
  return t;
}

const ModeTable& cached_mode_table(const std::string& material, int size_bucket) {
  static std::mutex mutex;
  static std::map<std::pair<std::string, int>, ModeTable> cache;
  std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_pair(material, size_bucket);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, load_mode_table(material, size_bucket)).first;
  return it->second;  // std::map nodes never move
}

}  // namespace daf::sim
