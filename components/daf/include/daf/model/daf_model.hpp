#pragma once
// The disentangled acoustic field (paper section III) in LibTorch:
//   encoder E: (log-STFT, interaural xcorr) -> egocentric position (x, y),
//              10 material logits, 30 category logits, latent mean, log-variance;
//   generator G: a neural field (Fourier-embedded position, material and
//              category probabilities, z) -> the normalised log-PSD of both
//              ears (2 x 129), with the onset's beside it ("psd+onset"), or a
//              pooled log-STFT in the ablation.
// Beyond the paper, optionally: range cues into the encoder (the onset's
// PSD against the whole clip's, per band) and a head for the encoder's own
// predictive distribution of the position (position_mixture.hpp).
// Without a generator the same encoder is the modular predictor baseline.
#include <torch/torch.h>

#include "daf/model/model_file.hpp"
#include "daf/model/torch_threads.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "daf/model/belief_calibration.hpp"
#include "daf/model/position_mixture.hpp"
#include "daf/model/sound_input.hpp"
#include "daf/taxonomy.hpp"

namespace daf::model {


struct ModelConfig {
  InputSpec input;
  int latent_dim = 8;
  std::vector<int> encoder_channels{16, 32, 64, 64};
  int encoder_hidden = 256;
  double dropout = 0.2;
  bool generator = true;        // false: the modular predictor (encoder only)
  std::string target = "psd";   // psd | psd+onset | stft (the paper's output-representation ablation)
  int generator_width = 64;
  int generator_blocks = 3;
  int fourier_frequencies = 10;
  // Wavelengths of the embedding, geometric between these: a PSD varies
  // smoothly with position, and finer ones let the field memorise noise.
  double fourier_max_wavelength_m = 16, fourier_min_wavelength_m = 1;
  // Also range and bearing (r, x/r, y/r): a sound's level and interaural
  // differences follow distance and direction, which a per-axis Fourier
  // embedding can only approximate with axis-aligned stripes.
  bool polar_embedding = true;
  // Encoder inputs beyond the spectrogram and the correlation: per onset
  // window and ear, the onset's normalised log-PSD minus the whole clip's, in
  // this many bands (a direct-to-reverberant ratio per band; 0: none; needs
  // input.onset_windows).
  int range_cue_bands = 0;
  // Components of the encoder's position mixture head (0: none).
  int position_mixture = 0;
  int embedding_size() const { return 2 + (polar_embedding ? 3 : 0) + 4 * fourier_frequencies; }
  bool psd_target() const { return target == "psd" || target == "psd+onset"; }
  int target_size() const {
    return target == "psd" ? 258 : target == "psd+onset" ? input.spectra_size() : 2 * (input.bands / 2) * (input.frames / 2);
  }
};

nlohmann::json to_json(const ModelConfig& c);
ModelConfig model_config_from_json(const nlohmann::json& j);  // throws ModelError on a missing or bad key

struct EncoderOutput {
  torch::Tensor position, material, category, mu, logvar;
  torch::Tensor mixture;  // B x K x kMixtureParams raw (undefined without the head)
};

class EncoderImpl : public torch::nn::Module {
 public:
  explicit EncoderImpl(const ModelConfig& c);
  // spec: B x 2 x bands x frames, xcorr: B x (2 max_lag + 1), cues: B x
  // 2 range_cue_bands (undefined without them); see DafModel::encode.
  EncoderOutput forward(const torch::Tensor& spec, const torch::Tensor& xcorr, const torch::Tensor& cues = {});

