#include "daf/sim/appearance.hpp"

#include <algorithm>
#include <cmath>

namespace daf::sim {
namespace {

float uniform(std::mt19937_64& rng, float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }

Rgb hsv(float h, float s, float v) {
  h = h - std::floor(h);
  const float c = v * s, x = c * (1 - std::abs(std::fmod(h * 6, 2.0f) - 1)), m = v - c;
  const int sector = static_cast<int>(h * 6) % 6;
  static const int perm[6][3] = {{0, 1, 2}, {1, 0, 2}, {2, 0, 1}, {2, 1, 0}, {1, 2, 0}, {0, 2, 1}};
  float rgb[3] = {c, x, 0};
  return Rgb(rgb[perm[sector][0]], rgb[perm[sector][1]], rgb[perm[sector][2]]) + Rgb::Constant(m);
}

// A colour near `hue, sat, val` with a random jitter of each.
Rgb jittered(std::mt19937_64& rng, float hue, float sat, float val, float dh, float ds, float dv) {
  return hsv(hue + uniform(rng, -dh, dh), std::clamp(sat + uniform(rng, -ds, ds), 0.0f, 1.0f),
             std::clamp(val + uniform(rng, -dv, dv), 0.02f, 1.0f));
}

}  // namespace

SurfaceLook object_look(const std::string& m, std::mt19937_64& rng) {
  SurfaceLook s;
  s.seed = static_cast<std::uint32_t>(rng());
  s.scale = uniform(rng, 0.02f, 0.06f);
  if (m == "metal") {
    s.base = jittered(rng, 0.58f, 0.05f, 0.62f, 0.1f, 0.05f, 0.2f);
    s.shininess = 0.8f;
  } else if (m == "plastic_hard") {
    s.base = jittered(rng, uniform(rng, 0, 1), 0.7f, 0.7f, 0, 0.3f, 0.3f);
    s.shininess = 0.4f;
  } else if (m == "plastic_soft_foam") {
    s.base = jittered(rng, uniform(rng, 0, 1), 0.5f, 0.8f, 0, 0.3f, 0.15f);
  } else if (m == "ceramic") {
    s.base = jittered(rng, 0.1f, 0.12f, 0.85f, 0.1f, 0.1f, 0.1f);
    s.shininess = 0.6f;
  } else if (m == "cardboard") {
    s.base = jittered(rng, 0.08f, 0.5f, 0.55f, 0.02f, 0.1f, 0.1f);
  } else if (m == "glass") {
    s.base = jittered(rng, 0.45f, 0.15f, 0.75f, 0.1f, 0.1f, 0.15f);
    s.shininess = 1.0f;
  } else if (m == "stone") {
    s.base = jittered(rng, 0.1f, 0.1f, 0.5f, 0.1f, 0.08f, 0.2f);
  } else {  // woods: darker the harder
    const float val = m == "wood_hard" ? 0.35f : m == "wood_medium" ? 0.5f : 0.7f;
    s.base = jittered(rng, 0.07f, 0.55f, val, 0.02f, 0.1f, 0.1f);
  }
  // Half of the objects carry a pattern (a label band, a grain, a print).
  if (uniform(rng, 0, 1) < 0.5f) {
    s.pattern = m.rfind("wood", 0) == 0 ? Pattern::Grain : uniform(rng, 0, 1) < 0.5f ? Pattern::Stripes : Pattern::Speckle;
    s.second = jittered(rng, uniform(rng, 0, 1), 0.5f, 0.5f, 0, 0.4f, 0.4f);
    s.contrast = uniform(rng, 0.2f, 0.6f);
  }
  return s;
}

SurfaceLook tone_look(const SurfaceLook& body, Tone tone) {
  if (tone == Tone::Body) return body;
  std::mt19937_64 rng(body.seed ^ 0xACCE5700ull ^ static_cast<std::uint64_t>(tone));
  SurfaceLook s;
  s.seed = static_cast<std::uint32_t>(rng());
  if (tone == Tone::Accent) {
    s.base = jittered(rng, uniform(rng, 0, 1), 0.6f, uniform(rng, 0.2f, 0.7f), 0, 0.3f, 0.1f);
    s.shininess = 0.3f;
  } else if (tone == Tone::Dark) {
    s.base = jittered(rng, uniform(rng, 0, 1), 0.1f, 0.06f, 0, 0.1f, 0.03f);
    s.shininess = 0.5f;
  } else {
    s.base = jittered(rng, uniform(rng, 0, 1), 0.06f, 0.85f, 0, 0.05f, 0.08f);
    s.shininess = 0.2f;
  }
  return s;
}

SurfaceLook floor_look(const std::string& f, std::mt19937_64& rng) {
  SurfaceLook s;
  s.seed = static_cast<std::uint32_t>(rng());
  if (f.find("Parquet") != std::string::npos || f.find("Wood") != std::string::npos) {
    s.pattern = Pattern::Planks;
    s.base = jittered(rng, 0.08f, 0.55f, 0.55f, 0.02f, 0.15f, 0.2f);
    s.second = s.base * 0.6f;
    s.scale = uniform(rng, 0.1f, 0.2f);
    s.contrast = 0.7f;
  } else if (f.find("Tile") != std::string::npos) {
    s.pattern = Pattern::Tiles;
    s.base = jittered(rng, uniform(rng, 0, 1), 0.1f, 0.7f, 0, 0.1f, 0.2f);
    s.second = jittered(rng, 0.1f, 0.05f, 0.4f, 0.1f, 0.05f, 0.1f);
    s.scale = uniform(rng, 0.3f, 0.6f);
    s.contrast = 1.0f;
  } else if (f.find("Carpet") != std::string::npos) {
    s.pattern = Pattern::Speckle;
    s.base = jittered(rng, uniform(rng, 0, 1), 0.35f, 0.45f, 0, 0.15f, 0.15f);
    s.second = s.base * 0.75f;
    s.scale = 0.05f;
    s.contrast = 0.8f;
  } else {  // linoleum and the like: a plain sheet with a mottle
    s.pattern = Pattern::Speckle;
    s.base = jittered(rng, uniform(rng, 0, 1), 0.25f, 0.6f, 0, 0.15f, 0.2f);
    s.second = s.base * 0.85f;
    s.scale = 0.2f;
    s.contrast = 0.6f;
  }
  return s;
}

SurfaceLook wall_look(std::mt19937_64& rng) {
  SurfaceLook s;
  s.seed = static_cast<std::uint32_t>(rng());
  s.base = jittered(rng, uniform(rng, 0, 1), 0.12f, 0.85f, 0, 0.1f, 0.1f);
  s.second = s.base * 0.93f;
  s.pattern = Pattern::Speckle;
  s.scale = 0.5f;
  s.contrast = 0.5f;
  return s;
}

SurfaceLook ceiling_look(std::mt19937_64& rng) {
  SurfaceLook s;
  s.seed = static_cast<std::uint32_t>(rng());
  s.base = jittered(rng, 0.12f, 0.03f, 0.92f, 0.1f, 0.03f, 0.05f);
  return s;
}

SurfaceLook furniture_look(const std::string& type, std::mt19937_64& rng) {
  SurfaceLook s;
  s.seed = static_cast<std::uint32_t>(rng());
  if (type == "fridge") {
    s.base = jittered(rng, 0.6f, 0.03f, 0.88f, 0.1f, 0.03f, 0.08f);
    s.shininess = 0.5f;
  } else if (type == "counter" || type == "cabinet") {
    s.base = jittered(rng, uniform(rng, 0, 1), 0.2f, 0.7f, 0, 0.2f, 0.25f);
    s.second = s.base * 0.7f;
    s.pattern = Pattern::Stripes;
    s.scale = 0.6f;
    s.contrast = 0.3f;
  } else if (type == "sofa" || type == "armchair" || type == "bed") {
    s.base = jittered(rng, uniform(rng, 0, 1), 0.45f, 0.5f, 0, 0.2f, 0.2f);
    s.second = s.base * 0.8f;
    s.pattern = Pattern::Speckle;
    s.scale = 0.1f;
    s.contrast = 0.6f;
  } else {  // tables, chairs, desks, shelves: wood
    s.base = jittered(rng, 0.07f, 0.55f, uniform(rng, 0.3f, 0.7f), 0.02f, 0.1f, 0.05f);
    s.second = s.base * 0.7f;
    s.pattern = Pattern::Grain;
    s.scale = 0.3f;
    s.contrast = 0.6f;
  }
  return s;
}

Lighting room_lighting(const Eigen::Vector3d& size, std::mt19937_64& rng) {
  Lighting l;
  l.light = {static_cast<float>(size.x()) * uniform(rng, 0.3f, 0.7f), static_cast<float>(size.y()) * uniform(rng, 0.3f, 0.7f),
             static_cast<float>(size.z()) - 0.3f};
  const float warm = uniform(rng, -1, 1);  // colour temperature
  l.colour = Rgb(1.0f + 0.08f * warm, 1.0f, 1.0f - 0.12f * warm);
  l.intensity = uniform(rng, 2.5f, 6.0f);
  l.ambient = uniform(rng, 0.2f, 0.45f);
  return l;
}

}  // namespace daf::sim
