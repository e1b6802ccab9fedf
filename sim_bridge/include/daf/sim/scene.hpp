#pragma once
// Rooms of a family (kitchen, study): seeded instances of a shoebox with
// surface materials and furniture as solid boxes, described in
// config/sim/<family>.yaml. Room i of a family depends on (family, i) alone.
#include <Eigen/Core>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "daf/sim/shoebox_room.hpp"

namespace daf::sim {

struct FurnitureSpec {
  std::string type;
  int count_min = 0, count_max = 0;
  Eigen::Vector3d size_min, size_max;  // length, depth, height
  bool against_wall = false;
};

struct RoomFamily {
  std::string name;
  int instances = 0;
  std::map<std::string, std::pair<int, int>> splits;  // name -> [from, to) instance indices
  Eigen::Vector3d size_min, size_max;
  std::vector<std::string> floors, walls, ceilings;
  std::vector<FurnitureSpec> furniture;
  std::string source;  // the file it came from

  // Throws config::ConfigError naming the file and key.
  static RoomFamily load(const std::string& yaml_file);
  // Instance indices of a split (train, val, test); ConfigError if unknown.
  std::vector<int> split_instances(const std::string& split) const;
};

// An axis-aligned solid box standing on the floor.
struct Furniture {
  std::string type;
  Eigen::Vector2d min, max;
  double height = 0;
  bool contains(const Eigen::Vector2d& p, double margin = 0) const;
};

struct Scene {
  std::string id;      // e.g. "kitchen_07"
  std::string family;
  int index = 0;
  ShoeboxRoom room;
  std::string floor_material, wall_material, ceiling_material;
  std::vector<Furniture> furniture;

  // On the floor, at least `clearance` from every wall and piece of furniture.
  bool is_free(const Eigen::Vector2d& p, double clearance) const;
};

Scene make_scene(const RoomFamily& family, int index);

// The 64-bit seed of a named thing: stable across runs and machines.
std::uint64_t stable_seed(const std::string& name, std::uint64_t index);

}  // namespace daf::sim
