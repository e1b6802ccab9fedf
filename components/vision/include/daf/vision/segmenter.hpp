#pragma once
// Semantic segmentation of RGB-D views: a compact fully convolutional
// network in LibTorch (the paper used a pre-trained Mask R-CNN; no weights
// can be downloaded here, so this one is trained on rendered frames).
// Input: RGB and depth at full resolution (4 channels). Encoder: three
// stride-2 3x3 convolutions (to 1/8) and a dilated context convolution;
// decoder: two 2x upsamplings with skip connections, a 1x1 classifier at
// 1/2 resolution, bilinear upsampling of the logits to full resolution.
// Classes: the frame labels (0 background, 1 furniture, 2 + c objects),
// either from one classifier over all 32 (`split_heads` false) or from two
// heads: background / furniture / object, and the category given an object.
// An optional second stage (object_classifier.hpp) classifies each object
// region as a whole and may call it no object.
#include <torch/torch.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "daf/model/model_file.hpp"
#include "daf/vision/labels.hpp"
#include "daf/vision/object_classifier.hpp"

namespace daf::vision {

struct SegConfig {
  std::vector<int> channels{16, 32, 64};  // at 1/2, 1/4, 1/8
  int decoder_channels = 32;              // at 1/4; the 1/2 stage uses channels[0]
  bool use_depth = true;
  float depth_scale = 5.0f;               // m: depth / scale - 0.5 is the input
  bool split_heads = false;               // the stuff head (3) and the category head (30)
};
nlohmann::json to_json(const SegConfig& c);
SegConfig seg_config_from_json(const nlohmann::json& j);

struct SegNetImpl : torch::nn::Module {
  explicit SegNetImpl(const SegConfig& c);
  // N x 4 x H x W -> N x classes x H x W logits, or at the classifier's own
  // 1/2 resolution (ceil(H/2) x ceil(W/2)) when `full_resolution` is false.
  torch::Tensor forward(const torch::Tensor& x, bool full_resolution = true);
  // Logits -> the probabilities of the kSegClasses frame labels, per pixel.
  torch::Tensor probabilities(const torch::Tensor& logits) const;
  bool split_heads = false;

  torch::nn::Sequential stem{nullptr}, down1{nullptr}, down2{nullptr}, context{nullptr};
  torch::nn::Sequential up1{nullptr}, up2{nullptr};
  torch::nn::Conv2d classifier{nullptr};
};
TORCH_MODULE(SegNet);

// Network input of a batch of frames: rgb N*H*W*3 bytes, depth N*H*W floats.
torch::Tensor seg_input(const std::uint8_t* rgb, const float* depth, int n, int height, int width, const SegConfig& c);

struct Segmentation {
  int width = 0, height = 0;         // of these planes
  int scale = 1;                     // frame pixels per pixel here, in each direction
  std::vector<std::uint8_t> labels;  // per pixel, as the frame labels: the most probable class
  std::vector<float> confidence;     // the most probable class's probability
  std::vector<float> object_prob;    // P(object): the sum over the 30 categories
  std::vector<float> category_prob;  // kNumCategories planes of H*W: P(category | object)
};

class Segmenter {
 public:
  explicit Segmenter(const SegConfig& config = {});
  // Throws model::ModelError naming the file and what does not match.
  static Segmenter load(const std::string& dir);
  void save(const std::string& dir) const;

  // `scale` 1: at the frame's resolution; 2: at the network's 1/2-resolution
  // classifier output, four times fewer pixels to turn into probabilities
  // (the maps sample every second pixel anyway). `fx`: the focal length in
  // pixels, for the object classifier's sizes in metres (0: a 90-degree view).
  Segmentation segment(const std::uint8_t* rgb, const float* depth, int width, int height, int scale = 1, float fx = 0);
  // The pixel network's logits of one frame (classes x h x w, at the frame's
  // resolution or its 1/2 by `scale`), the frame padded to a multiple of 8
  // on the way in and the output cropped back: what `segment` reads.
  torch::Tensor logits(const std::uint8_t* rgb, const float* depth, int width, int height, int scale = 1);

  bool has_classifier() const { return !classifier.is_empty(); }
  void set_classifier(const ClassifierConfig& c, ObjectClassifier net);

  SegConfig config;
  SegNet net;
  ClassifierConfig classifier_config;
  ObjectClassifier classifier{nullptr};
  bool use_classifier = true;  // false: the pixel network alone (an ablation)
  bool use_mask = true;        // false: a region's pixels as the pixel network drew them (an ablation)
  nlohmann::json manifest;
};

}  // namespace daf::vision
