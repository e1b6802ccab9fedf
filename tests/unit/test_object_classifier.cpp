// The segmenter's second stage (object_classifier.hpp) against hand-worked
// cases: regions as 8-connected components with their box and median depth,
// the inputs (mask, relative depth, sizes in metres), the split heads'
// probabilities, what a classifier's answer does to a region's pixels, and
// a mask head that learns which pixels of its window are the object.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <random>

#include <unistd.h>

#include "daf/model/torch_threads.hpp"
#include "daf/vision/seg_training.hpp"
#include "daf/vision/segmenter.hpp"

namespace daf::vision {
namespace {

TEST(ObjectRegions, AreEightConnectedWithBoxAndMedianDepth) {
  const int w = 8, h = 6, scale = 2, fw = 16, fh = 12;
  std::vector<float> object(static_cast<std::size_t>(w * h), 0.1f);
  std::vector<float> depth(static_cast<std::size_t>(fw * fh), 2.0f);
  const auto at = [&](int x, int y) -> float& { return object[static_cast<std::size_t>(y * w + x)]; };
  at(1, 1) = at(2, 2) = 0.9f;  // touching by a corner: one region
  at(6, 4) = at(6, 5) = 0.6f;
  at(4, 0) = 0.7f;             // no depth return under it: not listed
  depth[static_cast<std::size_t>(0 * fw + 8)] = 0;
  depth[static_cast<std::size_t>(4 * fw + 4)] = 1.0f;  // under (2, 2)
  depth[static_cast<std::size_t>(8 * fw + 12)] = 3.0f; // under (6, 4)
  const auto r = object_regions(object, w, h, scale, depth.data(), fw);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].pixels.size(), 2u);
  EXPECT_EQ(r[0].x0, 2);
  EXPECT_EQ(r[0].y0, 2);
  EXPECT_EQ(r[0].x1, 5);
  EXPECT_EQ(r[0].y1, 5);
  EXPECT_FLOAT_EQ(r[0].depth, 2.0f);  // the upper median of {2, 1}
  EXPECT_EQ(r[1].x0, 12);
  EXPECT_EQ(r[1].y0, 8);
  EXPECT_EQ(r[1].x1, 13);
  EXPECT_EQ(r[1].y1, 11);
  EXPECT_FLOAT_EQ(r[1].depth, 3.0f);
}

TEST(RegionInput, CarriesTheMaskReliefAndSizesInMetres) {
  const int fw = 64, fh = 64;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(fw * fh * 3), 128);
  std::vector<float> depth(static_cast<std::size_t>(fw * fh), 2.5f);
  std::vector<float> object(static_cast<std::size_t>(fw * fh), 0);
  for (int y = 30; y < 36; ++y)
    for (int x = 27; x < 37; ++x) {  // 10 x 6 px at 2 m
      object[static_cast<std::size_t>(y * fw + x)] = 1;
      depth[static_cast<std::size_t>(y * fw + x)] = 2.0f;
    }
  const auto regions = object_regions(object, fw, fh, 1, depth.data(), fw);
  ASSERT_EQ(regions.size(), 1u);
  std::vector<int> id(object.size(), -1);
  for (auto p : regions[0].pixels) id[p] = 0;
  ClassifierConfig c;  // 32 px crop, margin 0.5: a 20 px window
  const FrameView f{rgb.data(), depth.data(), fw, fh, 32.0f};
  std::vector<float> crop(static_cast<std::size_t>(kRegionChannels * c.crop * c.crop)), s(kRegionScalars);
  region_input(f, regions[0], RegionWindow(regions[0], c), 0, id, fw, 1, crop.data(), s.data());
  const auto plane = static_cast<std::size_t>(c.crop * c.crop);
  const auto px = [&](int channel, int u, int v) { return crop[static_cast<std::size_t>(channel) * plane + static_cast<std::size_t>(v * c.crop + u)]; };
  EXPECT_FLOAT_EQ(px(4, 16, 16), 1.0f);  // the centre is the region
  EXPECT_FLOAT_EQ(px(4, 0, 0), 0.0f);    // the corner is the floor around it
  EXPECT_FLOAT_EQ(px(3, 16, 16), 0.0f);  // at the region's depth
  EXPECT_FLOAT_EQ(px(3, 0, 0), 2.0f);    // 0.5 m behind it, in 0.25 m units
  EXPECT_NEAR(px(0, 5, 5), 128 / 255.0f - 0.5f, 1e-6);
  // 2 m / 32 px = 1/16 m per pixel: 0.625 m x 0.375 m, 60 px = 0.234 m^2.
  EXPECT_NEAR(s[0], std::log(0.625 / 0.1), 1e-5);
  EXPECT_NEAR(s[1], std::log(0.375 / 0.1), 1e-5);
  EXPECT_NEAR(s[2], 0.5 * std::log(60.0 / 256.0 / 0.01), 1e-5);
  EXPECT_NEAR(s[3], 2.0 / 5.0 - 0.5, 1e-6);
  EXPECT_NEAR(s[4], std::log(60.0) / 5.0, 1e-5);
}

