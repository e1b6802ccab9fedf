#pragma once
// A split of rendered frames (daf/formats/frame_files.hpp) read into memory
// for training and evaluating the segmenter.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace daf::vision {

// A split's frames in memory.
struct FrameSet {
  int width = 0, height = 0;
  float fx = 0;                      // focal length, px, from frames.json's camera (0: unknown)
  std::size_t count = 0;
  std::vector<std::uint8_t> rgb;     // count * h * w * 3
  std::vector<float> depth;          // count * h * w, m
  std::vector<std::uint8_t> labels;  // count * h * w
};
// Throws std::runtime_error naming the file that is missing or unreadable.
FrameSet load_frames(const std::string& dir, const std::string& split);

}  // namespace daf::vision
