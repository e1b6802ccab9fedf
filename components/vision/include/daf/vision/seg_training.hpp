#pragma once
// Training the segmenter on rendered frames: pixel-wise cross-entropy with
// class weights (inverse frequency to the power class_weight_power, so the
// small objects, a few hundred pixels among 65536, are not drowned by the
// floor), Adam with cosine decay, random crops and left-right flips, fixed
// seeds, a checkpoint after every epoch and resume from it. With split
// heads, the stuff head (background / furniture / object) and the category
// head (on object pixels only) each have class weights over their own
// classes; unweighted, the stuff head found 2 % of the object pixels
// (docs/vision.md). Then, optionally, the object classifier on the pixel
// network's own regions of the training frames (object_classifier.hpp), its
// temperature fitted on the validation regions. Evaluation: per-class IoU,
// what the maps use, reliability tables, and the detector model (the
// probability of detecting and categorising an object by range and size).
#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include "daf/config/config.hpp"
#include "daf/vision/frame_set.hpp"
#include "daf/vision/segmenter.hpp"

namespace daf::vision {

struct ClassifierTrainConfig {
  bool enabled = false;
  ClassifierConfig model;
  int epochs = 30;
  int batch_size = 128;
  double learning_rate = 2e-3;
  int copies = 2;  // of each training region: as found, then moved and resized at random
};

struct SegTrainConfig {
  SegConfig model;
  ClassifierTrainConfig classifier;
  int epochs = 20;
  int batch_size = 16;
  int crop = 128;                  // training crops (px); evaluation uses whole frames
  double learning_rate = 2e-3;
  double final_learning_rate_fraction = 0.05;
  double weight_decay = 1e-4;
  double class_weight_power = 0.5;
  std::uint64_t seed = 1;
  int threads = 0;                 // 0: every core
  static SegTrainConfig from(const config::Config& c);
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
  // Of the pixels wrongly called object, the share within 2 px of a true
  // object pixel: an object's rim drawn too wide, against false alarms.
  double false_object_near_share = 0;
  std::size_t frames = 0;
  // Reliability, in ten bins of the predicted probability: P(object) on all
  // pixels against the truth being an object; the top P(c | object) on the
  // true object pixels against it being the true category.
  struct Bin {
    std::uint64_t count = 0;
    double predicted = 0, observed = 0;  // sums; divided by count in to_json
  };
  std::array<Bin, 10> objectness_reliability{}, category_reliability{};
  // The detector model: true objects (8-connected pixels of one category)
  // by median range and by size in pixels; detected when at least half its
  // pixels have P(object) >= 0.5, categorised when, in addition, the mean
  // P(c | object) over those pixels ranks the truth first.
  static constexpr std::array<double, 5> kRangeEdges{1, 2, 3, 4, 1e9};        // m
  static constexpr std::array<double, 5> kSizeEdges{16, 64, 256, 1024, 1e18};  // pixels
  struct Detection {
    std::uint64_t objects = 0, detected = 0, categorised = 0;
  };
  std::array<std::array<Detection, 5>, 5> detection{};  // [range bin][size bin]
};
// Expected calibration error of a reliability table.
double calibration_error(const std::array<SegMetrics::Bin, 10>& bins);
SegMetrics evaluate_segmenter(Segmenter& s, const FrameSet& frames);
nlohmann::json to_json(const SegMetrics& m);

struct SegTrainCallbacks {
  std::function<void(int epoch, std::size_t batch, std::size_t batches, double loss)> batch;
  std::function<void(int epoch, int epochs, double seconds, double loss, const SegMetrics& val)> epoch;
  std::function<void(int next_epoch)> resumed;
  std::function<void(const char* split, std::size_t regions, const std::array<std::size_t, kRegionClasses>& per_class)> regions;
  std::function<void(int epoch, int epochs, double seconds, double loss, double val_accuracy)> classifier_epoch;
};

// Trains the segmenter's object classifier on the regions its pixel network
// finds in the training frames (the classifier then sees the regions it
// will be given), fits its temperature on the validation regions, and sets
// it on `seg`. Returns the history for the manifest.
nlohmann::json train_object_classifier(Segmenter& seg, const FrameSet& train, const FrameSet& val, const ClassifierTrainConfig& c,
                                       std::uint64_t seed, const SegTrainCallbacks& callbacks = {});

// Trains into out_dir (checkpoint/ while training); resumes from a
// checkpoint of the same config and data.
Segmenter train_segmenter(const FrameSet& train, const FrameSet& val, const SegTrainConfig& config, const std::string& out_dir,
                          const std::string& data_dir, const SegTrainCallbacks& callbacks = {});

}  // namespace daf::vision