// A 10 x 6 px box at (27..36, 11..16): side 10 * 2 = 20 px about its centre
// (32, 14); crop pixel u reads floor(32 + (u + 0.5) * 20 / 32 - 10).
TEST(RegionWindow, MapsCropPixelsToFramePixelsAndBack) {
  ObjectRegion r;
  r.x0 = 27, r.x1 = 36, r.y0 = 11, r.y1 = 16;
  const RegionWindow w(r, ClassifierConfig{});
  EXPECT_FLOAT_EQ(w.side, 20.0f);
  EXPECT_EQ(w.frame_x(0), 22);   // floor(22.3125)
  EXPECT_EQ(w.frame_x(31), 41);  // floor(41.6875)
  EXPECT_EQ(w.frame_y(16), 14);  // floor(14.3125)
  for (int u = 0; u < 32; ++u) EXPECT_EQ(w.frame_x(w.crop_u(w.frame_x(u))), w.frame_x(u)) << "crop pixel " << u;
  EXPECT_EQ(w.crop_u(21), -1);  // left of the window
  EXPECT_EQ(w.crop_u(42), 32);  // right of it
  // The mask target: the box's label inside, nothing outside the frame.
  const int fw = 40, fh = 20;
  std::vector<std::uint8_t> labels(static_cast<std::size_t>(fw * fh), 0);
  for (int y = r.y0; y <= r.y1; ++y)
    for (int x = r.x0; x <= std::min(r.x1, fw - 1); ++x) labels[static_cast<std::size_t>(y * fw + x)] = kLabelFirstCategory + 4;
  std::vector<std::uint8_t> target(32 * 32);
  region_mask_target(w, labels.data(), fw, fh, kLabelFirstCategory + 4, target.data());
  EXPECT_EQ(target[16 * 32 + 16], 1);  // frame (32, 14)
  EXPECT_EQ(target[16 * 32 + 2], 0);   // frame (23, 14): floor
  EXPECT_EQ(target[16 * 32 + 31], 0);  // frame (41, 14): outside the 40 px frame
  std::size_t ones = 0;
  for (auto t : target) ones += t;
  // Rows 11..16 are crop rows 7..16 (10 rows); columns 27..36, 12..27 (16 columns).
  EXPECT_EQ(ones, 10u * 16u);
}

TEST(SplitHeads, GiveTheObjectShareTimesTheCategoryDistribution) {
  SegConfig c;
  c.split_heads = true;
  SegNet net(c);
  torch::manual_seed(3);
  const auto logits = torch::randn({2, 3 + kNumCategories, 4, 5});
  const auto p = net->probabilities(logits);
  ASSERT_EQ(p.size(1), kSegClasses);
  EXPECT_TRUE(torch::allclose(p.sum(1), torch::ones({2, 4, 5}), 1e-5, 1e-5));
  // By hand at one pixel.
  const auto l = logits.index({1, torch::indexing::Slice(), 2, 3});
  const auto stuff = torch::softmax(l.narrow(0, 0, 3), 0), category = torch::softmax(l.narrow(0, 3, kNumCategories), 0);
  const auto q = p.index({1, torch::indexing::Slice(), 2, 3});
  EXPECT_NEAR(q[0].item<float>(), stuff[0].item<float>(), 1e-6);
  EXPECT_NEAR(q[1].item<float>(), stuff[1].item<float>(), 1e-6);
  for (int k = 0; k < kNumCategories; ++k)
    EXPECT_NEAR(q[kLabelFirstCategory + k].item<float>(), stuff[2].item<float>() * category[k].item<float>(), 1e-6);
}

// A segmenter whose pixel network calls every pixel an object (P = e^5 / (2 + e^5)).
Segmenter all_object_segmenter() {
  SegConfig c;
  c.split_heads = true;
  Segmenter s(c);
  torch::NoGradGuard no_grad;
  s.net->classifier->weight.zero_();
  s.net->classifier->bias.zero_();
  s.net->classifier->bias[2] = 5;
  return s;
}

