#include "daf/model/position_mixture.hpp"

#include <cmath>

namespace daf::model {

torch::Tensor mixture_log_density(const torch::Tensor& raw, const torch::Tensor& points) {
  // Ranges below a few centimetres are softened: the density stays finite at the head.
  constexpr double kSoftening = 0.05;
  const auto x = points.select(2, 0).unsqueeze(2), y = points.select(2, 1).unsqueeze(2);  // B x P x 1
  const auto r = torch::sqrt(x * x + y * y + kSoftening * kSoftening);
  const auto log_r = torch::log(r);
  auto comp = [&](int k) { return raw.select(2, k).unsqueeze(1); };  // B x 1 x K
  const auto log_weight = torch::log_softmax(raw.select(2, 0), 1).unsqueeze(1);
  const auto ux = comp(1), uy = comp(2);
  const auto norm = torch::sqrt(ux * ux + uy * uy + 1e-12);
  const auto kappa = torch::nn::functional::softplus(comp(3)) + 1e-3;
  const auto mean = comp(4) + std::log(3.0);
  const auto spread = torch::nn::functional::softplus(comp(5)) + 0.03;
  // cos(theta - mu) = (x u_x + y u_y) / (|p| |u|); ln I0(kappa) = ln i0e(kappa) + kappa.
  const auto cos_diff = (x * ux + y * uy) / (torch::sqrt(x * x + y * y + 1e-12) * norm);
  const auto log_vm = kappa * (cos_diff - 1) - torch::log(torch::special::i0e(kappa)) - std::log(2 * M_PI);
  const auto z = (log_r - mean) / spread;
  const auto log_range = -0.5 * z * z - torch::log(spread) - 0.5 * std::log(2 * M_PI);
  return torch::logsumexp(log_weight + log_vm + log_range, 2) - 2 * log_r.squeeze(2);
}

}  // namespace daf::model
