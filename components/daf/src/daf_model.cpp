#include "daf/model/daf_model.hpp"


#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "daf/io/atomic_file.hpp"

namespace fs = std::filesystem;

namespace daf::model {

// ---- config ----

nlohmann::json to_json(const ModelConfig& c) {
  const auto& in = c.input;
  return {{"input", {{"bands", in.bands}, {"frames", in.frames}, {"frame_pool", in.frame_pool}, {"onset_db", in.onset_db},
                     {"xcorr_window", in.xcorr_window}, {"max_lag", in.max_lag}, {"log_floor", in.log_floor},
                     {"onset_windows", in.onset_windows}}},
          {"latent_dim", c.latent_dim}, {"encoder_channels", c.encoder_channels}, {"encoder_hidden", c.encoder_hidden},
          {"dropout", c.dropout}, {"generator", c.generator}, {"target", c.target},
          {"generator_width", c.generator_width}, {"generator_blocks", c.generator_blocks},
          {"fourier_frequencies", c.fourier_frequencies}, {"fourier_max_wavelength_m", c.fourier_max_wavelength_m},
          {"fourier_min_wavelength_m", c.fourier_min_wavelength_m}, {"polar_embedding", c.polar_embedding},
          {"range_cue_bands", c.range_cue_bands}, {"position_mixture", c.position_mixture}};
}

ModelConfig model_config_from_json(const nlohmann::json& j) {
  try {
    ModelConfig c;
    const auto& in = j.at("input");
    c.input.bands = in.at("bands");
    c.input.frames = in.at("frames");
    c.input.frame_pool = in.at("frame_pool");
    c.input.onset_db = in.at("onset_db");
    c.input.xcorr_window = in.at("xcorr_window");
    c.input.max_lag = in.at("max_lag");
    c.input.log_floor = in.at("log_floor");
    c.input.onset_windows = in.value("onset_windows", std::vector<int>{});  // the new keys are absent from older manifests
    c.latent_dim = j.at("latent_dim");
    c.encoder_channels = j.at("encoder_channels").get<std::vector<int>>();
    c.encoder_hidden = j.at("encoder_hidden");
    c.dropout = j.at("dropout");
    c.generator = j.at("generator");
    c.target = j.at("target");
    c.generator_width = j.at("generator_width");
    c.generator_blocks = j.at("generator_blocks");
    c.fourier_frequencies = j.at("fourier_frequencies");
    c.fourier_max_wavelength_m = j.at("fourier_max_wavelength_m");
    c.fourier_min_wavelength_m = j.at("fourier_min_wavelength_m");
    c.polar_embedding = j.at("polar_embedding");
    c.range_cue_bands = j.value("range_cue_bands", 0);
    c.position_mixture = j.value("position_mixture", 0);
    if (!(c.fourier_min_wavelength_m > 0) || c.fourier_max_wavelength_m < c.fourier_min_wavelength_m)
      throw ModelError("fourier wavelengths must satisfy 0 < min <= max");
    const int pools = 1 << c.encoder_channels.size();
    if (c.input.bands <= 0 || 256 % c.input.bands || c.input.bands % pools || c.input.frames % pools)
      throw ModelError("input bands must divide 256, and bands and frames must be multiples of 2^(conv layers)");
    if (c.target != "psd" && c.target != "psd+onset" && c.target != "stft")
      throw ModelError("target must be psd, psd+onset or stft, got " + c.target);
    for (const int w : c.input.onset_windows)
      if (w < 256) throw ModelError("input onset_windows must each be at least 256 samples (one Welch segment)");
    if ((c.target == "psd+onset" || c.range_cue_bands > 0) && c.input.onset_windows.empty())
      throw ModelError("target psd+onset and range_cue_bands need input onset_windows");
    if (c.range_cue_bands < 0 || (c.range_cue_bands > 0 && 128 % c.range_cue_bands))
      throw ModelError("range_cue_bands must be 0 or divide 128");
    if (c.position_mixture < 0) throw ModelError("position_mixture must be 0 (none) or a number of components");
    if (c.latent_dim < 1 || c.generator_width < 1 || c.encoder_channels.empty())
      throw ModelError("latent_dim, generator_width and encoder_channels must be positive");
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw ModelError(std::string("model config: ") + e.what());
  }
}

// ---- encoder ----

EncoderImpl::EncoderImpl(const ModelConfig& c) {
  input_norm = register_module("input_norm", torch::nn::BatchNorm2d(2));
  convs = torch::nn::Sequential();
  int prev = 2;
  for (int ch : c.encoder_channels) {
    convs->push_back(torch::nn::Conv2d(torch::nn::Conv2dOptions(prev, ch, 3).padding(1).bias(false)));
    convs->push_back(torch::nn::BatchNorm2d(ch));
    convs->push_back(torch::nn::LeakyReLU(torch::nn::LeakyReLUOptions().negative_slope(0.1)));
    convs->push_back(torch::nn::MaxPool2d(torch::nn::MaxPool2dOptions(2)));
    prev = ch;
  }
  register_module("convs", convs);
  const int pools = 1 << c.encoder_channels.size();
  const int cues = 2 * c.range_cue_bands * static_cast<int>(c.input.onset_windows.size());
  const int flat = prev * (c.input.bands / pools) * (c.input.frames / pools) + c.input.xcorr_size() + cues;
  hidden = register_module("hidden", torch::nn::Linear(flat, c.encoder_hidden));
  dropout = register_module("dropout", torch::nn::Dropout(c.dropout));
  position = register_module("position", torch::nn::Linear(c.encoder_hidden, 2));
  material = register_module("material", torch::nn::Linear(c.encoder_hidden, kNumMaterials));
  category = register_module("category", torch::nn::Linear(c.encoder_hidden, kNumCategories));
  mu = register_module("mu", torch::nn::Linear(c.encoder_hidden, c.latent_dim));
  logvar = register_module("logvar", torch::nn::Linear(c.encoder_hidden, c.latent_dim));
  mixture_components_ = c.position_mixture;
  if (mixture_components_ > 0)
    mixture = register_module("mixture", torch::nn::Linear(c.encoder_hidden, mixture_components_ * kMixtureParams));
}

EncoderOutput EncoderImpl::forward(const torch::Tensor& spec, const torch::Tensor& xcorr, const torch::Tensor& cues) {
  auto h = convs->forward(input_norm->forward(spec)).flatten(1);
  h = torch::leaky_relu(hidden->forward(cues.defined() ? torch::cat({h, xcorr, cues}, 1) : torch::cat({h, xcorr}, 1)), 0.1);
  h = dropout->forward(h);
  EncoderOutput out{position->forward(h), material->forward(h), category->forward(h), mu->forward(h), logvar->forward(h), {}};
  if (mixture) out.mixture = mixture->forward(h).view({-1, mixture_components_, kMixtureParams});
  return out;
}

// ---- generator ----

GeneratorImpl::GeneratorImpl(const ModelConfig& c) {
  const int f = c.fourier_frequencies;
  const double lmax = c.fourier_max_wavelength_m, lmin = c.fourier_min_wavelength_m;
  std::vector<float> w(static_cast<std::size_t>(f));
  for (int k = 0; k < f; ++k) {
    const double wavelength = lmax * std::pow(lmin / lmax, f > 1 ? static_cast<double>(k) / (f - 1) : 0.0);
    w[static_cast<std::size_t>(k)] = static_cast<float>(2 * M_PI / wavelength);
  }
  frequencies = register_buffer("frequencies", torch::tensor(w));
  const int width = c.generator_width;
  polar_ = c.polar_embedding;
  from_position = register_module("from_position", torch::nn::Linear(c.embedding_size(), width));
  from_code = register_module("from_code",
                              torch::nn::Linear(torch::nn::LinearOptions(kNumMaterials + kNumCategories + c.latent_dim, width).bias(false)));
  for (int b = 0; b < c.generator_blocks; ++b) {
    auto l1 = register_module("block" + std::to_string(b) + "_a", torch::nn::Linear(width, width));
    auto l2 = register_module("block" + std::to_string(b) + "_b", torch::nn::Linear(width, width));
    blocks.emplace_back(l1, l2);
  }
  output = register_module("output", torch::nn::Linear(width, c.target_size()));
}

// Range is softened by kRangeSoftening so the bearing stays smooth at the agent.
constexpr double kRangeSoftening = 0.1;

torch::Tensor GeneratorImpl::embed(const torch::Tensor& p) const {
  auto phase = p.unsqueeze(2) * frequencies.view({1, 1, -1});  // B x 2 x F
  std::vector<torch::Tensor> parts{p / 5.0};
  if (polar_) {
    const auto r = torch::sqrt(p.pow(2).sum(1, true) + kRangeSoftening * kRangeSoftening);
    parts.push_back(r / 5.0);
    parts.push_back(p / r);
  }
  parts.push_back(torch::sin(phase).flatten(1));
  parts.push_back(torch::cos(phase).flatten(1));
  return torch::cat(parts, 1);
}

torch::Tensor GeneratorImpl::position_features(const torch::Tensor& p) { return from_position->forward(embed(p)); }

torch::Tensor GeneratorImpl::code_features(const torch::Tensor& m, const torch::Tensor& c, const torch::Tensor& z) {
  return from_code->forward(torch::cat({m, c, z}, 1));
}

torch::Tensor GeneratorImpl::trunk(torch::Tensor h) {
  h = torch::leaky_relu(h, 0.1);
  for (auto& [a, b] : blocks) h = h + torch::leaky_relu(b->forward(torch::leaky_relu(a->forward(h), 0.1)), 0.1);
  return h;
}

std::pair<torch::Tensor, torch::Tensor> GeneratorImpl::jacobian(const torch::Tensor& p, const torch::Tensor& cl,
                                                                const torch::Tensor& ml, const torch::Tensor& z,
                                                                const std::array<bool, 4>& wanted_blocks) {
  torch::NoGradGuard no_grad;
  const long latent = z.numel(), n_in = 2 + kNumCategories + kNumMaterials + latent;
  // Tangents of the first layer's inputs, one row per input direction.
  const auto pv = p.view({2});
  const auto phase = pv.unsqueeze(1) * frequencies.view({1, -1});  // 2 x F
  const long f = frequencies.numel();
  const long pre = polar_ ? 5 : 2;  // p / 5, then r / 5 and p / r
  auto d_embed = torch::zeros({2, pre + 4 * f});  // d embed / d p_k
  for (long k = 0; k < 2; ++k) {
    d_embed[k][k] = 1.0 / 5.0;
    d_embed[k].slice(0, pre + k * f, pre + (k + 1) * f) = frequencies * torch::cos(phase[k]);
    d_embed[k].slice(0, pre + 2 * f + k * f, pre + 2 * f + (k + 1) * f) = -frequencies * torch::sin(phase[k]);
  }
  if (polar_) {
    const double x = pv[0].item<double>(), y = pv[1].item<double>(), e2 = kRangeSoftening * kRangeSoftening;
    const double r = std::sqrt(x * x + y * y + e2), r3 = r * r * r;
    d_embed[0][2] = x / r / 5.0;
    d_embed[1][2] = y / r / 5.0;
    d_embed[0][3] = (y * y + e2) / r3;  // d(x/r)/dx
    d_embed[1][3] = -x * y / r3;
    d_embed[0][4] = -x * y / r3;        // d(y/r)/dx
    d_embed[1][4] = (x * x + e2) / r3;
  }
  const auto sc = torch::softmax(cl.view({-1}), 0), sm = torch::softmax(ml.view({-1}), 0);
  const auto jc = torch::diag(sc) - torch::outer(sc, sc);  // d softmax / d logits (symmetric)
  const auto jm = torch::diag(sm) - torch::outer(sm, sm);
  auto d_code = torch::zeros({n_in, kNumMaterials + kNumCategories + latent});  // code = [m, c, z]
  d_code.slice(0, 2, 2 + kNumCategories).slice(1, kNumMaterials, kNumMaterials + kNumCategories) = jc;
  d_code.slice(0, 2 + kNumCategories, 2 + kNumCategories + kNumMaterials).slice(1, 0, kNumMaterials) = jm;
  d_code.slice(0, 2 + kNumCategories + kNumMaterials).slice(1, kNumMaterials + kNumCategories) = torch::eye(latent);
  // Only the wanted directions go through the network.
  const long sizes[4] = {2, kNumCategories, kNumMaterials, latent};
  std::vector<long> rows;
  for (long b = 0, first = 0; b < 4; first += sizes[b], ++b)
    for (long k = 0; wanted_blocks[static_cast<std::size_t>(b)] && k < sizes[b]; ++k) rows.push_back(first + k);
  const auto wanted = torch::tensor(rows, torch::kLong);
  auto slope = [](const torch::Tensor& x) { return torch::where(x > 0, torch::ones_like(x), torch::full_like(x, 0.1)); };
  // Primal pass and tangent pass side by side.
  const auto h0 = position_features(p.view({1, 2})) + code_features(sm.view({1, -1}), sc.view({1, -1}), z.view({1, -1}));
  auto dh = torch::zeros({n_in, h0.size(1)});
  dh.slice(0, 0, 2) = torch::matmul(d_embed, from_position->weight.t());
  dh = (dh + torch::matmul(d_code, from_code->weight.t())).index_select(0, wanted);
  auto h = torch::leaky_relu(h0, 0.1);
  dh = dh * slope(h0);
  for (auto& [a, b] : blocks) {
    const auto pa = a->forward(h);
    const auto u = torch::leaky_relu(pa, 0.1);
    const auto du = torch::matmul(dh, a->weight.t()) * slope(pa);
    const auto pb = b->forward(u);
    h = h + torch::leaky_relu(pb, 0.1);
    dh = dh + torch::matmul(du, b->weight.t()) * slope(pb);
  }
  return {output->forward(h).view({-1}), torch::matmul(dh, output->weight.t()).t().contiguous()};
}

torch::Tensor GeneratorImpl::forward(const torch::Tensor& p, const torch::Tensor& m, const torch::Tensor& c,
                                     const torch::Tensor& z) {
  return output->forward(trunk(position_features(p) + code_features(m, c, z)));
}

// ---- the model and its files ----

DafModel::DafModel(const ModelConfig& c) : config(c), encoder(c) {
  if (c.generator) generator = Generator(c);
}

void DafModel::eval() {
  encoder->eval();
  if (generator) generator->eval();
}

torch::Tensor DafModel::psd_target(const torch::Tensor& psd) const {
  return torch::log(psd / norm.psd_p99 + 1e-2) - 0.5 * std::log(1e-2);
}

torch::Tensor DafModel::stft_target(const torch::Tensor& spec) const {
  return (torch::avg_pool2d(spec, 2).flatten(1) - norm.stft_mean) / norm.stft_std;
}

namespace {

// The onset PSDs (every window's, one after the other), normalised as the clip's.
torch::Tensor onset_log_psd(const torch::Tensor& spectra, double p99) {
  return torch::log(spectra.slice(1, 258) / p99 + 1e-2) - 0.5 * std::log(1e-2);
}

}  // namespace

torch::Tensor DafModel::spectra_target(const torch::Tensor& spectra) const {
  const auto whole = psd_target(spectra.slice(1, 0, 258));
  return config.target == "psd+onset" ? torch::cat({whole, onset_log_psd(spectra, norm.onset_p99)}, 1) : whole;
}

EncoderOutput DafModel::encode(const torch::Tensor& spec, const torch::Tensor& xcorr, const torch::Tensor& spectra) {
  torch::Tensor cues;
  if (config.range_cue_bands > 0) {
    // Per window and ear, bins 0..127 pooled: the onset's level against the clip's.
    const long windows = static_cast<long>(config.input.onset_windows.size());
    const auto whole = psd_target(spectra.slice(1, 0, 258)).view({-1, 1, 258});
    const auto ratio = (onset_log_psd(spectra, norm.onset_p99).view({-1, windows, 258}) - whole).view({-1, 2 * windows, 129});
    cues = torch::avg_pool1d(ratio.slice(2, 0, 128), 128 / config.range_cue_bands).flatten(1);
  }
  return encoder->forward(spec, xcorr, cues);
}

namespace {

NamedTensors named_state(const DafModel& m) {
  NamedTensors out;
  append_state(out, "encoder.", *m.encoder);
  if (m.generator) append_state(out, "generator.", *m.generator);
  return out;
}

}  // namespace

void DafModel::save(const std::string& dir) const {
  nlohmann::json m = manifest;
  m["model"] = to_json(config);
  m["normalisation"] = {{"psd_p99", norm.psd_p99}, {"onset_p99", norm.onset_p99}, {"stft_mean", norm.stft_mean},
                        {"stft_std", norm.stft_std}};
  if (belief) m["belief"] = belief->to_json();
  write_model_files(dir, named_state(*this), m);
}

DafModel DafModel::load(const std::string& dir) {
  const std::string manifest_file = dir + "/manifest.json";
  const nlohmann::json m = read_manifest(dir);
  ModelConfig config;
  try {
    config = model_config_from_json(m.at("model"));
  } catch (const std::exception& e) {
    throw ModelError(manifest_file + ": " + e.what());
  }
  DafModel model(config);
  model.manifest = m;
  try {
    const auto& n = m.at("normalisation");
    model.norm = {n.at("psd_p99"), n.value("onset_p99", 1.0), n.at("stft_mean"), n.at("stft_std")};
  } catch (const nlohmann::json::exception& e) {
    throw ModelError(manifest_file + ": normalisation: " + e.what());
  }
  if (m.contains("belief")) {
    try {
      model.belief = BeliefCalibration::from_json(m.at("belief"));
    } catch (const ModelError& e) {
      throw ModelError(manifest_file + ": " + e.what());
    }
  }
  read_weights(dir, m, named_state(model));
  model.eval();
  return model;
}

}  // namespace daf::model