// ... with an object classifier whose only answer is `answer` (a bias of 20),
// and with a mask head whose only answer is sigmoid(mask_bias).
Segmenter fixed_segmenter(int answer, std::optional<float> mask_bias = std::nullopt) {
  Segmenter s = all_object_segmenter();
  torch::NoGradGuard no_grad;
  ClassifierConfig cc;
  if (mask_bias) cc.mask_channels = 4;
  ObjectClassifier k(cc);
  auto last = k->head->ptr<torch::nn::LinearImpl>(2);
  last->weight.zero_();
  last->bias.zero_();
  last->bias[answer] = 20;
  if (mask_bias) {
    k->mask_out->weight.zero_();
    k->mask_out->bias.fill_(*mask_bias);
  }
  s.set_classifier(cc, k);
  return s;
}

struct Flat : ::testing::Test {
  static void SetUpTestSuite() { model::configure_torch(1); }
  static constexpr int kSide = 32;
  std::vector<std::uint8_t> rgb = std::vector<std::uint8_t>(kSide * kSide * 3, 90);
  std::vector<float> depth = std::vector<float>(kSide * kSide, 1.5f);
};

TEST_F(Flat, NoObjectFromTheClassifierClearsTheRegion) {
  auto s = fixed_segmenter(kNoObject);
  s.use_classifier = false;
  const auto alone = s.segment(rgb.data(), depth.data(), kSide, kSide, 2);
  EXPECT_NEAR(alone.object_prob[0], std::exp(5.0) / (2 + std::exp(5.0)), 1e-5);
  s.use_classifier = true;
  const auto both = s.segment(rgb.data(), depth.data(), kSide, kSide, 2);
  for (std::size_t p = 0; p < both.object_prob.size(); ++p) {
    ASSERT_LT(both.object_prob[p], 1e-6f);
    ASSERT_LT(both.labels[p], kLabelFirstCategory);
    ASSERT_NEAR(both.confidence[p], 0.5f, 1e-5);  // background and furniture split as the pixel network split them
  }
}

TEST_F(Flat, ACategoryFromTheClassifierRelabelsTheRegion) {
  auto s = fixed_segmenter(7);
  const auto out = s.segment(rgb.data(), depth.data(), kSide, kSide, 1);
  const auto px = static_cast<std::size_t>(kSide * kSide);
  for (std::size_t p = 0; p < px; ++p) {
    ASSERT_GT(out.object_prob[p], 1 - 1e-6f);
    ASSERT_GT(out.category_prob[7 * px + p], 1 - 1e-6f);
    ASSERT_EQ(out.labels[p], kLabelFirstCategory + 7);
  }
}

// P(object) = (1 - P(no object)) * m at each pixel of the window, the
// categories scaled alike, the rest split as the pixel network split it.
TEST_F(Flat, TheMaskScalesTheRegionsAnswerPixelByPixel) {
  const auto px = static_cast<std::size_t>(kSide * kSide);
  for (const float bias : {20.0f, 0.0f, -20.0f}) {
    auto s = fixed_segmenter(7, bias);
    const float m = 1 / (1 + std::exp(-bias));
    const auto out = s.segment(rgb.data(), depth.data(), kSide, kSide, 1);
    for (std::size_t p = 0; p < px; ++p) {
      ASSERT_NEAR(out.object_prob[p], m, 1e-5) << "mask bias " << bias;
      if (m > 1e-6f) {
        ASSERT_NEAR(out.category_prob[7 * px + p], 1.0f, 1e-5);
      }
      ASSERT_EQ(out.labels[p], m > 0.4f ? kLabelFirstCategory + 7 : 0) << "mask bias " << bias;  // background before furniture on ties
      ASSERT_NEAR(out.confidence[p], m > 0.4f ? m : 0.5f * (1 - m), 1e-5);
    }
    s.use_mask = false;  // the region's pixels as drawn: all of them the object
    const auto unmasked = s.segment(rgb.data(), depth.data(), kSide, kSide, 1);
    for (std::size_t p = 0; p < px; ++p) ASSERT_GT(unmasked.object_prob[p], 1 - 1e-6f);
  }
}

