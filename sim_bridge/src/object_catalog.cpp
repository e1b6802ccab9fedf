#include "daf/sim/object_catalog.hpp"

#include <cmath>
#include <cstring>

#include "daf/config/config.hpp"
#include "daf/sim/materials.hpp"
#include "daf/sim/scene.hpp"

namespace daf::sim {

using config::Config;
using config::ConfigError;

int size_bucket(double s) {
  const double edges[] = {0.05, 0.10, 0.20, 0.30, 0.50};
  int b = 0;
  while (b < 5 && s >= edges[b]) ++b;
  return b;
}

ObjectCatalog ObjectCatalog::load(const std::string& yaml_file) {
  const auto c = Config::load_file(yaml_file);
  c.require_only({"categories", "materials", "floors"});
  ObjectCatalog cat;
  const auto mats = c.child("materials");
  for (const auto& name : mats.keys()) {
    if (material_index(name) < 0) mats.fail(name, "not one of the " + std::to_string(kNumMaterials) + " audio materials (daf/taxonomy.hpp)");
    const auto m = mats.child(name);
    m.require_only({"density", "restitution", "resonance", "amp"});
    cat.materials[name] = {m.get<double>("density"), m.get<double>("restitution"), m.get<double>("resonance"),
                           m.get<double>("amp")};
  }
  for (const auto& item : c.child("categories").elements()) {
    item.require_only({"name", "shape", "size", "materials"});
    Category k;
    k.name = item.get<std::string>("name");
    // The index is the category's identity in every message and model: the order is not free.
    const std::size_t at = cat.categories.size();
    if (at < kNumCategories && k.name != daf::kCategoryNames[at])
      item.fail("name", "category " + std::to_string(at) + " must be '" + std::string(daf::kCategoryNames[at]) +
                            "' (the benchmark's order, daf/taxonomy.hpp), not '" + k.name + "'");
    k.form = item.get<std::string>("shape");
    if (!is_shape_form(k.form)) item.fail("shape", "no shape builder named '" + k.form + "'");
    const auto size = item.get<std::vector<double>>("size");
    if (size.size() != 2 || !(size[0] > 0) || size[1] < size[0]) item.fail("size", "expected [min, max] metres");
    k.size_min = size[0];
    k.size_max = size[1];
    k.materials = item.get<std::vector<std::string>>("materials");
    for (const auto& m : k.materials)
      if (!cat.materials.count(m)) item.fail("materials", "material '" + m + "' is not in materials");
    cat.categories.push_back(k);
  }
  if (cat.categories.size() != kNumCategories)
    c.fail("categories", "expected " + std::to_string(kNumCategories) + " categories, got " +
                             std::to_string(cat.categories.size()));
  const auto floors = c.child("floors");
  for (const auto& name : floors.keys()) {
    const auto f = floors.child(name);
    f.require_only({"modes", "bucket", "hardness"});
    cat.floors[name] = {f.get<std::string>("modes"), f.get<int>("bucket"), f.get<double>("hardness")};
  }
  return cat;
}

const MaterialProps& ObjectCatalog::material(const std::string& name) const {
  const auto it = materials.find(name);
  if (it == materials.end()) throw ConfigError("objects: unknown material '" + name + "'");
  return it->second;
}

const FloorProps& ObjectCatalog::floor(const std::string& acoustic_material) const {
  const auto it = floors.find(acoustic_material);
  if (it == floors.end()) throw ConfigError("objects: floors: no entry for floor material '" + acoustic_material + "'");
  return it->second;
}

ObjectInstance ObjectCatalog::sample(int category, std::mt19937_64& rng) const {
  const auto& k = categories.at(static_cast<std::size_t>(category));
  ObjectInstance o;
  o.category = category;
  o.material = k.materials[std::uniform_int_distribution<std::size_t>(0, k.materials.size() - 1)(rng)];
  o.size = std::uniform_real_distribution<double>(k.size_min, k.size_max)(rng);
  std::uint64_t size_bits = 0;
  std::memcpy(&size_bits, &o.size, sizeof size_bits);
  o.shape = std::make_shared<const ObjectShape>(build_shape(k.form, o.size, stable_seed("shape:" + k.name + ":" + o.material, size_bits)));
  o.extent = o.shape->extent();
  o.mass = material(o.material).density * o.shape->volume();
  o.size_bucket = size_bucket(o.size);
  return o;
}

}  // namespace daf::sim
