#pragma once
// The encoder's own predictive distribution of the source's egocentric
// position (beyond the paper): a mixture of K components, each a von Mises
// in bearing times a log-normal in range. Binaural cues tell bearing well
// and range poorly, and a front/back confusion is two lobes at mirrored
// bearings: a Cartesian Gaussian would put its mass between them.
//
// Component k, from its raw outputs (logit, u_x, u_y, a, b, c):
//   weight pi_k = softmax(logit), mean bearing = the direction of (u_x, u_y),
//   concentration kappa_k = softplus(a) + 1e-3,
//   log-range mean m_k = b + ln 3 (3 m, a typical range, at zero),
//   log-range spread s_k = softplus(c) + 0.03.
// With r the range and theta the bearing of a point,
//   p(r, theta) = sum_k pi_k VM(theta; mu_k, kappa_k) N(ln r; m_k, s_k) / r,
// and in the plane p(x, y) = p(r, theta) / r (per m^2).
#include <torch/torch.h>

namespace daf::model {

constexpr int kMixtureParams = 6;

// raw: B x K x 6, points: B x P x 2 (egocentric, m) -> B x P, ln p(x, y) per m^2.
torch::Tensor mixture_log_density(const torch::Tensor& raw, const torch::Tensor& points);

}  // namespace daf::model
