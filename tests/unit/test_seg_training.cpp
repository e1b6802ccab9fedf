// The segmenter's training (seg_training.hpp) goes on where it stopped: a
// run interrupted after its first epoch and run again ends with the very
// weights of a run never interrupted (the shared Checkpoint restores the
// optimizer; each epoch draws its crops from a seed of its own).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <random>

#include "daf/model/torch_threads.hpp"
#include "daf/vision/seg_training.hpp"

namespace daf::vision {
namespace {

namespace fs = std::filesystem;

// Eight 32 x 32 frames of noise with blocks of a few labels.
FrameSet noise_frames() {
  FrameSet f;
  f.width = f.height = 32;
  f.count = 8;
  f.fx = 30;
  std::mt19937 rng(5);
  const std::size_t n = f.count * 32 * 32;
  f.rgb.resize(n * 3);
  f.depth.resize(n);
  f.labels.resize(n);
  for (auto& v : f.rgb) v = static_cast<std::uint8_t>(rng() % 256);
  for (std::size_t i = 0; i < n; ++i) {
    f.depth[i] = 0.5f + static_cast<float>(rng() % 350) / 100.0f;
    const std::size_t x = i % 32, y = (i / 32) % 32;
    f.labels[i] = static_cast<std::uint8_t>((x / 8 + y / 8) % 5);  // background, furniture, three categories
  }
  return f;
}

SegTrainConfig tiny() {
  SegTrainConfig c;
  c.model.channels = {4, 8, 8};
  c.model.decoder_channels = 8;
  c.epochs = 2;
  c.batch_size = 4;
  c.crop = 16;
  c.threads = 1;
  c.seed = 3;
  return c;
}

TEST(SegTraining, AnInterruptedRunResumesToTheWeightsOfAnUninterruptedOne) {
  model::configure_torch(1);
  const auto train = noise_frames();
  const FrameSet val;
  const fs::path dir = fs::temp_directory_path() / ("seg_training_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const Segmenter whole = train_segmenter(train, val, tiny(), (dir / "whole").string(), "noise");

  struct Stop {};
  SegTrainCallbacks stop_after_first;
  stop_after_first.epoch = [](int epoch, int, double, double, const SegMetrics&) {
    if (epoch == 1) throw Stop{};
  };
  EXPECT_THROW(train_segmenter(train, val, tiny(), (dir / "split").string(), "noise", stop_after_first), Stop);
  ASSERT_TRUE(fs::exists(dir / "split" / "checkpoint" / "state.json")) << "no checkpoint after the first epoch";
  int resumed_at = -1;
  SegTrainCallbacks watch;
  watch.resumed = [&](int next) { resumed_at = next; };
  const Segmenter split = train_segmenter(train, val, tiny(), (dir / "split").string(), "noise", watch);
  EXPECT_EQ(resumed_at, 1) << "the second run did not resume after epoch 1";
  EXPECT_FALSE(fs::exists(dir / "split" / "checkpoint")) << "the finished run left its checkpoint";

  const auto a = whole.net->parameters(), b = split.net->parameters();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(torch::equal(a[i], b[i])) << "parameter " << i << " differs";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace daf::vision
