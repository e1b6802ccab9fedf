#include "daf/model/inversion.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>

namespace daf::model {
namespace {

// Residual r = G(p, softmax(c), softmax(m), z) - y over the 4 parameter
// blocks, with the generator's exact Jacobian.
class GeneratorResidual : public ceres::CostFunction {
 public:
  GeneratorResidual(DafModel& model, torch::Tensor target) : model_(model), target_(std::move(target)) {
    set_num_residuals(static_cast<int>(target_.numel()));
    *mutable_parameter_block_sizes() = {2, kNumCategories, kNumMaterials, model.config.latent_dim};
  }

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const int r = num_residuals();
    const auto& sizes = parameter_block_sizes();
    std::vector<torch::Tensor> in;
    for (std::size_t b = 0; b < sizes.size(); ++b) {
      const std::vector<float> v(params[b], params[b] + sizes[b]);
      in.push_back(torch::tensor(v));
    }
    torch::Tensor out, jac;
    std::array<bool, 4> wanted{};
    for (std::size_t b = 0; jacobians && b < 4; ++b) wanted[b] = jacobians[b] != nullptr;
    if (jacobians) {
      std::tie(out, jac) = model_.generator->jacobian(in[0], in[1], in[2], in[3], wanted);
    } else {
      torch::NoGradGuard no_grad;
      out = model_.generator->forward(in[0].view({1, -1}), torch::softmax(in[2], 0).view({1, -1}),
                                      torch::softmax(in[1], 0).view({1, -1}), in[3].view({1, -1}))
                .view({-1});
    }
    const auto res = (out - target_).to(torch::kDouble).contiguous();
    std::copy_n(res.data_ptr<double>(), r, residuals);
    if (!jacobians) return true;
    const auto j = jac.to(torch::kDouble).contiguous();  // r x (the wanted blocks' sizes)
    const double* jp = j.data_ptr<double>();
    const long cols = j.size(1);
    long offset = 0;
    for (std::size_t b = 0; b < sizes.size(); ++b) {
      if (!wanted[b]) continue;
      // Ceres wants each block's r x size, row-major.
      for (int i = 0; i < r; ++i) std::copy_n(jp + i * cols + offset, sizes[b], jacobians[b] + i * sizes[b]);
      offset += sizes[b];
    }
    return true;
  }

 private:
  DafModel& model_;
  torch::Tensor target_;
};

struct Start {
  std::array<double, 2> position;
  std::vector<double> category, material, z;
};

torch::Tensor observed_target(DafModel& model, const std::vector<float>& psd) {
  if (!model.generator) throw ModelError("inversion needs a generator; this model is a modular predictor");
  const long size = model.config.input.spectra_size();
  if (!model.config.psd_target()) throw ModelError("inversion compares PSDs; this model's target is " + model.config.target);
  if (static_cast<long>(psd.size()) != size)
    throw ModelError("inversion: the observed spectra must have " + std::to_string(size) + " values, got " +
                     std::to_string(psd.size()));
  torch::NoGradGuard no_grad;
  return model.spectra_target(torch::tensor(psd).view({1, size})).view({-1});
}

InversionResult solve(DafModel& model, const torch::Tensor& target, const std::vector<Start>& starts, bool position_only,
                      const InversionOptions& opt) {
  if (!model.generator) throw ModelError("inversion needs a generator; this model is a modular predictor");
  if (target.numel() != model.config.target_size())
    throw ModelError("inversion: the target must have " + std::to_string(model.config.target_size()) + " values");
  torch::NoGradGuard outer;  // gradients only inside the residual, where asked for
  model.eval();
  InversionResult best;
  best.cost = std::numeric_limits<double>::infinity();
  int evaluations = 0;
  for (const auto& s : starts) {
    std::array<double, 2> p = s.position;
    std::vector<double> c = s.category, m = s.material, z = s.z;
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    problem.AddResidualBlock(new GeneratorResidual(model, target), nullptr, p.data(), c.data(), m.data(), z.data());
    for (int k = 0; k < 2; ++k) {
      problem.SetParameterLowerBound(p.data(), k, -opt.position_bound_m);
      problem.SetParameterUpperBound(p.data(), k, opt.position_bound_m);
    }
    if (position_only) {
      problem.SetParameterBlockConstant(c.data());
      problem.SetParameterBlockConstant(m.data());
      problem.SetParameterBlockConstant(z.data());
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = opt.max_iterations;
    so.num_threads = 1;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    evaluations += summary.num_residual_evaluations;
    if (summary.final_cost < best.cost) {
      best.cost = summary.final_cost;
      best.estimate.ego = {static_cast<float>(p[0]), static_cast<float>(p[1])};
      std::transform(c.begin(), c.end(), best.estimate.category.begin(), [](double v) { return static_cast<float>(v); });
      std::transform(m.begin(), m.end(), best.estimate.material.begin(), [](double v) { return static_cast<float>(v); });
      best.z.assign(z.begin(), z.end());
    }
  }
  best.evaluations = evaluations;
  return best;
}

}  // namespace

InversionResult invert_generator(DafModel& model, const std::vector<float>& psd, const InversionOptions& opt) {
  return invert_target(model, observed_target(model, psd), opt);
}

InversionResult invert_target(DafModel& model, const torch::Tensor& target, const InversionOptions& opt) {
  std::vector<Start> starts;
  const auto latent = static_cast<std::size_t>(model.config.latent_dim);
  for (const auto& p : opt.starts)  // uniform class beliefs, the prior's mean latent
    starts.push_back({p, std::vector<double>(kNumCategories, 0.0), std::vector<double>(kNumMaterials, 0.0), std::vector<double>(latent, 0.0)});
  return solve(model, target.reshape({-1}), starts, false, opt);
}

InversionResult refine_position(DafModel& model, const Inference& inf, const std::vector<float>& psd,
                                const std::vector<LossMinimum>& minima, const InversionOptions& opt) {
  return refine_position_target(model, inf, observed_target(model, psd), minima, opt);
}

InversionResult refine_position_target(DafModel& model, const Inference& inf, const torch::Tensor& target,
                                       const std::vector<LossMinimum>& minima, const InversionOptions& opt) {
  const std::vector<double> c(inf.estimate.category.begin(), inf.estimate.category.end()),
      m(inf.estimate.material.begin(), inf.estimate.material.end()), z(inf.mu.begin(), inf.mu.end());
  auto clamp = [&](double v) { return std::clamp(v, -opt.position_bound_m, opt.position_bound_m); };
  std::vector<Start> starts{{{clamp(inf.estimate.ego[0]), clamp(inf.estimate.ego[1])}, c, m, z}};
  for (const auto& mm : minima) starts.push_back({{clamp(mm.ego[0]), clamp(mm.ego[1])}, c, m, z});
  auto r = solve(model, target.reshape({-1}), starts, true, opt);
  r.estimate.category = inf.estimate.category;  // the encoder's, unchanged
  r.estimate.material = inf.estimate.material;
  return r;
}

}  // namespace daf::model
