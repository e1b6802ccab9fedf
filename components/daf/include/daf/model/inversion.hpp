#pragma once
// Inverting the trained generator with Ceres: find the factors whose
// generated PSD matches the observed one,
//   min ||G(p, softmax(c), softmax(m), z) - y||^2,
// with exact Jacobians from LibTorch autograd (one batched forward and
// backward pass per evaluation), Levenberg-Marquardt, several starts.
//  - gradient inversion (the paper's baseline): p, c (30 logits), m (10), z free;
//  - refinement (beyond the paper): p alone, the encoder's c, m, z fixed,
//    started from the encoder's position and the loss map's minima.
#include <array>
#include <vector>

#include "daf/model/daf_model.hpp"
#include "daf/model/inference.hpp"
#include "daf/model/loss_map.hpp"

namespace daf::model {

struct InversionOptions {
  std::vector<std::array<double, 2>> starts{{2.5, 0}, {0, 2.5}, {-2.5, 0}, {0, -2.5}};  // egocentric, m
  double position_bound_m = 8.0;  // |x|, |y| at most this: the loss map's extent
  int max_iterations = 50;
};

struct InversionResult {
  SoundEstimate estimate;
  std::vector<float> z;
  double cost = 0;       // 0.5 ||r||^2 at the best start
  int evaluations = 0;   // residual evaluations over all starts
};

// The paper's gradient-inversion baseline: everything from the sound's PSD
// alone. `observed_psd` is SoundInput::psd (the onset's PSD after the clip's
// if the model's input has it).
InversionResult invert_generator(DafModel& model, const std::vector<float>& observed_psd, const InversionOptions& options = {});
// The same from the generator's normalised target (model.spectra_target of
// the spectra; target_size values), e.g. one the generator made itself.
InversionResult invert_target(DafModel& model, const torch::Tensor& target, const InversionOptions& options = {});

// The encoder's reading with its position refined through the generator,
// from the encoder's estimate and each of `minima`.
InversionResult refine_position(DafModel& model, const Inference& inference, const std::vector<float>& observed_psd,
                                const std::vector<LossMinimum>& minima, const InversionOptions& options = {});
// The same from the generator's normalised target.
InversionResult refine_position_target(DafModel& model, const Inference& inference, const torch::Tensor& target,
                                       const std::vector<LossMinimum>& minima, const InversionOptions& options = {});

}  // namespace daf::model