// Trained end to end (train_object_classifier): the pixel network calls the
// whole frame one object; an 18 x 18 red square on a grey floor is the
// truth. The mask head must learn to keep the square and drop the rest.
TEST(MaskHead, LearnsWhichPixelsOfTheWindowAreTheObject) {
  model::configure_torch(1);
  torch::manual_seed(1);
  constexpr int kSide = 32, kSquare = 18;
  const auto frames = [&](std::size_t count, std::uint32_t seed) {
    FrameSet f;
    f.width = f.height = kSide;
    f.fx = 16;
    f.count = count;
    const auto px = static_cast<std::size_t>(kSide * kSide);
    f.rgb.assign(count * px * 3, 90);
    f.depth.assign(count * px, 1.5f);
    f.labels.assign(count * px, 0);
    std::mt19937 rng(seed);
    for (std::size_t i = 0; i < count; ++i) {
      const int x0 = static_cast<int>(rng() % (kSide - kSquare + 1)), y0 = static_cast<int>(rng() % (kSide - kSquare + 1));
      for (int y = y0; y < y0 + kSquare; ++y)
        for (int x = x0; x < x0 + kSquare; ++x) {
          const auto p = i * px + static_cast<std::size_t>(y * kSide + x);
          f.rgb[p * 3] = 200, f.rgb[p * 3 + 1] = 40, f.rgb[p * 3 + 2] = 40;
          f.depth[p] = 1.4f;
          f.labels[p] = kLabelFirstCategory + 7;
        }
    }
    return f;
  };
  const auto train = frames(96, 2), val = frames(8, 3), test = frames(1, 4);
  Segmenter s = all_object_segmenter();
  ClassifierTrainConfig c;
  c.enabled = true;
  c.model.channels = {8, 16, 16};
  c.model.hidden = 16;
  c.model.mask_channels = 8;
  c.epochs = 20;
  c.batch_size = 16;
  c.learning_rate = 5e-3;
  c.copies = 1;
  train_object_classifier(s, train, val, c, 1);
  ASSERT_TRUE(s.classifier->has_mask());
  const auto iou = [&](bool mask) {
    s.use_mask = mask;
    const auto out = s.segment(test.rgb.data(), test.depth.data(), kSide, kSide, 1, test.fx);
    std::size_t both = 0, either = 0;
    for (std::size_t p = 0; p < out.object_prob.size(); ++p) {
      const bool truth = test.labels[p] >= kLabelFirstCategory, said = out.object_prob[p] >= 0.5f;
      both += truth && said, either += truth || said;
    }
    return static_cast<double>(both) / static_cast<double>(either);
  };
  EXPECT_NEAR(iou(false), kSquare * kSquare / double(kSide * kSide), 1e-9);  // the whole frame said object
  EXPECT_GT(iou(true), 0.85);
}

TEST_F(Flat, SaveAndLoadKeepTheClassifier) {
  auto s = fixed_segmenter(7);
  const auto dir = (std::filesystem::temp_directory_path() / ("daf_seg_" + std::to_string(::getpid()))).string();
  s.save(dir);
  auto back = Segmenter::load(dir);
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(back.has_classifier());
  EXPECT_TRUE(back.config.split_heads);
  const auto a = s.segment(rgb.data(), depth.data(), kSide, kSide, 2), b = back.segment(rgb.data(), depth.data(), kSide, kSide, 2);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.category_prob, b.category_prob);
}

// The segmenter pads the regions of a view to batches of one size (so that
// LibTorch keeps kernels for one shape only: docs/performance.md, "Soak"):
// that must not change any region's answer. A trained-looking network
// (random weights, batch-norm statistics of its own) in eval mode answers a
// region alike alone, among others, or beside zero padding.
TEST(ObjectClassifier, ARegionsAnswerDoesNotDependOnItsBatch) {
  model::configure_torch(1);
  torch::manual_seed(3);
  ClassifierConfig cc;
  ObjectClassifier k(cc);
  torch::NoGradGuard no_grad;
  k->train();
  (void)k->forward(torch::randn({16, kRegionChannels, cc.crop, cc.crop}), torch::randn({16, kRegionScalars}));  // running statistics
  k->eval();
  const auto crops = torch::randn({3, kRegionChannels, cc.crop, cc.crop});
  const auto scalars = torch::randn({3, kRegionScalars});
  const auto together = k->forward(crops, scalars);
  auto padded_crops = torch::zeros({8, kRegionChannels, cc.crop, cc.crop});
  auto padded_scalars = torch::zeros({8, kRegionScalars});
  padded_crops.narrow(0, 0, 3).copy_(crops);
  padded_scalars.narrow(0, 0, 3).copy_(scalars);
  const auto padded = k->forward(padded_crops, padded_scalars).narrow(0, 0, 3);
  for (std::int64_t r = 0; r < 3; ++r) {
    const auto alone = k->forward(crops.narrow(0, r, 1), scalars.narrow(0, r, 1));
    EXPECT_TRUE(torch::allclose(alone[0], together[r], 1e-5, 1e-5)) << "region " << r << " alone against among three";
    EXPECT_TRUE(torch::allclose(padded[r], together[r], 1e-5, 1e-5)) << "region " << r << " padded to 8 against among three";
  }
  EXPECT_GT((together[0] - together[1]).abs().max().item<float>(), 1e-3) << "the regions' answers differ at all";
}

}  // namespace
}  // namespace daf::vision
