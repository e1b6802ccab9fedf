// Gradient inversion (the paper's baseline) on sounds it can explain
// exactly: targets the shipped DAF's generator made itself from a known
// position, category, material and latent, so the truth costs 0.
//  - The solver is right: with the classes and latent known, the position
//    is found again within 0.1 m from starts 0.5 m away on every side.
//    (The field's shortest Fourier wavelength is 1 m, so a basin of the
//    position is about that wide: from 1 m away 2 of the 16 starts stop in
//    the next one, measured.)
//  - The method's landscape is not convex: from the standard starts (and
//    16 more) the full inversion over position, 30 + 10 logits and the
//    latent stops in local minima on some sounds. The test asserts that
//    each stop is a true local minimum the solver reached (cost far below
//    the start's, yet above the truth's 0), which is why the evaluation's
//    figure is the method's and not a bug's (docs/daf.md, Baselines).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "daf/model/inversion.hpp"

#ifndef DAF_MODELS_DIR
#error "DAF_MODELS_DIR: the shipped models, set by CMake"
#endif

namespace {

using namespace daf::model;

struct Case {
  float x, y;
  int category, material;
};
const std::vector<Case> kCases{{2.0f, 1.0f, 3, 0}, {-1.5f, 2.5f, 12, 4}, {3.0f, -2.0f, 21, 7}, {0.8f, -3.5f, 28, 2}};

// A generator-made target with confident classes (a margin of 8 in the
// logits) and a latent drawn from the prior; `inference` gets those factors.
torch::Tensor made_target(DafModel& model, const Case& c, Inference& inference) {
  auto cl = torch::zeros({daf::kNumCategories}), ml = torch::zeros({daf::kNumMaterials});
  cl[c.category] = 8;
  ml[c.material] = 8;
  const auto z = 0.5 * torch::randn({static_cast<int64_t>(model.config.latent_dim)});
  std::copy_n(cl.data_ptr<float>(), daf::kNumCategories, inference.estimate.category.begin());
  std::copy_n(ml.data_ptr<float>(), daf::kNumMaterials, inference.estimate.material.begin());
  inference.mu.assign(z.data_ptr<float>(), z.data_ptr<float>() + z.numel());
  torch::NoGradGuard no_grad;
  return model.generator->forward(torch::tensor({c.x, c.y}).view({1, 2}), torch::softmax(ml, 0).view({1, -1}),
                                  torch::softmax(cl, 0).view({1, -1}), z.view({1, -1}));
}

long argmax(const float* v, int n) { return std::max_element(v, v + n) - v; }

TEST(GradientInversion, WithTheClassesKnownThePositionIsFoundAgain) {
  configure_torch(1);
  auto model = DafModel::load(DAF_MODELS_DIR "/daf");
  torch::manual_seed(3);
  for (const auto& c : kCases) {
    Inference inf;
    const auto target = made_target(model, c, inf);
    for (const auto& [dx, dy] : std::vector<std::pair<float, float>>{{0.5f, 0}, {0, 0.5f}, {-0.5f, 0}, {0, -0.5f}}) {
      inf.estimate.ego = {c.x + dx, c.y + dy};
      const auto r = refine_position_target(model, inf, target, {});
      EXPECT_LT(std::hypot(r.estimate.ego[0] - c.x, r.estimate.ego[1] - c.y), 0.1)
          << "truth (" << c.x << ", " << c.y << ") from (" << c.x + dx << ", " << c.y + dy << "): found (" << r.estimate.ego[0]
          << ", " << r.estimate.ego[1] << "), cost " << r.cost;
      EXPECT_LT(r.cost, 1e-3);
    }
  }
}

TEST(GradientInversion, TheFullInversionStopsOnlyAtTrueLocalMinima) {
  configure_torch(1);
  auto model = DafModel::load(DAF_MODELS_DIR "/daf");
  torch::manual_seed(3);
  InversionOptions options;  // the standard starts, and two rings of eight at 2 and 4.5 m
  for (const double radius : {2.0, 4.5})
    for (int k = 0; k < 8; ++k) options.starts.push_back({radius * std::cos(k * M_PI / 4), radius * std::sin(k * M_PI / 4)});
  options.max_iterations = 200;
  int recovered = 0;
  for (const auto& c : kCases) {
    Inference truth;
    const auto target = made_target(model, c, truth);
    // The cost where every start begins (uniform classes, the prior's mean latent), at the true position.
    InversionOptions at_truth;
    at_truth.starts = {{c.x, c.y}};
    at_truth.max_iterations = 0;
    const double start_cost = invert_target(model, target, at_truth).cost;
    const auto r = invert_target(model, target, options);
    const double err = std::hypot(r.estimate.ego[0] - c.x, r.estimate.ego[1] - c.y);
    const long cat = argmax(r.estimate.category.data(), daf::kNumCategories);
    const long mat = argmax(r.estimate.material.data(), daf::kNumMaterials);
    const bool right = err < 0.1 && cat == c.category && mat == c.material;
    recovered += right;
    std::printf("truth (%.1f, %.1f) cat %d mat %d: found (%.2f, %.2f) cat %ld mat %ld, cost %.4f (start %.2f), %s\n", c.x, c.y,
                c.category, c.material, r.estimate.ego[0], r.estimate.ego[1], cat, mat, r.cost, start_cost,
                right ? "recovered" : "a local minimum");
    EXPECT_LT(r.cost, 0.25 * start_cost) << "the solver did not descend";
    if (!right) {
      EXPECT_GT(r.cost, 1e-3) << "a wrong answer that explains the sound as well as the truth";
    }
  }
  RecordProperty("recovered", recovered);
}

}  // namespace
