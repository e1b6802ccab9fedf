// The acoustic belief against independent truth: the position mixture's
// density against its formula (with the standard library's Bessel function)
// and its integral, the belief's arithmetic, median, HPD regions and
// percentile on hand-made cases, and the fit recovering the temperature and
// weight that truths were drawn from.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "daf/model/belief.hpp"
#include "daf/model/belief_fit.hpp"
#include "daf/model/position_mixture.hpp"

namespace {

using namespace daf::model;

double softplus(double x) { return std::log1p(std::exp(x)); }

TEST(PositionMixture, DensityIsTheFormula) {
  // Two components: raw (logit, ux, uy, a, b, c).
  const std::vector<float> raw{0.3f, 1.0f, 0.5f, 1.2f, 0.2f, -1.0f, -0.4f, -0.6f, 1.0f, 0.1f, -0.3f, 0.4f};
  const std::vector<std::array<double, 2>> points{{2.0, 1.0}, {-1.5, 2.5}, {0.3, -4.0}};
  std::vector<float> flat;
  for (const auto& p : points) flat.insert(flat.end(), {static_cast<float>(p[0]), static_cast<float>(p[1])});
  const auto got = mixture_log_density(torch::tensor(raw).view({1, 2, 6}), torch::tensor(flat).view({1, 3, 2}));
  const double w0 = std::exp(0.3) / (std::exp(0.3) + std::exp(-0.4));  // the two logits
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double x = points[i][0], y = points[i][1], r = std::sqrt(x * x + y * y + 0.05 * 0.05);
    const double theta = std::atan2(y, x);
    double p = 0;
    for (int k = 0; k < 2; ++k) {
      const float* c = raw.data() + 6 * k;
      const double w = k == 0 ? w0 : 1 - w0, mu = std::atan2(c[2], c[1]), kappa = softplus(c[3]) + 1e-3;
      const double m = c[4] + std::log(3.0), s = softplus(c[5]) + 0.03, z = (std::log(r) - m) / s;
      const double vm = std::exp(kappa * std::cos(theta - mu)) / (2 * M_PI * std::cyl_bessel_i(0.0, kappa));
      p += w * vm * std::exp(-0.5 * z * z) / (s * std::sqrt(2 * M_PI)) / (r * r);
    }
    EXPECT_NEAR(got[0][static_cast<long>(i)].item<double>(), std::log(p), 1e-4) << "point " << i;
  }
}

TEST(PositionMixture, IntegratesToOneOverThePlane) {
  const auto raw = torch::tensor({0.5f, 0.2f, 1.0f, 2.0f, 0.0f, -2.0f, -0.5f, -1.0f, -0.3f, 0.5f, 0.2f, -2.5f}).view({1, 2, 6});
  const double h = 0.02;
  std::vector<float> grid;
  for (double x = -9 + h / 2; x < 9; x += h)
    for (double y = -9 + h / 2; y < 9; y += h) grid.insert(grid.end(), {static_cast<float>(x), static_cast<float>(y)});
  const auto ld = mixture_log_density(raw, torch::tensor(grid).view({1, -1, 2}));
  EXPECT_NEAR(ld.exp().sum().item<double>() * h * h, 1.0, 0.01);
}

LossMapGrid small_grid() { return {10, 0.1}; }

TEST(Belief, CombinesBothTermsAndSumsToOne) {
  const auto g = small_grid();
  BeliefTerms t{std::vector<float>(100), std::vector<float>(100)};
  for (int i = 0; i < 100; ++i) t.loss[i] = 0.01f * i, t.log_density[i] = -0.02f * (i % 7);
  const auto b = combine(t, {20, 0.5, "mode"}, g, {});
  double sum = 0;
  for (float p : b.probability) sum += p;
  EXPECT_NEAR(sum, 1.0, 1e-6);
  // ln b(i) - ln b(j) = -20 (l_i - l_j) + 0.5 (q_i - q_j).
  const double expect = -20 * (t.loss[13] - t.loss[40]) + 0.5 * (t.log_density[13] - t.log_density[40]);
  EXPECT_NEAR(std::log(b.probability[13] / b.probability[40]), expect, 1e-4);
  EXPECT_THROW(combine(BeliefTerms{t.loss, {}}, {20, 0.5, "mode"}, g, {}), ModelError);  // the density is missing
  EXPECT_NO_THROW(check_belief(b.probability, 100));
  auto bad = b.probability;
  bad[3] = std::nanf("");
  EXPECT_THROW(check_belief(bad, 100), ModelError);
  bad = b.probability;
  bad[3] += 0.01f;
  EXPECT_THROW(check_belief(bad, 100), ModelError);
}

