// The shipped segmenter's accuracy may not regress: on the first 150 frames
// of the test split (rendered here, as `dafctl frames` renders them), the
// figures the maps use stay within a margin of those its evaluation on the
// whole split reached (docs/eval/eval_seg_test.json, which names the very
// weights it measured). The margin covers the difference between 150 frames
// and 600: for the model shipped on 2026-12-24 (E), the 150 frames are
// 0.022 below the whole split in objectness IoU, 0.021 in top-1, and 0.007
// above in top-3 (for D, on 2026-12-21: 0.008, 0.011 and 0.003 below).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "daf/model/model_file.hpp"
#include "daf/model/torch_threads.hpp"
#include "daf/sim/frame_dataset.hpp"
#include "daf/vision/frame_set.hpp"
#include "daf/vision/seg_training.hpp"

namespace daf::vision {
namespace {

constexpr double kMargin = 0.05;

// The first 150 test frames of `frames_config`, segmented by the shipped
// model, against its evaluation `eval_json` on the whole split.
struct Measured {
  SegMetrics m;
  nlohmann::json reached;
};
Measured measure(const std::string& frames_config, const std::string& eval_json) {
  model::configure_torch(2);
  std::ifstream in(eval_json);
  EXPECT_TRUE(in) << eval_json;
  Measured out{{}, nlohmann::json::parse(in)};
  auto seg = Segmenter::load(DAF_MODELS_DIR "/seg");
  EXPECT_EQ(out.reached.value("weights", nlohmann::json()), seg.manifest.at("weights"))
      << eval_json << " measured other weights than models/seg: run dafctl eval-seg again";
  auto config = sim::FrameDatasetConfig::load(frames_config, DAF_SIM_CONFIG_DIR);
  config.counts = {{"test", 150}};
  const auto dir = (std::filesystem::temp_directory_path() / ("daf_seg_accuracy_" + std::to_string(::getpid()))).string();
  sim::FrameProgress progress;
  sim::generate_frames(config, dir, 2, progress);
  const auto frames = load_frames(dir, "test");
  std::filesystem::remove_all(dir);
  EXPECT_EQ(frames.count, 150u);
  out.m = evaluate_segmenter(seg, frames);
  return out;
}

// The benchmark's 300-pixel camera, a side that is not a multiple of the
// network's 8: unpadded, the whole split's background and furniture IoU
// fell to 0.86 and 0.59 (0.97 and 0.85 at 256, 280 and 304 px).
TEST(ShippedSegmenter, KeepsTheStuffAtTheBenchmarksThreeHundredPixels) {
  const auto [m, reached] = measure(DAF_SOURCE_DIR "/config/vision/frames_300.yaml", DAF_DOCS_DIR "/eval/eval_seg_test_300.json");
  EXPECT_GE(m.iou[static_cast<std::size_t>(kLabelBackground)], 0.93);
  EXPECT_GE(m.iou[static_cast<std::size_t>(kLabelFurniture)], 0.78);
  EXPECT_GE(m.objectness_iou, reached.at("objectness_iou").get<double>() - kMargin);
  EXPECT_GE(m.category_top1, reached.at("category_top1_given_object").get<double>() - kMargin);
  std::printf("first 150 test frames at 300 px: background IoU %.3f, furniture %.3f, objectness %.3f (whole split %.3f), top-1 %.3f (%.3f)\n",
              m.iou[static_cast<std::size_t>(kLabelBackground)], m.iou[static_cast<std::size_t>(kLabelFurniture)], m.objectness_iou,
              reached.at("objectness_iou").get<double>(), m.category_top1, reached.at("category_top1_given_object").get<double>());
}

TEST(ShippedSegmenter, StaysAsAccurateAsItsEvaluation) {
  const auto [m, reached] = measure(DAF_SOURCE_DIR "/config/vision/frames.yaml", DAF_DOCS_DIR "/eval/eval_seg_test.json");
  EXPECT_GE(m.objectness_iou, reached.at("objectness_iou").get<double>() - kMargin);
  EXPECT_GE(m.category_top1, reached.at("category_top1_given_object").get<double>() - kMargin);
  EXPECT_GE(m.category_top3, reached.at("category_top3_given_object").get<double>() - kMargin);
  std::printf("first 150 test frames: objectness IoU %.3f (whole split %.3f), top-1 %.3f (%.3f), top-3 %.3f (%.3f)\n",
              m.objectness_iou, reached.at("objectness_iou").get<double>(), m.category_top1,
              reached.at("category_top1_given_object").get<double>(), m.category_top3,
              reached.at("category_top3_given_object").get<double>());
}

}  // namespace
}  // namespace daf::vision
