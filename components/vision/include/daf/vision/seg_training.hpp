#pragma once
// Training the segmenter on rendered frames: pixel-wise cross-entropy with
// class weights (inverse frequency to the power class_weight_power, so the
// small objects, a few hundred pixels among 65536, are not drowned by the
// floor), Adam with cosine decay, random crops and left-right flips, fixed
// seeds, a checkpoint after every epoch and resume from it. Evaluation:
// per-class IoU and their mean over the classes present.
#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include "daf/runtime/config.hpp"
#include "daf/vision/frame_set.hpp"
#include "daf/vision/segmenter.hpp"

namespace daf::vision {

struct SegTrainConfig {
  SegConfig model;
  int epochs = 20;
  int batch_size = 16;
  int crop = 128;                  // training crops (px); evaluation uses whole frames
  double learning_rate = 2e-3;
  double final_learning_rate_fraction = 0.05;
  double weight_decay = 1e-4;
  double class_weight_power = 0.5;
  std::uint64_t seed = 1;
  int threads = 0;                 // 0: every core
  static SegTrainConfig from(const runtime::Config& c);
  nlohmann::json to_json() const;
};

struct SegMetrics {
  std::array<double, kSegClasses> iou{};
  std::array<std::uint64_t, kSegClasses> support{};  // true pixels per class
  double mean_iou = 0;        // over classes with support
  double mean_object_iou = 0; // over the object categories with support
  double pixel_accuracy = 0;
  double any_object_iou = 0;  // objects against the rest, categories ignored: detection
  // What the maps use (top_down_map.hpp): a pixel is an object when
  // P(object) >= 0.5, and its category distribution is P(c | object).
  double objectness_iou = 0, object_recall = 0, object_precision = 0;
  double category_top1 = 0, category_top3 = 0;  // on the true object pixels, from P(c | object)
  std::size_t frames = 0;
};
SegMetrics evaluate_segmenter(Segmenter& s, const FrameSet& frames);
nlohmann::json to_json(const SegMetrics& m);

struct SegTrainCallbacks {
  std::function<void(int epoch, std::size_t batch, std::size_t batches, double loss)> batch;
  std::function<void(int epoch, int epochs, double seconds, double loss, const SegMetrics& val)> epoch;
  std::function<void(int next_epoch)> resumed;
};

// Trains into out_dir (checkpoint/ while training); resumes from a
// checkpoint of the same config and data.
Segmenter train_segmenter(const FrameSet& train, const FrameSet& val, const SegTrainConfig& config, const std::string& out_dir,
                          const std::string& data_dir, const SegTrainCallbacks& callbacks = {});

}  // namespace daf::vision
