#include "daf/sim/materials.hpp"

#include <map>

#include "daf/config/joined.hpp"

namespace daf::sim {
namespace {

// Bands 125 Hz .. 8 kHz. Resonance Audio's table also lists 31.25 and 62.5 Hz,
// below the simulator's lowest band.
const std::map<std::string, BandValues>& table() {
  static const std::map<std::string, BandValues> t = {
      {"AcousticCeilingTiles", {.700, .660, .720, .920, .880, .750, 1.0}},
      {"BrickBare", {.03, .03, .03, .04, .05, .07, .14}},
      {"ConcreteBlockPainted", {.10, .05, .06, .07, .09, .08, .16}},
      {"CurtainHeavy", {.14, .35, .55, .72, .70, .65, 1.0}},
      {"GlassThin", {.18, .06, .04, .03, .02, .02, .04}},
      {"LinoleumOnConcrete", {.02, .03, .03, .03, .03, .02, .04}},
      {"Marble", {.01, .01, .01, .01, .02, .02, .04}},
      {"ParquetOnConcrete", {.04, .04, .07, .06, .06, .07, .14}},
      {"PlasterRough", {.02, .03, .04, .05, .04, .03, .06}},
      {"PlasterSmooth", {.013, .015, .02, .03, .04, .05, .10}},
      {"PlywoodPanel", {.28, .22, .17, .09, .10, .11, .22}},
      {"PolishedConcreteOrTile", {.01, .01, .015, .02, .02, .02, .04}},
      {"Sheetrock", {.29, .10, .05, .04, .07, .09, .18}},
      {"WoodPanel", {.28, .22, .17, .09, .10, .11, .22}},
      // Vorlaender, Auralization (2008)
      {"Carpet", {.07, .31, .49, .81, .66, .54, .48}},
      {"Curtains", {.30, .45, .65, .56, .59, .71, .71}},
      {"WoodenDoor", {.14, .10, .06, .08, .10, .10, .10}},
      {"GlassWindow", {.10, .05, .04, .03, .03, .03, .03}},
  };
  return t;
}

}  // namespace

const BandValues& material_absorption(const std::string& name) {
  const auto it = table().find(name);
  if (it != table().end()) return it->second;
  throw AcousticsError("unknown material '" + name + "' (known: " + config::joined(material_names()) + ")");
}

std::vector<std::string> material_names() {
  std::vector<std::string> out;
  for (const auto& [name, _] : table()) out.push_back(name);
  return out;
}

BandValues uniform(double alpha) {
  BandValues b;
  b.fill(alpha);
  return b;
}

}  // namespace daf::sim
