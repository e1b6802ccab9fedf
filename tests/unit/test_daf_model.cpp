// The DAF's parts against independent truth: the generator's Jacobian
// against LibTorch autograd, the loss map's quadratic form against the plain
// MSE, minima on a hand-made map, model files that are corrupt, truncated or
// mismatched, deterministic resumable training, and the metrics by hand.
#include <cmath>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "daf/model/belief_renderer.hpp"
#include "daf/model/inference.hpp"
#include "daf/model/loss_map.hpp"
#include "daf/model/sound_metrics.hpp"
#include "daf/model/training.hpp"

namespace {

using namespace daf::model;
namespace fs = std::filesystem;

ModelConfig small_config() {
  ModelConfig c;
  c.input.bands = 16;
  c.input.frames = 16;
  c.encoder_channels = {4, 8};
  c.encoder_hidden = 16;
  c.latent_dim = 3;
  c.generator_width = 16;
  c.generator_blocks = 2;
  c.fourier_frequencies = 4;
  return c;
}

fs::path temp_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("daf_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Generator, JacobianEqualsAutograd) {
  configure_torch(1);
  torch::manual_seed(4);
  const auto c = small_config();
  Generator g(c);
  const auto p = torch::tensor({1.3f, -2.1f}), cl = torch::randn({30}), ml = torch::randn({10}), z = torch::randn({3});
  const auto [out, jac] = g->jacobian(p, cl, ml, z);
  // Autograd: one backward pass per output row.
  auto x = torch::cat({p, cl, ml, z}).requires_grad_(true);
  auto y = g->forward(x.slice(0, 0, 2).view({1, 2}), torch::softmax(x.slice(0, 32, 42), 0).view({1, -1}),
                      torch::softmax(x.slice(0, 2, 32), 0).view({1, -1}), x.slice(0, 42, 45).view({1, -1}))
               .view({-1});
  ASSERT_EQ(jac.sizes(), (std::vector<long>{258, 45}));
  EXPECT_LT((out - y.detach()).abs().max().item<float>(), 1e-5f);
  for (long i = 0; i < 258; i += 37) {
    const auto row = torch::autograd::grad({y[i]}, {x}, {}, true)[0];
    EXPECT_LT((jac[i] - row).abs().max().item<float>(), 1e-4f) << "row " << i;
  }
  // Only the position's columns: the same numbers.
  const auto [out2, jp] = g->jacobian(p, cl, ml, z, {true, false, false, false});
  ASSERT_EQ(jp.sizes(), (std::vector<long>{258, 2}));
  EXPECT_LT((jp - jac.slice(1, 0, 2)).abs().max().item<float>(), 1e-6f);
}

TEST(LossMap, QuadraticFormEqualsThePlainMse) {
  configure_torch(1);
  torch::manual_seed(5);
  DafModel m(small_config());
  m.norm.psd_p99 = 1e-4;
  LossMapGrid grid;
  grid.cells = 20;
  grid.resolution = 0.5;
  const LossMapRenderer r(m, grid);
  Inference inf;
  for (auto& v : inf.estimate.category) v = torch::randn({1}).item<float>();
  for (auto& v : inf.estimate.material) v = torch::randn({1}).item<float>();
  inf.mu = {0.3f, -0.2f, 1.0f};
  std::vector<float> psd(258);
  for (std::size_t k = 0; k < psd.size(); ++k) psd[k] = 1e-5f * (1 + static_cast<float>(k % 7));
  const auto map = r.render(inf, psd, {1, 2, 0.5});
  // Direct: the generator at every cell centre, MSE against the normalised PSD.
  torch::NoGradGuard g;
  std::vector<float> pos;
  for (int row = 0; row < grid.cells; ++row)
    for (int col = 0; col < grid.cells; ++col) {
      const auto e = grid.cell_centre(col, row);
      pos.insert(pos.end(), {static_cast<float>(e[0]), static_cast<float>(e[1])});
    }
  const long n = grid.cells * grid.cells;
  const auto out = m.generator->forward(
      torch::tensor(pos).view({-1, 2}),
      torch::softmax(torch::tensor(std::vector<float>(inf.estimate.material.begin(), inf.estimate.material.end())), 0).expand({n, 10}),
      torch::softmax(torch::tensor(std::vector<float>(inf.estimate.category.begin(), inf.estimate.category.end())), 0).expand({n, 30}),
      torch::tensor(inf.mu).expand({n, 3}));
  const auto mse = (out - m.psd_target(torch::tensor(psd).view({1, 258}))).pow(2).mean(1);
  for (long k = 0; k < n; ++k) EXPECT_NEAR(map.values[static_cast<std::size_t>(k)], mse[k].item<float>(), 1e-4 * (1 + mse[k].item<float>()));
  // Its cells are placed in the world by the agent's pose.
  const auto o = map.origin_world();
  EXPECT_NEAR(o[0], 1 + std::cos(0.5) * -5 - std::sin(0.5) * -5, 1e-9);
  EXPECT_NEAR(o[1], 2 + std::sin(0.5) * -5 + std::cos(0.5) * -5, 1e-9);
}

TEST(LossMap, MinimaAreLocalSeparatedAndBestFirst) {
  LossMapGrid g;
  g.cells = 10;
  g.resolution = 1.0;
  std::vector<float> v(100, 5.0f);
  v[2 * 10 + 2] = 1.0f;  // (col 2, row 2): the best
  v[2 * 10 + 3] = 1.5f;  // its neighbour: not a minimum
  v[7 * 10 + 7] = 2.0f;  // another basin
  v[7 * 10 + 8] = 2.0f;  // a plateau: counted once
  const auto m = find_minima(v, g, {0, 0, 0}, {5, 0.5});
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].col, 2);
  EXPECT_EQ(m[0].row, 2);
  EXPECT_FLOAT_EQ(m[0].value, 1.0f);
  EXPECT_EQ(m[1].row, 7);
  EXPECT_DOUBLE_EQ(m[0].ego[0], -2.5);  // cell centre: -5 + 2.5
  EXPECT_DOUBLE_EQ(m[0].world[0], -2.5);
  // A separation of 10 m keeps only the best.
  EXPECT_EQ(find_minima(v, g, {0, 0, 0}, {5, 10.0}).size(), 1u);
}