 private:
  torch::nn::BatchNorm2d input_norm{nullptr};
  torch::nn::Sequential convs{nullptr};
  torch::nn::Linear hidden{nullptr}, position{nullptr}, material{nullptr}, category{nullptr}, mu{nullptr}, logvar{nullptr};
  torch::nn::Linear mixture{nullptr};
  int mixture_components_ = 0;
  torch::nn::Dropout dropout{nullptr};
};
TORCH_MODULE(Encoder);

class GeneratorImpl : public torch::nn::Module {
 public:
  explicit GeneratorImpl(const ModelConfig& c);
  // position: B x 2 (egocentric, m); material, category: B x 10, B x 30 probabilities; z: B x latent.
  torch::Tensor forward(const torch::Tensor& position, const torch::Tensor& material, const torch::Tensor& category,
                        const torch::Tensor& z);
  // The pieces, for evaluating many positions with one code (the loss map):
  // first layer = position_features(p) + code_features(m, c, z).
  torch::Tensor position_features(const torch::Tensor& position);
  torch::Tensor code_features(const torch::Tensor& material, const torch::Tensor& category, const torch::Tensor& z);
  torch::Tensor trunk(torch::Tensor first_layer);  // -> B x width, before the output layer
  // One input's output (target_size) and its exact Jacobian (target_size x
  // (2 + 30 + 10 + latent)) with respect to position, category logits,
  // material logits and z, the class inputs being softmax(logits). The
  // trunk is piecewise linear (LeakyReLU), so one batched forward pass of
  // the input's tangents, with the slopes of its own pass, gives the
  // Jacobian; the embedding and the softmax have theirs in closed form.
  // `wanted_blocks` picks the inputs (position, category, material, z) whose
  // columns are wanted, in that order: fewer tangents, a cheaper pass.
  std::pair<torch::Tensor, torch::Tensor> jacobian(const torch::Tensor& position, const torch::Tensor& category_logits,
                                                   const torch::Tensor& material_logits, const torch::Tensor& z,
                                                   const std::array<bool, 4>& wanted_blocks = {true, true, true, true});
  torch::nn::Linear output{nullptr};

 private:
  torch::Tensor embed(const torch::Tensor& position) const;
  torch::Tensor frequencies;
  bool polar_ = true;
  torch::nn::Linear from_position{nullptr}, from_code{nullptr};
  std::vector<std::pair<torch::nn::Linear, torch::nn::Linear>> blocks;
};
TORCH_MODULE(Generator);

// The reconstruction target's normalisation, fixed from the training split.
struct TargetNorm {
  double psd_p99 = 1.0;                  // the authors' log(psd / p99 + 1e-2) - 0.5 log(1e-2)
  double onset_p99 = 1.0;                // the same for the onset PSDs (all windows)
  double stft_mean = 0, stft_std = 1;    // the STFT ablation's standardisation
};

// A model directory: model.pt (the weights) and manifest.json (config,
// normalisation, provenance, metrics).
struct DafModel {
  ModelConfig config;
  TargetNorm norm;
  Encoder encoder{nullptr};
  Generator generator{nullptr};  // null for the modular predictor
  std::optional<BeliefCalibration> belief;  // the manifest's "belief" (belief_fit.hpp)
  nlohmann::json manifest;

  explicit DafModel(const ModelConfig& c);
  void eval();
  // Normalised target of raw PSDs (N x 258) or specs (N x 2 x bands x frames).
  torch::Tensor psd_target(const torch::Tensor& psd) const;
  torch::Tensor stft_target(const torch::Tensor& spec) const;
  // The generator's target for a model with a PSD target, from the raw
  // spectra (N x input.spectra_size(): the clip's PSD, then the onset's).
  torch::Tensor spectra_target(const torch::Tensor& spectra) const;
  // The encoder on a batch, its range cues computed from the raw spectra.
  EncoderOutput encode(const torch::Tensor& spec, const torch::Tensor& xcorr, const torch::Tensor& spectra);

  // Writes model.pt and manifest.json (with `manifest` merged in) atomically.
  void save(const std::string& dir) const;
  // Throws ModelError naming the file and what is wrong: missing, corrupt,
  // truncated, or weights that do not match the manifest's architecture.
  static DafModel load(const std::string& dir);
};


}  // namespace daf::model
