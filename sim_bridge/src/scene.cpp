#include "daf/sim/scene.hpp"

#include <algorithm>
#include <numeric>
#include <random>

#include "daf/config/config.hpp"

namespace daf::sim {

using config::Config;
using config::ConfigError;

namespace {

std::pair<double, double> range(const Config& c, const std::string& key) {
  const auto v = c.get<std::vector<double>>(key);
  if (v.size() != 2 || !(v[0] > 0) || v[1] < v[0]) c.fail(key, "expected [min, max] with 0 < min <= max");
  return {v[0], v[1]};
}

std::vector<std::string> names(const Config& c, const std::string& key) {
  auto v = c.get<std::vector<std::string>>(key);
  if (v.empty()) c.fail(key, "expected at least one material");
  for (const auto& m : v) try {
      material_absorption(m);
    } catch (const AcousticsError& e) {
      c.fail(key, e.what());
    }
  return v;
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

template <class T>
const T& pick(std::mt19937_64& rng, const std::vector<T>& v) {
  return v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)];
}

bool overlaps(const Furniture& a, const Furniture& b, double gap) {
  return a.min.x() < b.max.x() + gap && b.min.x() < a.max.x() + gap && a.min.y() < b.max.y() + gap &&
         b.min.y() < a.max.y() + gap;
}

// One piece at a random place and orientation; against a wall if asked.
Furniture place(const FurnitureSpec& spec, const Eigen::Vector3d& room, std::mt19937_64& rng) {
  const Eigen::Vector3d s(uniform(rng, spec.size_min.x(), spec.size_max.x()),
                          uniform(rng, spec.size_min.y(), spec.size_max.y()),
                          uniform(rng, spec.size_min.z(), spec.size_max.z()));
  Furniture f{spec.type, {}, {}, s.z()};
  if (spec.against_wall) {
    const int wall = std::uniform_int_distribution<int>(0, 3)(rng);  // x0, x1, y0, y1
    const bool along_y = wall < 2;                                     // a piece on an x wall runs along y
    const double len = s.x(), depth = s.y();
    const Eigen::Vector2d extent = along_y ? Eigen::Vector2d(depth, len) : Eigen::Vector2d(len, depth);
    Eigen::Vector2d lo(uniform(rng, 0, std::max(0.0, room.x() - extent.x())),
                       uniform(rng, 0, std::max(0.0, room.y() - extent.y())));
    if (wall == 0) lo.x() = 0;
    if (wall == 1) lo.x() = room.x() - extent.x();
    if (wall == 2) lo.y() = 0;
    if (wall == 3) lo.y() = room.y() - extent.y();
    f.min = lo;
    f.max = lo + extent;
  } else {
    const bool turned = std::uniform_int_distribution<int>(0, 1)(rng) == 1;
    const Eigen::Vector2d extent = turned ? Eigen::Vector2d(s.y(), s.x()) : Eigen::Vector2d(s.x(), s.y());
    const Eigen::Vector2d lo(uniform(rng, 0.3, std::max(0.3, room.x() - extent.x() - 0.3)),
                             uniform(rng, 0.3, std::max(0.3, room.y() - extent.y() - 0.3)));
    f.min = lo;
    f.max = lo + extent;
  }
  return f;
}

}  // namespace

std::uint64_t stable_seed(const std::string& name, std::uint64_t index) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a: the same on every platform, unlike std::hash
  for (const unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  return (h ^ (index + 0x9E3779B97F4A7C15ull)) * 0xBF58476D1CE4E5B9ull;
}

