#pragma once
// The second stage of segmentation: each connected region of object pixels
// (P(object) >= 0.5 in the pixel network's output) is classified as a whole,
// as the region heads of two-stage detectors (Mask R-CNN) do. A region shows
// what one pixel cannot: its whole outline and, with depth, its size in
// metres, which tells a cup from a candle of the same colour. It can also
// say that a region is no object at all (a floor seam, a furniture edge).
#include <torch/torch.h>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "daf/vision/labels.hpp"

namespace daf::vision {

constexpr int kNoObject = kNumCategories;              // the classifier's last class
constexpr int kRegionClasses = kNumCategories + 1;     // the categories and "no object"
constexpr int kRegionChannels = 5;                  // RGB, depth about the region's, the region's mask
constexpr int kRegionScalars = 5;                   // sizes in metres, depth, pixel count

struct ClassifierConfig {
  int crop = 32;                        // px of the resampled window
  std::vector<int> channels{16, 32, 64};
  int hidden = 64;
  float margin = 0.5f;                  // the window is the box grown by this fraction of its side, each side
  float temperature = 1.0f;             // logits / T; fitted on the validation regions
  int mask_channels = 0;                // the mask head's width at 1/2 of the crop (half of it at the crop); 0: none
};
nlohmann::json to_json(const ClassifierConfig& c);
ClassifierConfig classifier_config_from_json(const nlohmann::json& j);

// 8-connected object pixels of a segmentation plane (w x h at `scale` frame
// pixels per pixel), with their box in frame pixels and median depth.
struct ObjectRegion {
  std::vector<std::size_t> pixels;  // indices into the plane
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // inclusive box, frame pixels
  float depth = 0;                   // m; regions without a depth return are not listed
};
std::vector<ObjectRegion> object_regions(const std::vector<float>& object_prob, int width, int height, int scale,
                                         const float* depth, int frame_width, float threshold = 0.5f);

// A frame as the classifier reads it: RGB bytes and depth in metres at full
// resolution, and the focal length in pixels (for sizes in metres).
struct FrameView {
  const std::uint8_t* rgb;
  const float* depth;
  int width, height;
  float fx;
};

// The square of frame pixels a region's crop is resampled from: centre and
// side in frame pixels. Crop pixel (u, v) reads frame pixel `frame_x(u)`,
// `frame_y(v)`; frame pixel (x, y) falls in crop pixel `crop_u(x)`, `crop_v(y)`.
// With `jitter`, the window is moved and resized at random (training).
struct RegionWindow {
  float cx = 0, cy = 0, side = 0;
  int n = 0;  // crop pixels per side
  RegionWindow(const ObjectRegion& r, const ClassifierConfig& c, std::mt19937_64* jitter = nullptr);
  int frame_x(int u) const { return sample(cx, u); }
  int frame_y(int v) const { return sample(cy, v); }
  int crop_u(int x) const { return crop_of(cx, x); }
  int crop_v(int y) const { return crop_of(cy, y); }

 private:
  int sample(float centre, int k) const;
  int crop_of(float centre, int x) const;
};

// The mask head's target for one region: 1 where the crop's frame pixel is
// labelled `label` (a frame label), 0 elsewhere and outside the frame.
void region_mask_target(const RegionWindow& w, const std::uint8_t* labels, int frame_width, int frame_height, int label,
                        std::uint8_t* target);

// Writes one region's inputs: crop x crop x kRegionChannels floats (channel
// planes) and kRegionScalars floats. `region_id` marks the region's pixels in
// a plane of ids (w x h at `scale`, -1 elsewhere) for the mask channel; the
// crop is resampled from the window `w` (moved and resized at random in
// training: RegionWindow's `jitter`).
void region_input(const FrameView& f, const ObjectRegion& r, const RegionWindow& w, int id, const std::vector<int>& region_id,
                  int plane_width, int scale, float* crop, float* scalars);

struct ObjectClassifierImpl : torch::nn::Module {
  explicit ObjectClassifierImpl(const ClassifierConfig& c);
  // N x 5 x crop x crop, N x 5 -> N x kRegionClasses logits.
  torch::Tensor forward(const torch::Tensor& crops, const torch::Tensor& scalars);
  // The logits, and the mask logits (M x crop x crop) of the rows `mask_rows`
  // (M indices) when the model has a mask head and `mask_rows` is defined.
  std::pair<torch::Tensor, torch::Tensor> forward_with_mask(const torch::Tensor& crops, const torch::Tensor& scalars,
                                                            const torch::Tensor& mask_rows);
  // The same in steps, so that the mask rows can be chosen by the logits:
  // the features with the mask head's skips, the logits, the masks.
  struct Features {
    torch::Tensor pooled, at_crop, at_half, at_quarter;
  };
  Features features_of(const torch::Tensor& crops);
  torch::Tensor logits(const Features& f, const torch::Tensor& scalars);
  torch::Tensor mask_logits(const Features& f, const torch::Tensor& rows);
  bool has_mask() const { return !mask_out.is_empty(); }
  torch::nn::Sequential features{nullptr};
  torch::nn::Sequential head{nullptr};
  torch::nn::Sequential mask_up1{nullptr}, mask_up2{nullptr};
  torch::nn::Conv2d mask_out{nullptr};
};
TORCH_MODULE(ObjectClassifier);

}  // namespace daf::vision
