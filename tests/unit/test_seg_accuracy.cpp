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

TEST(ShippedSegmenter, StaysAsAccurateAsItsEvaluation) {
  model::configure_torch(2);
  std::ifstream in(DAF_DOCS_DIR "/eval/eval_seg_test.json");
  ASSERT_TRUE(in) << DAF_DOCS_DIR "/eval/eval_seg_test.json";
  const auto reached = nlohmann::json::parse(in);
  auto seg = Segmenter::load(DAF_MODELS_DIR "/seg");
  ASSERT_EQ(reached.value("weights", nlohmann::json()), seg.manifest.at("weights"))
      << "eval_seg_test.json measured other weights than models/seg: run dafctl eval-seg again";

  auto config = sim::FrameDatasetConfig::load(DAF_SOURCE_DIR "/config/vision/frames.yaml", DAF_SIM_CONFIG_DIR);
  config.counts = {{"test", 150}};
  const auto dir = (std::filesystem::temp_directory_path() / ("daf_seg_accuracy_" + std::to_string(::getpid()))).string();
  sim::FrameProgress progress;
  sim::generate_frames(config, dir, 2, progress);
  const auto frames = load_frames(dir, "test");
  std::filesystem::remove_all(dir);
  ASSERT_EQ(frames.count, 150u);

  const auto m = evaluate_segmenter(seg, frames);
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
