#pragma once
// The stack's messages converted to Foxglove's published schemas
// (https://docs.foxglove.dev/docs/sdk/schemas), so Foxglove's and
// Lichtblick's panels draw them: the camera as foxglove::RawImage and the
// maps and the loss map / belief as foxglove::Grid, in CDR with Foxglove's
// OMG IDL (the bulk of what a viewer takes: no base64, no JSON to parse);
// the small ones JSON-encoded: the agent's pose as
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

// The JSON Schema of a JSON view's schema ("foxglove.SceneUpdate", ...), for the channel's advertisement.
std::string json_schema(const std::string& name);
// The OMG IDL of a CDR view's schema ("foxglove::RawImage", "foxglove::Grid"), every type it uses included.
std::string omgidl_schema(const std::string& name);

std::string raw_image(const daf_msgs::RgbdFrame& m);        // CDR foxglove::RawImage, rgb8
std::string camera_transform(const daf_msgs::RgbdFrame& m);  // foxglove.FrameTransform world -> camera
std::string grid(const daf_msgs::OccupancyGrid& m);          // CDR foxglove::Grid: occupancy, confidence (uint8, 255 for 1)
std::string grid(const daf_msgs::SemanticGrid& m);           // CDR foxglove::Grid: category, confidence (uint8, 255 for 1)
std::string grid(const daf_msgs::LossMap& m);                // CDR foxglove::Grid: loss (float32)[, probability (float32)]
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

}  // namespace daf::foxglove
