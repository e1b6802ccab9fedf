#include "daf/model/training.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "daf/model/belief_fit.hpp"
#include "daf/model/checkpoint.hpp"
#include "daf/model/inference.hpp"

namespace daf::model {

// ---- config ----

TrainConfig TrainConfig::from(const config::Config& c) {
  c.require_only({"model", "loss_weights", "epochs", "batch_size", "learning_rate", "final_learning_rate_fraction",
                  "position_noise_m", "weight_decay", "augment_mirror", "seed", "threads", "train_split",
                  "val_split"});
  TrainConfig t;
  const auto m = c.child_or_empty("model");
  m.require_only({"input", "latent_dim", "encoder_channels", "encoder_hidden", "dropout", "generator", "target",
                  "generator_width", "generator_blocks", "fourier_frequencies", "fourier_max_wavelength_m",
                  "fourier_min_wavelength_m", "polar_embedding", "range_cue_bands", "position_mixture"});
  auto& mc = t.model;
  const auto in = m.child_or_empty("input");
  in.require_only({"bands", "frames", "frame_pool", "onset_db", "xcorr_window", "max_lag", "onset_windows"});
  mc.input.bands = in.get_or("bands", mc.input.bands);
  mc.input.frames = in.get_or("frames", mc.input.frames);
  mc.input.frame_pool = in.get_or("frame_pool", mc.input.frame_pool);
  mc.input.onset_db = in.get_or("onset_db", mc.input.onset_db);
  mc.input.xcorr_window = in.get_or("xcorr_window", mc.input.xcorr_window);
  mc.input.max_lag = in.get_or("max_lag", mc.input.max_lag);
  mc.input.onset_windows = in.get_or("onset_windows", mc.input.onset_windows);
  mc.latent_dim = m.get_or("latent_dim", mc.latent_dim);
  mc.encoder_channels = m.get_or("encoder_channels", mc.encoder_channels);
  mc.encoder_hidden = m.get_or("encoder_hidden", mc.encoder_hidden);
  mc.dropout = m.get_or("dropout", mc.dropout);
  mc.generator = m.get_or("generator", mc.generator);
  mc.target = m.get_or("target", mc.target);
  mc.generator_width = m.get_or("generator_width", mc.generator_width);
  mc.generator_blocks = m.get_or("generator_blocks", mc.generator_blocks);
  mc.fourier_frequencies = m.get_or("fourier_frequencies", mc.fourier_frequencies);
  mc.fourier_max_wavelength_m = m.get_or("fourier_max_wavelength_m", mc.fourier_max_wavelength_m);
  mc.fourier_min_wavelength_m = m.get_or("fourier_min_wavelength_m", mc.fourier_min_wavelength_m);
  mc.polar_embedding = m.get_or("polar_embedding", mc.polar_embedding);
  mc.range_cue_bands = m.get_or("range_cue_bands", mc.range_cue_bands);
  mc.position_mixture = m.get_or("position_mixture", mc.position_mixture);
  try {
    model_config_from_json(daf::model::to_json(mc));  // the architecture's own checks
  } catch (const ModelError& e) {
    m.fail("", e.what());
  }
  const auto w = c.child_or_empty("loss_weights");
  w.require_only({"category", "material", "position", "kl", "reconstruction", "position_nll"});
  t.weights = {w.get_or("category", 0.5), w.get_or("material", 0.5), w.get_or("position", 1.0), w.get_or("kl", 1e-2),
               w.get_or("reconstruction", 10.0), w.get_or("position_nll", 0.0)};
  if (t.weights.position_nll > 0 && mc.position_mixture == 0)
    w.fail("position_nll", "needs model.position_mixture (the head whose likelihood it weighs)");
  t.epochs = c.get_or("epochs", t.epochs);
  t.batch_size = c.get_or("batch_size", t.batch_size);
  t.learning_rate = c.get_or("learning_rate", t.learning_rate);
  t.final_learning_rate_fraction = c.get_or("final_learning_rate_fraction", t.final_learning_rate_fraction);
  t.position_noise_m = c.get_or("position_noise_m", t.position_noise_m);
  t.weight_decay = c.get_or("weight_decay", t.weight_decay);
  t.augment_mirror = c.get_or("augment_mirror", t.augment_mirror);
  t.seed = c.get_or("seed", t.seed);
  t.threads = c.get_or("threads", t.threads);
  t.train_split = c.get_or("train_split", t.train_split);
  t.val_split = c.get_or("val_split", t.val_split);
  if (t.epochs < 1) c.fail("epochs", "must be at least 1");
  if (t.batch_size < 2) c.fail("batch_size", "must be at least 2 (batch normalisation)");
  if (!(t.learning_rate > 0)) c.fail("learning_rate", "must be positive");
  return t;
}

nlohmann::json TrainConfig::to_json() const {
  return {{"model", daf::model::to_json(model)},
          {"loss_weights", {{"category", weights.category}, {"material", weights.material}, {"position", weights.position},
                            {"kl", weights.kl}, {"reconstruction", weights.reconstruction},
                            {"position_nll", weights.position_nll}}},
          {"epochs", epochs}, {"batch_size", batch_size}, {"learning_rate", learning_rate},
          {"final_learning_rate_fraction", final_learning_rate_fraction}, {"position_noise_m", position_noise_m},
          {"weight_decay", weight_decay}, {"augment_mirror", augment_mirror},
          {"seed", seed}, {"train_split", train_split}, {"val_split", val_split}};
}

namespace {

using Clock = std::chrono::steady_clock;

TargetNorm fit_norm(const InputBatch& train) {
  TargetNorm n;
  auto psd = train.psd.flatten().contiguous();
  const long k = static_cast<long>(0.99 * static_cast<double>(psd.numel() - 1));
  n.psd_p99 = std::get<0>(psd.kthvalue(k + 1)).item<double>();
  if (train.psd.size(1) > 258) {  // the onset PSDs, on their own scale
    auto onset = train.psd.slice(1, 258).flatten().contiguous();
    n.onset_p99 = std::get<0>(onset.kthvalue(static_cast<long>(0.99 * static_cast<double>(onset.numel() - 1)) + 1)).item<double>();
  }
  const auto pooled = torch::avg_pool2d(train.spec, 2);
  n.stft_mean = pooled.mean().item<double>();
  n.stft_std = pooled.std().item<double>();
  return n;
}

struct Labels {
  torch::Tensor category, material, position;
};

Labels gather_labels(const SoundDataset& d, const std::vector<std::size_t>& idx) {
  std::vector<long> cat, mat;
  std::vector<float> pos;
  for (auto i : idx) {
    cat.push_back(d.labels[i].category);
    mat.push_back(d.labels[i].material);
    pos.insert(pos.end(), d.labels[i].ego.begin(), d.labels[i].ego.end());
  }
  return {torch::tensor(cat, torch::kLong), torch::tensor(mat, torch::kLong), torch::tensor(pos).view({-1, 2})};
}

void set_mode(DafModel& m, bool train) {
  m.encoder->train(train);
  if (m.generator) m.generator->train(train);
}

// Mirrors a random half of the batch left-right: the ears swap (spec
// channels, each PSD's halves), the correlation reverses, ego y changes sign.
void mirror_half(torch::Tensor& spec, torch::Tensor& xcorr, torch::Tensor& spectra, Labels& y) {
  const auto flip = torch::rand({spec.size(0)}) < 0.5;
  const auto f4 = flip.view({-1, 1, 1, 1}), f2 = flip.view({-1, 1});
  spec = torch::where(f4, spec.flip({1}), spec);
  xcorr = torch::where(f2, xcorr.flip({1}), xcorr);
  const long parts = spectra.size(1) / 258;
  spectra = torch::where(f2, spectra.view({-1, parts, 2, 129}).flip({2}).reshape({-1, spectra.size(1)}), spectra);
  y.position = torch::where(f2, y.position * torch::tensor({1.0f, -1.0f}).view({1, 2}), y.position);
}

torch::Tensor generator_target(const DafModel& m, const torch::Tensor& spec, const torch::Tensor& spectra) {
  return m.config.psd_target() ? m.spectra_target(spectra) : m.stft_target(spec);
}

// The loss of one batch; the map gets each (weighted-free) term.
torch::Tensor batch_loss(DafModel& model, const TrainConfig& cfg, const torch::Tensor& spec, const torch::Tensor& xcorr,
                         const torch::Tensor& spectra, const Labels& y, std::map<std::string, double>& terms) {
  const auto out = model.encode(spec, xcorr, spectra);
  const auto position = y.position + cfg.position_noise_m * torch::randn_like(y.position);
  const auto ce_cat = torch::nn::functional::cross_entropy(out.category, y.category);
  const auto ce_mat = torch::nn::functional::cross_entropy(out.material, y.material);
  const auto mse_pos = torch::mse_loss(out.position, position);
  auto loss = cfg.weights.category * ce_cat + cfg.weights.material * ce_mat + cfg.weights.position * mse_pos;
  terms["category"] += ce_cat.item<double>();
  terms["material"] += ce_mat.item<double>();
  terms["position"] += mse_pos.item<double>();
  if (out.mixture.defined()) {
    const auto nll = -mixture_log_density(out.mixture, position.unsqueeze(1)).mean();
    if (cfg.weights.position_nll > 0) loss = loss + cfg.weights.position_nll * nll;
    terms["position_nll"] += nll.item<double>();
  }
  if (model.generator) {
    // Reparameterisation: z = mu + sigma * eps keeps the sample differentiable.
    const auto z = out.mu + torch::exp(0.5 * out.logvar) * torch::randn_like(out.mu);
    const auto kl = -0.5 * torch::sum(1 + out.logvar - out.mu.pow(2) - out.logvar.exp()) / spec.size(0);
    const auto pred = model.generator->forward(position, torch::softmax(out.material, 1), torch::softmax(out.category, 1), z);
    const auto recon = torch::mse_loss(pred, generator_target(model, spec, spectra));
    loss = loss + cfg.weights.kl * kl + cfg.weights.reconstruction * recon;
    terms["kl"] += kl.item<double>();
    terms["reconstruction"] += recon.item<double>();
  }
  terms["total"] += loss.item<double>();
  return loss;
}

nlohmann::json dataset_provenance(const SoundDataset& d) {
  nlohmann::json j = {{"dir", d.dir}, {"count", d.size()}, {"input", d.spec.describe()}};
  for (const char* s : {"train", "val", "test"}) j["split_counts"][s] = d.indices(s).size();
  const auto desc = read_json_or_null(d.dir + "/dataset.json");
  if (!desc.is_null()) j["generated_by"] = desc;
  return j;
}

nlohmann::json run_key(const TrainConfig& cfg, const SoundDataset& d) {
  return {{"config", cfg.to_json()}, {"dataset_count", d.size()}, {"dataset_input", d.spec.describe()}};
}

}  // namespace

double reconstruction_mse(DafModel& model, const SoundDataset& d, const std::vector<std::size_t>& idx) {
  if (!model.generator || idx.empty()) return 0;
  torch::NoGradGuard no_grad;
  model.eval();
  double sum = 0;
  for (std::size_t s = 0; s < idx.size(); s += 64) {
    const std::vector<std::size_t> part(idx.begin() + static_cast<long>(s),
                                        idx.begin() + static_cast<long>(std::min(idx.size(), s + 64)));
    const auto b = gather_inputs(d, part);
    const auto y = gather_labels(d, part);
    const auto out = model.encode(b.spec, b.xcorr, b.psd);
    const auto pred = model.generator->forward(y.position, torch::softmax(out.material, 1),
                                               torch::softmax(out.category, 1), out.mu);
    sum += torch::mse_loss(pred, generator_target(model, b.spec, b.psd)).item<double>() * static_cast<double>(part.size());
  }
  return sum / static_cast<double>(idx.size());
}

DafModel train_model(const SoundDataset& data, const TrainConfig& cfg, const std::string& out_dir,
                     const TrainCallbacks& cb) {
  const int threads = cfg.threads > 0 ? cfg.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  configure_torch(threads);
  const auto train_idx = data.indices(cfg.train_split), val_idx = data.indices(cfg.val_split);
  if (train_idx.size() < static_cast<std::size_t>(cfg.batch_size))
    throw ModelError(data.dir + ": split '" + cfg.train_split + "' has " + std::to_string(train_idx.size()) +
                     " instances, fewer than one batch");
  const auto key = run_key(cfg, data);
  Checkpoint ckpt(out_dir, key);
  if (ckpt.finished()) return DafModel::load(out_dir);
  ckpt.open();
  const bool resume = ckpt.resuming();
  torch::manual_seed(cfg.seed);
  DafModel model = resume ? DafModel::load(ckpt.dir()) : DafModel(cfg.model);
  const auto train = gather_inputs(data, train_idx);
  if (!resume) model.norm = fit_norm(train);
  const auto labels = gather_labels(data, train_idx);

  std::vector<torch::Tensor> params = model.encoder->parameters();
  if (model.generator) {
    auto g = model.generator->parameters();
    params.insert(params.end(), g.begin(), g.end());
  }
  torch::optim::Adam opt(params, torch::optim::AdamOptions(cfg.learning_rate).weight_decay(cfg.weight_decay));
  const int start = ckpt.restore(opt);
  if (resume && cb.resumed) cb.resumed(start);

  const long n = static_cast<long>(train_idx.size());
  const long batches = n / cfg.batch_size;  // the last partial batch is dropped (batch normalisation)
  for (int epoch = start; epoch < cfg.epochs; ++epoch) {
    const auto t0 = Clock::now();
    const double lr = set_cosine_learning_rate<torch::optim::Adam, torch::optim::AdamOptions>(
        opt, cfg.learning_rate, cfg.final_learning_rate_fraction, epoch, cfg.epochs);
    torch::manual_seed(cfg.seed * 1000003 + static_cast<std::uint64_t>(epoch));  // resume draws the same batches
    const auto perm = torch::randperm(n, torch::kLong);
    set_mode(model, true);
    std::map<std::string, double> terms;
    for (long b = 0; b < batches; ++b) {
      const auto idx = perm.slice(0, b * cfg.batch_size, (b + 1) * cfg.batch_size);
      Labels y{labels.category.index_select(0, idx), labels.material.index_select(0, idx),
                     labels.position.index_select(0, idx)};
      auto spec = train.spec.index_select(0, idx), xcorr = train.xcorr.index_select(0, idx);
      auto spectra = train.psd.index_select(0, idx);
      if (cfg.augment_mirror) mirror_half(spec, xcorr, spectra, y);
      opt.zero_grad();
      auto loss = batch_loss(model, cfg, spec, xcorr, spectra, y, terms);
      loss.backward();
      opt.step();
      if (cb.batch) {
        std::map<std::string, double> mean;
        for (const auto& [k, v] : terms) mean[k] = v / static_cast<double>(b + 1);
        cb.batch(epoch, static_cast<std::size_t>(b + 1), static_cast<std::size_t>(batches), mean);
      }
    }
    EpochReport r;
    r.epoch = epoch + 1;
    r.epochs = cfg.epochs;
    r.learning_rate = lr;
    for (const auto& [k, v] : terms) r.train_loss[k] = v / static_cast<double>(batches);
    if (!val_idx.empty()) {
      std::vector<SoundEstimate> est;
      for (const auto& inf : infer(model, data, val_idx)) est.push_back(inf.estimate);
      r.val = score(est, data, val_idx);
      r.val_reconstruction_mse = reconstruction_mse(model, data, val_idx);
    }
    r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    model.save(ckpt.dir());
    ckpt.commit(opt, epoch + 1, r.seconds,
                {{"epoch", r.epoch}, {"seconds", r.seconds}, {"learning_rate", lr}, {"train_loss", r.train_loss},
                 {"val", to_json(r.val)}, {"val_reconstruction_mse", r.val_reconstruction_mse}});
    if (cb.epoch) cb.epoch(r);
    if (cb.stop_after_epoch && epoch + 1 < cfg.epochs && cb.stop_after_epoch(epoch + 1))
      throw TrainingStopped(ckpt.dir() + ": stopped after epoch " + std::to_string(epoch + 1) + "; run again to resume");
  }

  // The belief's calibration, on the validation rooms (belief_fit.hpp).
  if (!val_idx.empty()) model.belief = fit_belief(model, data, val_idx);
  const auto test_idx = data.indices("test");
  nlohmann::json metrics;
  for (const auto& [name, idx] : {std::pair{std::string("val"), val_idx}, std::pair{std::string("test"), test_idx}}) {
    if (idx.empty()) continue;
    std::vector<SoundEstimate> est;
    for (const auto& inf : infer(model, data, idx)) est.push_back(inf.estimate);
    metrics[name] = to_json(score(est, data, idx));
    if (model.generator) metrics[name]["reconstruction_mse"] = reconstruction_mse(model, data, idx);
  }
  model.manifest = {{"kind", cfg.model.generator ? "daf" : "modular_predictor"},
                    {"run_key", key},
                    {"training", {{"config", cfg.to_json()}, {"dataset", dataset_provenance(data)}, {"seconds", ckpt.seconds()},
                                  {"threads", threads}, {"machine", machine_description()},
                                  {"history", ckpt.history()}}},
                    {"metrics", metrics}};
  model.save(out_dir);
  ckpt.remove();
  return model;
}

}  // namespace daf::model
