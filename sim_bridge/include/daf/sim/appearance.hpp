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

// Albedo at a point given in the surface's own frame (m).
Rgb albedo(const SurfaceLook& look, const Eigen::Vector3f& local);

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

// 32-bit hash noise in [0, 1), stable across machines.
float hash_noise(std::uint32_t seed, int x, int y, int z = 0);
// Smooth value noise in [0, 1) at a continuous point.
float value_noise(std::uint32_t seed, float x, float y);

}  // namespace daf::sim