TEST(ModelFiles, RoundTripAndClearErrors) {
  configure_torch(1);
  const auto dir = temp_dir("files");
  DafModel m(small_config());
  m.norm.psd_p99 = 2.5e-5;
  m.save(dir.string());
  auto back = DafModel::load(dir.string());
  EXPECT_DOUBLE_EQ(back.norm.psd_p99, 2.5e-5);
  const auto spec = torch::randn({2, 2, 16, 16}), xc = torch::randn({2, 65});
  m.eval();
  EXPECT_TRUE(torch::allclose(m.encoder->forward(spec, xc).position, back.encoder->forward(spec, xc).position));

  const auto weights = dir / "model.pt";
  const auto size = fs::file_size(weights);
  auto expect_error = [&](const std::string& needle) {
    try {
      DafModel::load(dir.string());
      ADD_FAILURE() << "loaded; expected an error with '" << needle << "'";
    } catch (const ModelError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  fs::resize_file(weights, size / 2);
  expect_error("model.pt: " + std::to_string(size / 2) + " bytes, the manifest says " + std::to_string(size));
  m.save(dir.string());
  {  // one byte flipped, same size
    std::fstream f(weights, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<long>(size / 2));
    f.put('\x5a');
  }
  expect_error("checksum differs");
  // The manifest asks for another architecture than the weights hold.
  DafModel wide([] {
    auto c = small_config();
    c.generator_width = 24;
    return c;
  }());
  wide.save((dir / "wide").string());
  fs::copy_file(dir / "wide" / "manifest.json", dir / "manifest.json", fs::copy_options::overwrite_existing);
  m.save((dir / "narrow").string());
  fs::copy_file(dir / "narrow" / "model.pt", weights, fs::copy_options::overwrite_existing);
  {
    // The manifest's checksum describes the wide weights: make it match the narrow file.
    std::ifstream in(dir / "narrow" / "manifest.json");
    auto narrow = nlohmann::json::parse(in);
    std::ifstream in2(dir / "manifest.json");
    auto j = nlohmann::json::parse(in2);
    j["weights"] = narrow["weights"];
    std::ofstream(dir / "manifest.json") << j.dump();
  }
  expect_error("tensor 'generator.from_position.weight' is [16, 21], the manifest's architecture needs [24, 21]");
  std::ofstream(dir / "manifest.json") << "{not json";
  expect_error("manifest.json: not valid JSON");
  fs::remove(dir / "manifest.json");
  expect_error("manifest.json: cannot read");
  fs::remove_all(dir);
}

// A dataset of random inputs whose labels a network can learn: the
// category and position are written into the features.
SoundDataset synthetic_dataset(std::size_t n, const InputSpec& spec) {
  SoundDataset d;
  d.dir = "synthetic";
  d.spec = spec;
  std::mt19937 rng(9);
  std::normal_distribution<float> noise(0, 0.3f);
  for (std::size_t i = 0; i < n; ++i) {
    SoundLabel l;
    l.category = static_cast<int>(i % 30);
    l.material = static_cast<int>(i % 10);
    l.ego = {2 + static_cast<float>(i % 5), static_cast<float>(i % 7) - 3};
    l.split = i % 8 == 6 ? "val" : i % 8 == 7 ? "test" : "train";
    d.labels.push_back(l);
    // Category: a loud patch that survives the encoder's pooling: band group
    // (category mod 4), ear ((category / 4) mod 2), frame group (category / 8).
    const int band_group = l.category % 4, ear = (l.category / 4) % 2, frame_group = l.category / 8;
    for (int c = 0; c < 2; ++c)
      for (int b = 0; b < spec.bands; ++b)
        for (int f = 0; f < spec.frames; ++f)
          d.spec_data.push_back(noise(rng) + (b / 4 == band_group && c == ear && f / 4 == frame_group ? 3.0f : 0.0f));
    for (int k = 0; k < spec.xcorr_size(); ++k) d.xcorr_data.push_back(k == 3 ? l.ego[1] / 3 : noise(rng));
    for (int k = 0; k < spec.spectra_size(); ++k) d.psd_data.push_back(1e-6f * (1 + static_cast<float>((k + l.material) % 9)));
  }
  return d;
}

TEST(Training, TheMixtureHeadLearnsAndTheBeliefIsCalibrated) {
  auto cfg = TrainConfig{};
  cfg.model = small_config();
  cfg.model.input.onset_windows = {512, 1024};
  cfg.model.target = "psd+onset";
  cfg.model.range_cue_bands = 8;
  cfg.model.position_mixture = 2;
  cfg.weights.position_nll = 1.0;
  cfg.epochs = 8;
  cfg.learning_rate = 3e-3;
  cfg.batch_size = 16;
  cfg.threads = 1;
  const auto data = synthetic_dataset(800, cfg.model.input);
  const auto dir = temp_dir("train_mixture");
  auto m = train_model(data, cfg, dir.string());
  const auto& hist = m.manifest["training"]["history"];
  EXPECT_LT(hist[7]["train_loss"]["position_nll"].get<double>(), hist[0]["train_loss"]["position_nll"].get<double>() - 0.5);
  ASSERT_TRUE(m.belief);
  for (const char* r : {"encoder", "loss_map", "posterior"}) EXPECT_TRUE(m.belief->has(r)) << r;
  EXPECT_EQ(m.belief->gaussian_sigma_m, 0.0);  // the model has its head
  // The belief survives the manifest, and a sound's belief is a distribution.
  auto back = DafModel::load(dir.string());
  ASSERT_TRUE(back.belief);
  EXPECT_EQ(back.belief->to_json(), m.belief->to_json());
  const BeliefRenderer renderer(back);
  const auto inf = infer(back, data, {6});
  LossMap map;
  const auto b = renderer.render(inf[0], data.spectra_of(6), {1, 2, 0.3}, "posterior", &map);
  EXPECT_NO_THROW(check_belief(b.probability, 6400));
  EXPECT_EQ(map.values.size(), 6400u);
  EXPECT_EQ(map.agent.x, 1);
  EXPECT_THROW(renderer.render(inf[0], std::vector<float>(258, 1e-6f), {}), ModelError);  // the onset's PSD is missing
  fs::remove_all(dir);
}

// A model whose generator makes an STFT renders no loss map, so its belief is
// the encoder's alone: the recipe it publishes must be one its fit made.
TEST(Training, AnStftTargetModelPublishesItsEncodersBelief) {
  auto cfg = TrainConfig{};
  cfg.model = small_config();
  cfg.model.target = "stft";
  cfg.model.position_mixture = 2;
  cfg.weights.position_nll = 1.0;
  cfg.epochs = 2;
  cfg.batch_size = 16;
  cfg.threads = 1;
  const auto data = synthetic_dataset(200, cfg.model.input);
  const auto dir = temp_dir("train_stft");
  auto m = train_model(data, cfg, dir.string());
  ASSERT_TRUE(m.generator);
  ASSERT_TRUE(m.belief);
  EXPECT_TRUE(m.belief->has("encoder"));
  EXPECT_FALSE(m.belief->has("posterior"));
  EXPECT_EQ(published_recipe(m), "encoder");
  const BeliefRenderer renderer(m);
  EXPECT_FALSE(renderer.has_loss_map());
  const auto inf = infer(m, data, {3});
  const auto b = renderer.render(inf[0], data.spectra_of(3), {}, published_recipe(m));
  EXPECT_NO_THROW(check_belief(b.probability, 6400));
  fs::remove_all(dir);
}

TEST(Training, LearnsIsDeterministicAndResumesToTheSameModel) {
  auto cfg = TrainConfig{};
  cfg.model = small_config();
  cfg.epochs = 12;
  cfg.learning_rate = 3e-3;
  cfg.batch_size = 16;
  cfg.threads = 1;
  cfg.augment_mirror = false;  // the synthetic labels are not mirror-symmetric
  const auto data = synthetic_dataset(800, cfg.model.input);
  const auto a = temp_dir("train_a"), b = temp_dir("train_b");
  auto full = train_model(data, cfg, a.string());
  const auto& hist = full.manifest["training"]["history"];
  ASSERT_EQ(hist.size(), 12u);
  EXPECT_LT(hist[11]["train_loss"]["total"].get<double>(), 0.5 * hist[0]["train_loss"]["total"].get<double>());
  EXPECT_GT(hist[11]["val"]["category_top3"].get<double>(), 0.5);  // chance: 0.1
  // Stopped after two epochs, then resumed from the checkpoint: the same model.
  TrainCallbacks stop;
  stop.stop_after_epoch = [](int done) { return done == 5; };
  EXPECT_THROW(train_model(data, cfg, b.string(), stop), TrainingStopped);
  ASSERT_TRUE(fs::exists(b / "checkpoint" / "state.json"));
  int resumed_at = -1;
  TrainCallbacks resume;
  resume.resumed = [&](int next) { resumed_at = next; };
  auto resumed = train_model(data, cfg, b.string(), resume);
  EXPECT_EQ(resumed_at, 5);
  EXPECT_FALSE(fs::exists(b / "checkpoint"));
  const auto spec = data.spec_data;
  const auto in = gather_inputs(data, {0, 1, 2, 3});
  full.eval();
  resumed.eval();
  const auto pa = full.encoder->forward(in.spec, in.xcorr).category, pb = resumed.encoder->forward(in.spec, in.xcorr).category;
  EXPECT_TRUE(torch::allclose(pa, pb, 1e-5, 1e-6)) << (pa - pb).abs().max().item<float>();
  EXPECT_EQ(full.manifest["metrics"], resumed.manifest["metrics"]);
  // A finished run is not trained again.
  auto again = train_model(data, cfg, a.string());
  EXPECT_EQ(again.manifest["training"]["seconds"], full.manifest["training"]["seconds"]);
  // A different config cannot take over a checkpoint.
  auto other = cfg;
  other.learning_rate = 0.5;
  EXPECT_THROW(train_model(data, other, b.string(), stop), TrainingStopped);  // b's run is done: a fresh run, stopped
  other.epochs = 13;
  EXPECT_THROW(train_model(data, other, b.string()), ModelError);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Metrics, ByHand) {
  SoundDataset d;
  for (int i = 0; i < 3; ++i) {
    SoundLabel l;
    l.category = i;
    l.material = i;
    l.ego = {static_cast<float>(i), 0};
    d.labels.push_back(l);
  }
  std::vector<SoundEstimate> e(3);
  for (int i = 0; i < 3; ++i) e[static_cast<std::size_t>(i)].ego = {static_cast<float>(i), 3.0f * static_cast<float>(i)};  // errors 0, 3, 6
  e[0].category[0] = 5;  // top-1 right
  e[1].category[0] = 5, e[1].category[2] = 4, e[1].category[1] = 3;  // truth 1: third
  e[2].category[0] = 5, e[2].category[1] = 4, e[2].category[3] = 3;  // truth 2: not in top 3
  e[0].material[0] = 1;
  e[1].material[0] = 1;  // wrong
  e[2].material[2] = 1;
  const auto m = score(e, d, {0, 1, 2});
  EXPECT_DOUBLE_EQ(m.position_error_mean_m, 3.0);
  EXPECT_DOUBLE_EQ(m.position_error_median_m, 3.0);
  EXPECT_DOUBLE_EQ(m.category_top1, 1.0 / 3);
  EXPECT_DOUBLE_EQ(m.category_top3, 2.0 / 3);
  EXPECT_DOUBLE_EQ(m.material_top1, 2.0 / 3);
  EXPECT_EQ(m.count, 3u);
}

TEST(Metrics, SoftmaxByHandAndWithoutOverflow) {
  const float logits[3] = {0.0f, std::log(2.0f), std::log(5.0f)};  // weights 1 : 2 : 5
  const auto p = softmax(logits, 3);
  EXPECT_NEAR(p[0], 1.0 / 8, 1e-7);
  EXPECT_NEAR(p[1], 2.0 / 8, 1e-7);
  EXPECT_NEAR(p[2], 5.0 / 8, 1e-7);
  const float huge[2] = {1000.0f, 1000.0f};  // exp(1000) overflows float and double
  const auto q = softmax(huge, 2);
  EXPECT_FLOAT_EQ(q[0], 0.5f);
  EXPECT_FLOAT_EQ(q[1], 0.5f);
}

}  // namespace
