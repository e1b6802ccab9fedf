// The segmenter's outputs on a rendered view of a real test room, with the
// shipped model: probabilities that are distributions, the argmax labels
// consistent with them, and the 1/2-resolution output (what the vision
// mapper uses) agreeing with the full-resolution one where they overlap.
#include <gtest/gtest.h>

#include <cmath>

#include "daf/model/model_file.hpp"
#include "daf/model/torch_threads.hpp"
#include "daf/sim/agent_body.hpp"
#include "daf/sim/episode.hpp"
#include "daf/sim/rgbd_renderer.hpp"
#include "daf/vision/segmenter.hpp"

namespace daf::vision {
namespace {

// A view of the target of trial 12 in test kitchen 29 from 1.5 m.
sim::RgbdImage view_of_target() {
  const auto world = sim::EpisodeWorld::load(DAF_SIM_CONFIG_DIR, {"kitchen"});
  const auto scene = sim::make_scene(world.family("kitchen"), 29);
  const auto objects = sim::trial_objects(sim::sample_trial(scene, world.catalog, 12));
  const Eigen::Vector2d target = objects.front().position.head<2>();
  const sim::RgbdRenderer r(scene, objects, sim::scene_look(scene));
  sim::CameraModel camera;
  for (int k = 0; k < 24; ++k) {
    const double a = k * M_PI / 12;
    const Eigen::Vector2d at = target - 1.5 * Eigen::Vector2d(std::cos(a), std::sin(a));
    if (sim::position_free(scene, at, 0.3)) return r.render(camera, sim::camera_pose(camera, {at.x(), at.y(), a}));
  }
  ADD_FAILURE() << "no free place 1.5 m from the target";
  return {};
}

struct Fixture : ::testing::Test {
  static void SetUpTestSuite() { model::configure_torch(1); }
  Segmenter seg = Segmenter::load(DAF_MODELS_DIR "/seg");
  sim::RgbdImage img = view_of_target();
};

TEST_F(Fixture, ProbabilitiesAreDistributionsAndLabelsTheirArgmax) {
  ASSERT_GT(img.count(1), 20u);  // the target is in view
  const auto s = seg.segment(img.rgb.data(), img.depth.data(), img.width, img.height);
  ASSERT_EQ(s.width, img.width);
  ASSERT_EQ(s.scale, 1);
  const std::size_t px = static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height);
  ASSERT_EQ(s.object_prob.size(), px);
  ASSERT_EQ(s.category_prob.size(), px * kNumCategories);
  for (std::size_t p = 0; p < px; p += 7) {
    ASSERT_GE(s.object_prob[p], 0.0f);
    ASSERT_LE(s.object_prob[p], 1.0f + 1e-5f);
    double sum = 0, best = 0;
    for (int c = 0; c < kNumCategories; ++c) {
      const float q = s.category_prob[static_cast<std::size_t>(c) * px + p];
      sum += q;
      best = std::max(best, static_cast<double>(q));
    }
    ASSERT_NEAR(sum, 1.0, 1e-4) << "pixel " << p;
    // An object label wins over background and furniture: its probability is
    // P(object) * P(c | object), and it must be the largest of all 32.
    if (s.labels[p] >= kLabelFirstCategory) {
      const float q = s.category_prob[static_cast<std::size_t>(s.labels[p] - kLabelFirstCategory) * px + p];
      EXPECT_FLOAT_EQ(static_cast<float>(q), static_cast<float>(best));
      EXPECT_NEAR(s.confidence[p], s.object_prob[p] * q, 1e-4);
    } else {
      EXPECT_GE(s.confidence[p] + 1e-5f, 1.0f - s.object_prob[p] - s.confidence[p]);  // the larger of the two others
    }
  }
}

// segment() reads the split heads' logits plane by plane; the reference is
// the network's own probabilities() (LibTorch's softmax over the channels,
// P(object) times P(category | object) per label), summed and divided here.
TEST_F(Fixture, PlaneByPlaneAnswerEqualsTheNetworksProbabilities) {
  ASSERT_TRUE(seg.net->split_heads);
  seg.use_classifier = false;
  for (int scale : {1, 2}) {
    const auto s = seg.segment(img.rgb.data(), img.depth.data(), img.width, img.height, scale);
    torch::NoGradGuard no_grad;
    const auto p = seg.net->probabilities(seg.logits(img.rgb.data(), img.depth.data(), img.width, img.height, scale).unsqueeze(0))[0].contiguous();
    const std::size_t px = static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height);
    ASSERT_EQ(static_cast<std::size_t>(p.numel()), px * kSegClasses);
    const float* q = p.data_ptr<float>();
    std::size_t near_ties = 0;
    for (std::size_t i = 0; i < px; ++i) {
      float object = 0, top = q[i];
      int label = 0;
      for (int k = 1; k < kSegClasses; ++k)
        if (q[k * px + i] > top) top = q[k * px + i], label = k;
      for (int k = kLabelFirstCategory; k < kSegClasses; ++k) object += q[k * px + i];
      ASSERT_NEAR(s.object_prob[i], object, 1e-5) << "pixel " << i;
      for (int c = 0; c < kNumCategories && object > 1e-30f; ++c)  // below, the reference's products underflow
        ASSERT_NEAR(s.category_prob[c * px + i], q[(kLabelFirstCategory + c) * px + i] / std::max(object, 1e-12f), 2e-4) << "pixel " << i;
      ASSERT_NEAR(s.confidence[i], top, 1e-5) << "pixel " << i;
      if (s.labels[i] != label) {
        ++near_ties;
        EXPECT_NEAR(q[s.labels[i] * px + i], top, 1e-5) << "pixel " << i << ": label " << int(s.labels[i]) << " against " << label;
      }
    }
    EXPECT_LE(near_ties, px / 10000) << "scale " << scale;
  }
}

TEST_F(Fixture, HalfResolutionAgreesWithFullResolution) {
  const auto full = seg.segment(img.rgb.data(), img.depth.data(), img.width, img.height, 1);
  const auto half = seg.segment(img.rgb.data(), img.depth.data(), img.width, img.height, 2);
  ASSERT_EQ(half.scale, 2);
  ASSERT_EQ(half.width, (img.width + 1) / 2);
  ASSERT_EQ(half.height, (img.height + 1) / 2);
  // Full-resolution logits are the half-resolution ones upsampled
  // bilinearly, so objectness decisions agree at nearly every pixel.
  std::size_t agree = 0, n = 0;
  for (int v = 0; v < img.height; v += 2)
    for (int u = 0; u < img.width; u += 2, ++n) {
      const bool a = full.object_prob[static_cast<std::size_t>(v * img.width + u)] >= 0.5f;
      const bool b = half.object_prob[static_cast<std::size_t>((v / 2) * half.width + u / 2)] >= 0.5f;
      agree += a == b;
    }
  EXPECT_GE(static_cast<double>(agree) / static_cast<double>(n), 0.97);
  EXPECT_THROW(seg.segment(img.rgb.data(), img.depth.data(), img.width, img.height, 3), std::invalid_argument);
}

TEST(Segmenter, ACorruptModelIsRefusedNamingTheFile) {
  EXPECT_THROW(
      {
        try {
          Segmenter::load("/nonexistent/seg");
        } catch (const model::ModelError& e) {
          EXPECT_NE(std::string(e.what()).find("/nonexistent/seg"), std::string::npos) << e.what();
          throw;
        }
      },
      model::ModelError);
}

}  // namespace
}  // namespace daf::vision
