#include "daf/sim/episode_config.hpp"

#include <cmath>
#include <stdexcept>

namespace daf::sim {

CameraModel camera_from(const config::Config& cam) {
  CameraModel m;
  cam.require_only({"width", "height", "fov_deg", "mount_height", "tilt_deg", "shading"});
  m.width = cam.get_or<int>("width", m.width);
  m.height = cam.get_or<int>("height", m.height);
  m.horizontal_fov = cam.get_or<double>("fov_deg", 90.0) * M_PI / 180;
  m.mount_height = cam.get_or<double>("mount_height", m.mount_height);
  m.tilt = cam.get_or<double>("tilt_deg", 30.0) * M_PI / 180;
  const auto shading = cam.get_or<std::string>("shading", "textured");
  if (shading != "textured" && shading != "flat") cam.fail("shading", "must be textured or flat, got '" + shading + "'");
  m.textured = shading == "textured";
  try {
    m.validate();
  } catch (const std::invalid_argument& err) {
    throw config::ConfigError(cam.where() + ": " + err.what());
  }
  return m;
}

EpisodeConfig episode_config_from(const config::Config& c) {
  EpisodeConfig e;
  e.families = c.get_or<std::vector<std::string>>("families", e.families);
  e.split = c.get_or<std::string>("split", e.split);
  e.camera = camera_from(c.child_or_empty("camera"));
  const auto body = c.child_or_empty("body");
  body.require_only({"radius", "step", "turn_deg", "torso"});
  e.body.radius = body.get_or<double>("radius", e.body.radius);
  e.body.step = body.get_or<double>("step", e.body.step);
  e.body.turn = body.get_or<double>("turn_deg", 30.0) * M_PI / 180;
  const auto torso = body.child_or_empty("torso");
  torso.require_only({"min_height", "max_height", "up", "down"});
  auto& t = e.body.torso;
  t.min_height = torso.get_or<double>("min_height", t.min_height);
  t.max_height = torso.get_or<double>("max_height", t.max_height);
  t.up = torso.get_or<double>("up", t.up);
  t.down = torso.get_or<double>("down", t.down);
  e.max_steps = c.get_or<int>("max_steps", e.max_steps);
  e.max_found_claims = c.get_or<int>("max_found_claims", e.max_found_claims);
  e.success.min_pixels = c.get_or<int>("min_target_pixels", e.success.min_pixels);
  e.success.distance = c.get_or<double>("success_distance", e.success.distance);
  e.render_threads = c.get_or<int>("render_threads", e.render_threads);
  const auto reward = c.child_or_empty("reward");
  reward.require_only({"step_cost", "success", "approach", "min_move"});
  e.reward.step_cost = reward.get_or<double>("step_cost", e.reward.step_cost);
  e.reward.success = reward.get_or<double>("success", e.reward.success);
  e.reward.approach = reward.get_or<double>("approach", e.reward.approach);
  e.reward.min_move = reward.get_or<double>("min_move", e.reward.min_move);
  try {
    e.validate();
  } catch (const std::invalid_argument& bad) {
    throw config::ConfigError(c.where() + ": " + bad.what());
  }
  return e;
}

}  // namespace daf::sim