TEST(Belief, MedianAndModeByHand) {
  const auto g = small_grid();
  std::vector<float> p(100, 0.0f);
  // A weight at least the sum of the others is the geometric median.
  p[2 * 10 + 3] = 0.6f, p[7 * 10 + 8] = 0.2f, p[1 * 10 + 9] = 0.2f;
  const auto a = g.cell_centre(3, 2), m = belief_median(g, p), mode = belief_mode(g, p);
  EXPECT_NEAR(m[0], a[0], 0.01);
  EXPECT_NEAR(m[1], a[1], 0.01);
  EXPECT_EQ(mode, a);
  // Three equal weights at the corners of a triangle with all angles below
  // 120 degrees: the Fermat point, which for an equilateral one is the centroid.
  const LossMapGrid fine{400, 0.01};
  std::vector<float> q(400 * 400, 0.0f);
  const double cx = 0.005, cy = 0.005, r = 1.0;  // cell centres near the corners of a circumscribed triangle
  std::array<double, 2> centroid{0, 0};
  for (int k = 0; k < 3; ++k) {
    const double th = 2 * M_PI * k / 3;
    const int cell = fine.cell_index({cx + r * std::cos(th), cy + r * std::sin(th)});
    q[static_cast<std::size_t>(cell)] = 1.0f / 3;
    const auto c = fine.cell_centre(cell % 400, cell / 400);
    centroid[0] += c[0] / 3, centroid[1] += c[1] / 3;
  }
  const auto fm = belief_median(fine, q);
  EXPECT_NEAR(fm[0], centroid[0], 0.01);
  EXPECT_NEAR(fm[1], centroid[1], 0.01);
}

TEST(Belief, ScoresTheTruthByHand) {
  const auto g = small_grid();
  Belief b{g, {}, std::vector<float>(100, 0.0f), {}};
  b.probability[11] = 0.5f, b.probability[12] = 0.25f, b.probability[13] = 0.15f, b.probability[14] = 0.1f;
  auto at = [&](int cell) {
    const auto c = g.cell_centre(cell % 10, cell / 10);
    return score_truth(b, {static_cast<float>(c[0]), static_cast<float>(c[1])});
  };
  const auto s13 = at(13);  // the third cell: inside the 90 % region (3 cells), outside the 50 % one (1 cell)
  EXPECT_TRUE(s13.on_map);
  EXPECT_FALSE(s13.in_hpd50);
  EXPECT_TRUE(s13.in_hpd90);
  EXPECT_NEAR(s13.hpd90_area_m2, 0.03, 1e-9);
  EXPECT_NEAR(s13.percentile, 97.0 / 100, 1e-9);  // the 0.1 cell and 96 empty ones are below it
  EXPECT_NEAR(s13.probability, 0.15, 1e-7);
  EXPECT_TRUE(at(11).in_hpd50);
  EXPECT_FALSE(at(14).in_hpd90);
  const auto off = score_truth(b, {3.0f, 0.0f});  // the grid spans +-0.5 m
  EXPECT_FALSE(off.on_map);
  EXPECT_EQ(off.percentile, 0.0);
  EXPECT_FALSE(off.in_hpd90);
  const auto m = aggregate({s13, at(11), off});
  EXPECT_EQ(m.off_map_count, 1u);
  EXPECT_NEAR(m.true_cell_percentile_mean, (0.97 + 0.99 + 0) / 3, 1e-9);
  EXPECT_NEAR(m.hpd90_coverage, 2.0 / 3, 1e-9);
  EXPECT_NEAR(m.hpd50_coverage, 1.0 / 3, 1e-9);
  EXPECT_NEAR(m.nll_true_cell, -(std::log(0.15) + std::log(0.5)) / 2, 1e-6);
}

TEST(BeliefFit, RecoversTheWeightsTheTruthsWereDrawnFrom) {
  // Truth cells drawn from b = exp(-a0 loss + beta0 ln q) / Z with random terms:
  // maximum likelihood must find (a0, beta0) again.
  const double a0 = 8, beta0 = 0.6;
  std::mt19937 rng(5);
  std::normal_distribution<float> n(0, 1);
  std::vector<BeliefTerms> terms(3000);
  std::vector<int> truths;
  for (auto& t : terms) {
    t.loss.resize(64), t.log_density.resize(64);
    for (int i = 0; i < 64; ++i) t.loss[i] = 0.2f * n(rng), t.log_density[i] = 2.0f * n(rng);
    std::vector<double> w(64);
    for (int i = 0; i < 64; ++i) w[i] = std::exp(-a0 * t.loss[i] + beta0 * t.log_density[i]);
    truths.push_back(std::discrete_distribution<int>(w.begin(), w.end())(rng));
  }
  const auto [a, beta] = fit_weights(terms, truths, true, true, 100);
  EXPECT_NEAR(a, a0, 0.08 * a0);
  EXPECT_NEAR(beta, beta0, 0.08 * beta0);
  // The likelihood is highest there: a nudge either way lowers it.
  const double best = mean_log_likelihood(terms, truths, a, beta);
  EXPECT_GT(best, mean_log_likelihood(terms, truths, 1.2 * a, beta));
  EXPECT_GT(best, mean_log_likelihood(terms, truths, a, 0.8 * beta));
  // The loss alone: a positive temperature still, the density's share lost.
  EXPECT_GT(fit_weights(terms, truths, true, false, 100).first, 0.5 * a0);
}

}  // namespace
