#pragma once
// Episode settings from YAML (config/sim/serve.yaml documents every key).
#include "daf/config/config.hpp"
#include "daf/sim/episode.hpp"

namespace daf::sim {

// Throws config::ConfigError naming the file and key.
EpisodeConfig episode_config_from(const config::Config& config);
// The camera block (width, height, fov_deg, mount_height, tilt_deg), validated.
CameraModel camera_from(const config::Config& camera_block);

}  // namespace daf::sim