RoomFamily RoomFamily::load(const std::string& yaml_file) {
  const auto c = Config::load_file(yaml_file);
  c.require_only({"family", "instances", "splits", "size", "materials", "furniture"});
  RoomFamily f;
  f.source = yaml_file;
  f.name = c.get<std::string>("family");
  f.instances = c.get<int>("instances");
  if (f.instances <= 0) c.fail("instances", "must be positive");
  const auto splits = c.child("splits");
  for (const auto& name : splits.keys()) {
    const auto v = splits.get<std::vector<int>>(name);
    if (v.size() != 2 || v[0] < 0 || v[1] <= v[0] || v[1] > f.instances)
      splits.fail(name, "expected [from, to) with 0 <= from < to <= instances");
    f.splits[name] = {v[0], v[1]};
  }
  const auto size = c.child("size");
  size.require_only({"length", "width", "height"});
  const auto [l0, l1] = range(size, "length");
  const auto [w0, w1] = range(size, "width");
  const auto [h0, h1] = range(size, "height");
  f.size_min = {l0, w0, h0};
  f.size_max = {l1, w1, h1};
  const auto m = c.child("materials");
  m.require_only({"floor", "walls", "ceiling"});
  f.floors = names(m, "floor");
  f.walls = names(m, "walls");
  f.ceilings = names(m, "ceiling");
  for (const auto& item : c.child("furniture").elements()) {
    item.require_only({"type", "count", "size", "against_wall"});
    FurnitureSpec s;
    s.type = item.get<std::string>("type");
    const auto count = item.get<std::vector<int>>("count");
    if (count.size() != 2 || count[0] < 0 || count[1] < count[0]) item.fail("count", "expected [min, max]");
    s.count_min = count[0];
    s.count_max = count[1];
    const auto sizes = item.child("size").elements();
    if (sizes.size() != 3) item.fail("size", "expected [[l0, l1], [d0, d1], [h0, h1]]");
    for (int i = 0; i < 3; ++i) {
      const auto v = sizes[static_cast<std::size_t>(i)].node().as<std::vector<double>>();
      if (v.size() != 2 || !(v[0] > 0) || v[1] < v[0]) item.fail("size", "each range must be [min, max] with min > 0");
      s.size_min[i] = v[0];
      s.size_max[i] = v[1];
    }
    s.against_wall = item.get_or<bool>("against_wall", false);
    f.furniture.push_back(s);
  }
  return f;
}

std::vector<int> RoomFamily::split_instances(const std::string& split) const {
  const auto it = splits.find(split);
  if (it == splits.end()) throw ConfigError(source + ": splits: no split named '" + split + "'");
  std::vector<int> out;
  for (int i = it->second.first; i < it->second.second; ++i) out.push_back(i);
  return out;
}

bool Furniture::contains(const Eigen::Vector2d& p, double margin) const {
  return p.x() > min.x() - margin && p.x() < max.x() + margin && p.y() > min.y() - margin && p.y() < max.y() + margin;
}

bool Scene::is_free(const Eigen::Vector2d& p, double clearance) const {
  if (p.x() < clearance || p.y() < clearance || p.x() > room.size.x() - clearance || p.y() > room.size.y() - clearance)
    return false;
  for (const auto& f : furniture)
    if (f.contains(p, clearance)) return false;
  return true;
}

Scene make_scene(const RoomFamily& family, int index) {
  std::mt19937_64 rng(stable_seed(family.name, static_cast<std::uint64_t>(index)));
  Scene s;
  s.family = family.name;
  s.index = index;
  s.id = family.name + "_" + (index < 10 ? "0" : "") + std::to_string(index);
  // Floor sizes are stratified over the family's range: instance i gets size
  // rank r(i) (a permutation seeded by the family), and its length and width
  // fall in stratum r of their ranges, so the rooms span the whole range
  // from the smallest to the largest.
  std::vector<int> rank(static_cast<std::size_t>(family.instances));
  std::iota(rank.begin(), rank.end(), 0);
  std::mt19937_64 family_rng(stable_seed(family.name + "/sizes", 0));
  std::shuffle(rank.begin(), rank.end(), family_rng);
  const double stratum = (rank[static_cast<std::size_t>(index)] + 0.0) / family.instances, width = 1.0 / family.instances;
  auto in_stratum = [&](int axis) {
    const double q = stratum + uniform(rng, 0, width);
    return family.size_min[axis] + q * (family.size_max[axis] - family.size_min[axis]);
  };
  const Eigen::Vector3d size(in_stratum(0), in_stratum(1), uniform(rng, family.size_min.z(), family.size_max.z()));
  s.floor_material = pick(rng, family.floors);
  s.wall_material = pick(rng, family.walls);
  s.ceiling_material = pick(rng, family.ceilings);
  s.room = ShoeboxRoom::from_materials(size, s.floor_material, s.wall_material, s.ceiling_material);
  for (const auto& spec : family.furniture) {
    const int count = std::uniform_int_distribution<int>(spec.count_min, spec.count_max)(rng);
    for (int k = 0; k < count; ++k)
      for (int attempt = 0; attempt < 50; ++attempt) {
        const auto f = place(spec, size, rng);
        // Free-standing pieces keep a walkway of 0.6 m to everything else.
        const double gap = spec.against_wall ? 0.05 : 0.6;
        bool clash = f.max.x() > size.x() || f.max.y() > size.y();
        for (const auto& other : s.furniture) clash = clash || overlaps(f, other, gap);
        if (clash) continue;
        s.furniture.push_back(f);
        break;
      }
  }
  return s;
}

}  // namespace daf::sim
