#pragma once
// What surfaces look like to the camera: an albedo from a base colour and a
// procedural pattern (planks, tiles, grain, stripes, speckle), and the
// room's lighting. Everything is drawn from seeded generators, so a scene
// looks the same on every run, yet colours vary between instances: an
// object's colour comes from its material with a jitter (a hard plastic toy
// may be any hue, a cardboard box is brown, a glass is pale), so its
// category has to be read from its shape and size, and a small object whose
// colour is close to the floor's is hard to see.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

namespace daf::sim {

using Rgb = Eigen::Vector3f;  // linear RGB in [0, 1]

enum class Pattern { Plain, Speckle, Planks, Tiles, Grain, Stripes };

struct SurfaceLook {
  Rgb base{0.5f, 0.5f, 0.5f};
  Rgb second{0.4f, 0.4f, 0.4f};  // the pattern's other colour
  Pattern pattern = Pattern::Plain;
  float scale = 0.1f;            // m: plank width, tile size, stripe period
  float contrast = 0.0f;         // 0: plain base colour
  float shininess = 0.0f;        // weight of a Blinn-Phong highlight
  std::uint32_t seed = 0;        // of the pattern's noise
};

SurfaceLook object_look(const std::string& audio_material, std::mt19937_64& rng);

// How a part of an object is coloured, from the object's look: its body,
// an accent (a knife's handle, a watch's strap, a pen's cap), dark (a
// calculator's display, a wick, ear cushions) or light (bristles, a watch
// face, a battery's terminal).
enum class Tone { Body, Accent, Dark, Light };
// The look of a part of that tone, drawn from the body look's seed (the same
// object gets the same accent every time).
SurfaceLook tone_look(const SurfaceLook& body, Tone tone);
SurfaceLook floor_look(const std::string& floor_material, std::mt19937_64& rng);
SurfaceLook wall_look(std::mt19937_64& rng);
SurfaceLook ceiling_look(std::mt19937_64& rng);
SurfaceLook furniture_look(const std::string& type, std::mt19937_64& rng);

struct Lighting {
  Eigen::Vector3f light{2, 2, 2.8f};  // a lamp under the ceiling, world frame
  Rgb colour{1, 1, 1};                // tint of the lamp (warm to cool)
  float intensity = 1.0f;             // diffuse irradiance at 1 m
  float ambient = 0.3f;               // light from everywhere (inter-reflection)
};
Lighting room_lighting(const Eigen::Vector3d& room_size, std::mt19937_64& rng);

// The pattern functions are inline: the renderer calls them for every pixel.

namespace detail {

inline std::uint32_t mix(std::uint32_t h) {
  h ^= h >> 16;
  h *= 0x7feb352dU;
  h ^= h >> 15;
  h *= 0x846ca68bU;
  h ^= h >> 16;
  return h;
}

}  // namespace detail

// 32-bit hash noise in [0, 1), stable across machines.
inline float hash_noise(std::uint32_t seed, int x, int y, int z = 0) {
  const auto h = detail::mix(seed ^ (static_cast<std::uint32_t>(x) * 0x9E3779B1U) ^ (static_cast<std::uint32_t>(y) * 0x85EBCA77U) ^
                     (static_cast<std::uint32_t>(z) * 0xC2B2AE3DU));
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

// Smooth value noise in [0, 1) at a continuous point.
inline float value_noise(std::uint32_t seed, float x, float y) {
  const float fx = std::floor(x), fy = std::floor(y);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  float tx = x - fx, ty = y - fy;
  tx = tx * tx * (3 - 2 * tx);
  ty = ty * ty * (3 - 2 * ty);
  const float a = hash_noise(seed, ix, iy), b = hash_noise(seed, ix + 1, iy);
  const float c = hash_noise(seed, ix, iy + 1), d = hash_noise(seed, ix + 1, iy + 1);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

// Albedo at a point given in the surface's own frame (m).
inline Rgb albedo(const SurfaceLook& s, const Eigen::Vector3f& p) {
  if (s.contrast <= 0) return s.base;
  const float inv = 1.0f / s.scale;
  float w = 0;  // weight of the second colour
  switch (s.pattern) {
    case Pattern::Plain: return s.base;
    case Pattern::Speckle: w = value_noise(s.seed, p.x() * inv * 8, p.y() * inv * 8 + p.z() * inv * 8); break;
    case Pattern::Planks: {  // boards along x, offset joints, grain inside
      const float row = std::floor(p.y() * inv);
      const float along = p.x() * inv * 0.25f + hash_noise(s.seed, 0, static_cast<int>(row));
      const float edge = std::min(p.y() * inv - row, along - std::floor(along));
      w = 0.6f * hash_noise(s.seed, static_cast<int>(std::floor(along)), static_cast<int>(row)) +
          0.4f * value_noise(s.seed + 1, p.x() * inv * 0.5f, p.y() * inv * 12);
      if (edge < 0.04f) w = 1.0f;
      break;
    }
    case Pattern::Tiles: {
      const float gx = p.x() * inv, gy = p.y() * inv;
      const bool grout = gx - std::floor(gx) < 0.05f || gy - std::floor(gy) < 0.05f;
      w = grout ? 1.0f : 0.3f * hash_noise(s.seed, static_cast<int>(std::floor(gx)), static_cast<int>(std::floor(gy)));
      break;
    }
    case Pattern::Grain: w = value_noise(s.seed, p.x() * inv, (p.y() + p.z()) * inv * 10); break;
    case Pattern::Stripes: w = std::fmod(std::abs(p.x() + p.z()) * inv, 1.0f) < 0.5f ? 1.0f : 0.0f; break;
  }
  return s.base + (s.second - s.base) * (w * s.contrast);
}

}  // namespace daf::sim
