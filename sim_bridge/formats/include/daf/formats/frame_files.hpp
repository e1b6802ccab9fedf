#pragma once
// The files of a rendered frame set (written by daf::sim::generate_frames,
// read by daf::vision::load_frames):
//   DIR/<split>/NNNNNN_rgb.png    8-bit RGB
//   DIR/<split>/NNNNNN_depth.png  16-bit depth in mm (0 = no return)
//   DIR/<split>/NNNNNN_label.png  8-bit labels (0 background, 1 furniture, 2 + c)
//   DIR/frames.json               what made them
// A frame is there when its three files are (each is renamed into place
// when complete). Header-only: the format, not the simulator.
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <string>

namespace daf::formats {

// DIR/<split>/NNNNNN, the stem of frame k's three files.
inline std::string frame_stem(const std::string& dir, const std::string& split, std::size_t k) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%06zu", k);
  return dir + "/" + split + "/" + buf;
}

inline bool frame_complete(const std::string& stem) {
  namespace fs = std::filesystem;
  return fs::exists(stem + "_rgb.png") && fs::exists(stem + "_depth.png") && fs::exists(stem + "_label.png");
}

}  // namespace daf::formats
