#pragma once
// Rendered frames for training and testing the segmenter: views of trials
// in the rooms of each split, as the agent would see them. Most views are
// aimed at one of the objects on the floor from 0.5 to 3 m (an agent looks
// where it searches; a random view rarely holds a small object), the rest
// are random poses in free space. The files: daf/formats/frame_files.hpp.
// Generation is parallel and resumable: a frame whose three files exist is
// kept, files are renamed into place when complete.
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "daf/sim/camera.hpp"

namespace daf::sim {

struct FrameDatasetConfig {
  std::vector<std::string> families{"kitchen", "study"};
  std::map<std::string, std::size_t> counts{{"train", 4000}, {"val", 300}, {"test", 600}};
  std::uint64_t seed = 1;
  CameraModel camera;
  double aimed_share = 0.7;
  std::string sim_config_dir;
  std::string source;
  // Throws config::ConfigError naming the file and key.
  static FrameDatasetConfig load(const std::string& yaml_file, const std::string& sim_config_dir);
};

struct FrameProgress {
  std::size_t total = 0, already = 0;
  std::atomic<std::size_t> done{0};
};

std::size_t generate_frames(const FrameDatasetConfig& config, const std::string& out_dir, int jobs, FrameProgress& progress,
                            const std::function<void()>& report = {});

}  // namespace daf::sim
