#pragma once
// The stack's messages converted to Foxglove's published schemas
// (https://docs.foxglove.dev/docs/sdk/schemas), JSON-encoded, so Foxglove's
// and Lichtblick's panels draw them: the camera as foxglove.RawImage, the
// maps and the loss map / belief as foxglove.Grid, the agent's pose as
// foxglove.FrameTransform, its path, the object candidates and the sound's
// estimate or the true object as foxglove.SceneUpdate. Frames: "world" (the
// maps' frame), "base_link" (the agent), "camera". No DDS here.
#include <cstdint>
#include <string>
#include <vector>

#include <daf_msgs/Maps.h>
#include <daf_msgs/Pose2D.h>
#include <daf_msgs/RgbdFrame.h>
#include <daf_msgs/SoundInference.h>

namespace daf::foxglove {

// The JSON Schema of a schema named here ("foxglove.Grid", ...), for the channel's advertisement.
std::string json_schema(const std::string& name);

std::string raw_image(const daf_msgs::RgbdFrame& m);        // foxglove.RawImage, rgb8
std::string camera_transform(const daf_msgs::RgbdFrame& m);  // foxglove.FrameTransform world -> camera
std::string grid(const daf_msgs::OccupancyGrid& m);          // foxglove.Grid: occupancy (uint8), confidence (float32)
std::string grid(const daf_msgs::SemanticGrid& m);           // foxglove.Grid: category (uint8), confidence (float32)
std::string grid(const daf_msgs::LossMap& m);                // foxglove.Grid: loss (float32)[, probability (float32)]
std::string frame_transform(const daf_msgs::Pose2D& m);      // foxglove.FrameTransform world -> base_link
std::string scene(const daf_msgs::ObjectCandidates& m);      // foxglove.SceneUpdate: a cube and a label per candidate
std::string scene(const daf_msgs::SoundInference& m);        // foxglove.SceneUpdate: a sphere at its world position

// The agent's path over an episode, as a line strip (foxglove.SceneUpdate);
// a new episode starts a new path.
class PathView {
 public:
  std::string add(const daf_msgs::Pose2D& m);

 private:
  std::uint64_t episode_ = ~std::uint64_t{0};
  std::vector<std::pair<double, double>> points_;
};

std::string base64(const std::uint8_t* data, std::size_t size);
void append_base64(std::string& out, const std::uint8_t* data, std::size_t size);

}  // namespace daf::foxglove
