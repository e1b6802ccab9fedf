#include "daf/model/loss_map.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

#include "daf/frames.hpp"

namespace daf::model {

std::array<double, 2> LossMapGrid::cell_centre(int col, int row) const {
  const double half = cells * resolution / 2;
  return {-half + (col + 0.5) * resolution, -half + (row + 0.5) * resolution};
}

std::vector<float> LossMapGrid::cell_centres() const {
  std::vector<float> xy;
  xy.reserve(2 * static_cast<std::size_t>(cells) * static_cast<std::size_t>(cells));
  for (int r = 0; r < cells; ++r)
    for (int c = 0; c < cells; ++c) {
      const auto e = cell_centre(c, r);
      xy.push_back(static_cast<float>(e[0]));
      xy.push_back(static_cast<float>(e[1]));
    }
  return xy;
}

int LossMapGrid::cell_index(const std::array<double, 2>& ego) const {
  const double half = cells * resolution / 2;
  const double col = std::floor((ego[0] + half) / resolution), row = std::floor((ego[1] + half) / resolution);
  if (!(col >= 0 && row >= 0 && col < cells && row < cells)) return -1;
  return static_cast<int>(row) * cells + static_cast<int>(col);
}

std::array<double, 2> LossMap::origin_world() const {
  const double half = grid.cells * grid.resolution / 2;
  const auto w = ego_to_world({-half, -half}, {agent.x, agent.y}, agent.yaw);
  return {w.x(), w.y()};
}

namespace {

std::array<double, 2> to_world(const std::array<double, 2>& ego, const AgentPose& a) {
  const auto w = ego_to_world({ego[0], ego[1]}, {a.x, a.y}, a.yaw);
  return {w.x(), w.y()};
}

}  // namespace

std::vector<LossMinimum> find_minima(const std::vector<float>& v, const LossMapGrid& g, const AgentPose& agent,
                                     const MinimaOptions& opt) {
  const int n = g.cells;
  std::vector<LossMinimum> found;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const float x = v[static_cast<std::size_t>(r * n + c)];
      // No neighbour lower, one at least higher (a flat region is no
      // minimum), and of a tied pair only the first in scan order.
      bool minimum = true, rises = false;
      for (int dr = -1; dr <= 1 && minimum; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const int rr = r + dr, cc = c + dc;
          if ((dr || dc) && rr >= 0 && rr < n && cc >= 0 && cc < n) {
            const float y = v[static_cast<std::size_t>(rr * n + cc)];
            rises = rises || y > x;
            if (y < x || (y == x && (rr * n + cc) < (r * n + c))) {
              minimum = false;
              break;
            }
          }
        }
      if (minimum && rises) found.push_back({c, r, x, g.cell_centre(c, r), {}});
    }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.value < b.value; });
  std::vector<LossMinimum> kept;
  for (auto& m : found) {
    if (static_cast<int>(kept.size()) >= opt.max_count) break;
    const bool far = std::all_of(kept.begin(), kept.end(), [&](const LossMinimum& k) {
      return std::hypot(k.ego[0] - m.ego[0], k.ego[1] - m.ego[1]) >= opt.min_separation_m;
    });
    if (!far) continue;
    m.world = to_world(m.ego, agent);
    kept.push_back(m);
  }
  return kept;
}

LossMapRenderer::LossMapRenderer(DafModel& model, const LossMapGrid& grid, const MinimaOptions& minima)
    : model_(model), grid_(grid), minima_(minima) {
  if (!model.generator) throw ModelError("a loss map needs a generator; this model is a modular predictor");
  if (!model.config.psd_target()) throw ModelError("a loss map compares PSDs; this model's target is " + model.config.target);
  torch::NoGradGuard no_grad;
  model.eval();
  position_features_ = model.generator->position_features(torch::tensor(grid.cell_centres()).view({-1, 2})).contiguous();
  const auto w = model.generator->output->weight;  // target size x width
  gram_ = torch::matmul(w.t().to(torch::kDouble), w.to(torch::kDouble)).to(torch::kFloat);
}

double LossMapRenderer::flops_per_map() const {
  const double w = model_.config.generator_width, n = static_cast<double>(grid_.cells) * grid_.cells;
  // Per cell: 2 matmuls per residual block, the quadratic form, the linear term.
  return 2 * n * (2 * model_.config.generator_blocks * w * w + w * w + 2 * w);
}

LossMap LossMapRenderer::render(const Inference& inf, const std::vector<float>& spectra, const AgentPose& agent) const {
  const long size = model_.config.input.spectra_size(), out = model_.config.target_size();
  if (static_cast<long>(spectra.size()) != size)
    throw ModelError("loss map: the observed spectra must have " + std::to_string(size) + " values (2 x 129 per PSD), got " +
                     std::to_string(spectra.size()));
  torch::NoGradGuard no_grad;
  auto& g = model_.generator;
  const auto logits_m = torch::tensor(std::vector<float>(inf.estimate.material.begin(), inf.estimate.material.end())).view({1, -1});
  const auto logits_c = torch::tensor(std::vector<float>(inf.estimate.category.begin(), inf.estimate.category.end())).view({1, -1});
  const auto z = torch::tensor(inf.mu).view({1, -1});
  const auto code = g->code_features(torch::softmax(logits_m, 1), torch::softmax(logits_c, 1), z);
  const auto h = g->trunk(position_features_ + code);  // cells^2 x width
  const auto y = model_.spectra_target(torch::tensor(spectra).view({1, size})) - g->output->bias.view({1, out});
  const auto v = torch::matmul(y, g->output->weight);  // 1 x width: W'(y - b)
  const double c = y.pow(2).sum().item<double>();
  const auto quad = (torch::matmul(h, gram_) * h).sum(1) - 2 * torch::matmul(h, v.t()).squeeze(1);
  const auto mse = ((quad + c) / static_cast<double>(out)).clamp_min(0).contiguous();
  LossMap map;
  map.grid = grid_;
  map.agent = agent;
  map.values.assign(mse.data_ptr<float>(), mse.data_ptr<float>() + mse.numel());
  map.minima = find_minima(map.values, grid_, agent, minima_);
  return map;
}

}  // namespace daf::model
