#pragma once
// The fallen-object categories, their audio materials and the floors they
// strike (config/sim/objects.yaml).
#include <Eigen/Core>

#include <array>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "daf/sim/object_shape.hpp"
#include "daf/taxonomy.hpp"

namespace daf::sim {

// The categories and materials, in the benchmark's order (daf/taxonomy.hpp).
using daf::kMaterialNames;
using daf::kNumCategories;
using daf::kNumMaterials;
using daf::material_index;

struct MaterialProps {
  double density = 1000, restitution = 0.5, resonance = 0.5, amp = 0.3;
};

struct Category {
  std::string name;
  std::string form;  // the builder of its shape (object_shape.hpp)
  double size_min = 0, size_max = 0;
  std::vector<std::string> materials;
};

struct FloorProps {
  std::string modes;
  int bucket = 3;
  double hardness = 1;
};

struct ObjectInstance {
  int category = 0;
  std::shared_ptr<const ObjectShape> shape;  // in its resting pose
  std::string material;
  double size = 0;                 // largest dimension, m
  Eigen::Vector3d extent{0, 0, 0}; // bounding box of the shape, m
  double mass = 0;                 // kg: density times the shape's volume
  int size_bucket = 0;             // of the mode tables
};

struct ObjectCatalog {
  std::vector<Category> categories;
  std::map<std::string, MaterialProps> materials;
  std::map<std::string, FloorProps> floors;

  // Throws config::ConfigError naming the file and key.
  static ObjectCatalog load(const std::string& yaml_file);
  const MaterialProps& material(const std::string& name) const;
  const FloorProps& floor(const std::string& acoustic_material) const;
  // Draws the material and size from `rng` (two draws); the shape's seed
  // is derived from them, so the stream of draws does not depend on how a
  // shape is built.
  ObjectInstance sample(int category, std::mt19937_64& rng) const;
};

// Mode-table size bucket of an object's largest dimension (PyImpact's
// buckets 0..5): < 5 cm, < 10 cm, < 20 cm, < 30 cm, < 50 cm, larger.
int size_bucket(double size_m);

}  // namespace daf::sim
