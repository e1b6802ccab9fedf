// The DAF's commands: `dafctl train`, `dafctl eval-sound`, `dafctl lossmap`.
#include "command_family.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <iostream>
#include <thread>

#include "daf/io/npy.hpp"
#include "daf/model/belief_fit.hpp"
#include "daf/model/belief_renderer.hpp"
#include "daf/model/clip_check.hpp"
#include "daf/model/inference.hpp"
#include "daf/model/inversion.hpp"
#include "daf/model/loss_map.hpp"
#include "daf/model/loss_map_image.hpp"
#include "daf/model/sound_evaluation.hpp"
#include "daf/model/training.hpp"
#include "daf/frames.hpp"
#include "daf/sim/object_catalog.hpp"
#include "daf/taxonomy.hpp"
#include "daf/io/atomic_file.hpp"
#include "daf/runtime/errors.hpp"
#include "arg_lists.hpp"
#include "progress_bar.hpp"

namespace daf::dafctl {
namespace {

int cores() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

model::SoundDataset load_dataset(const std::string& dir, const model::InputSpec& spec) {
  ProgressBar bar("features", 0);
  bool shown = false;
  auto ds = model::load_sound_dataset(dir, spec, cores(), [&](std::size_t done, std::size_t total) {
    if (!shown) bar = ProgressBar("features", total), shown = true;
    bar.update(done, done == total);
  });
  std::cerr << dir << ": " << ds.size() << " instances (" << ds.indices("train").size() << " train, "
            << ds.indices("val").size() << " val, " << ds.indices("test").size() << " test)\n";
  return ds;
}

struct TrainArgs {
  std::string config = "config/train/daf.yaml", data, out;
  std::vector<std::string> set;
};

std::string terms_line(const std::map<std::string, double>& t) {
  std::string s;
  char buf[64];
  for (const char* k : {"total", "category", "material", "position", "position_nll", "kl", "reconstruction"}) {
    auto it = t.find(k);
    if (it == t.end()) continue;
    std::snprintf(buf, sizeof buf, " %s %.4g", k, it->second);
    s += buf;
  }
  return s;
}

int run_train(const TrainArgs& a) {
  auto cfg_file = config::Config::load_file(a.config);
  for (const auto& kv : a.set) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw config::ConfigError("--set " + kv + ": expected KEY=VALUE");
    cfg_file.set_path(kv.substr(0, eq), kv.substr(eq + 1));
  }
  const auto cfg = model::TrainConfig::from(cfg_file);
  try {
    const auto data = load_dataset(a.data, cfg.model.input);
    const bool tty = isatty(STDERR_FILENO);
    model::TrainCallbacks cb;
    cb.resumed = [](int next) { std::cerr << "resuming after epoch " << next << " (checkpoint)\n"; };
    cb.batch = [tty](int epoch, std::size_t b, std::size_t n, const std::map<std::string, double>& t) {
      if (!tty) return;
      const int filled = static_cast<int>(20.0 * b / n);
      std::fprintf(stderr, "\repoch %d [%s%s] %zu/%zu%s   ", epoch + 1, std::string(filled, '#').c_str(),
                   std::string(20 - filled, '.').c_str(), b, n, terms_line(t).c_str());
      std::fflush(stderr);
    };
    cb.epoch = [tty](const model::EpochReport& r) {
      std::fprintf(stderr, "%sepoch %d/%d %.1f s lr %.2g |%s | val: pos %.3f m (median %.3f), category top-1 %.3f top-3 %.3f, material %.3f, recon %.4f\n",
                   tty ? "\r" : "", r.epoch, r.epochs, r.seconds, r.learning_rate, terms_line(r.train_loss).c_str(),
                   r.val.position_error_mean_m, r.val.position_error_median_m, r.val.category_top1, r.val.category_top3,
                   r.val.material_top1, r.val_reconstruction_mse);
    };
    auto m = model::train_model(data, cfg, a.out, cb);
    const auto& t = m.manifest.at("metrics");
    std::cout << a.out << ": " << m.manifest.at("kind").get<std::string>() << " trained in "
              << m.manifest.at("training").at("seconds").get<double>() << " s\n"
              << t.dump(2) << "\n";
  } catch (const model::ModelError& e) {
    throw config::ConfigError(e.what());
  } catch (const std::runtime_error& e) {
    throw config::ConfigError(e.what());
  }
  return 0;
}


// ---- lossmap ----

struct LossMapArgs {
  std::string model = "models/daf", audio, pose = "0,0,0", npy, png, truth;
  int threads = 0;
};

// The belief beside the loss map: MAP.npy -> MAP_belief.npy.
std::string belief_npy_path(const std::string& npy) {
  const auto p = std::filesystem::path(npy);
  return (p.parent_path() / (p.stem().string() + "_belief" + p.extension().string())).string();
}

const sim::ObjectCatalog& catalog() {
  static const auto c = sim::ObjectCatalog::load(DAF_SIM_CONFIG_DIR "/objects.yaml");
  return c;
}

// World position of an egocentric estimate (inverse = true: world -> ego).
std::array<double, 2> ego_to_world_array(const std::array<float, 2>& p, const model::AgentPose& a, bool inverse = false) {
  const Eigen::Vector2d v(p[0], p[1]), agent(a.x, a.y);
  const Eigen::Vector2d w = inverse ? world_to_ego(v, agent, a.yaw) : ego_to_world(v, agent, a.yaw);
  return {w.x(), w.y()};
}

void print_classes(const model::SoundEstimate& e) {
  const auto pc = model::softmax(e.category.data(), 30), pm = model::softmax(e.material.data(), 10);
  std::printf("category:");
  for (int k : model::top_k(pc.data(), kNumCategories, 3))
    std::printf(" %s %.2f", catalog().categories[static_cast<std::size_t>(k)].name.c_str(), pc[static_cast<std::size_t>(k)]);
  const int mat = model::top_k(pm.data(), 10, 1)[0];
  std::printf("\nmaterial: %s %.2f\n", sim::kMaterialNames[static_cast<std::size_t>(mat)].data(), pm[static_cast<std::size_t>(mat)]);
}

int run_lossmap(const LossMapArgs& a) {
  const auto pose = comma_numbers(a.pose, "--pose", 3);
  model::configure_torch(a.threads > 0 ? a.threads : cores());
  try {
    const auto t0 = std::chrono::steady_clock::now();
    auto m = model::DafModel::load(a.model);
    const auto t1 = std::chrono::steady_clock::now();
    const auto clip = audio::read_wav(a.audio);
    model::check_clip(clip);
    const auto input = model::make_sound_input(clip, m.config.input);
    const auto inf = model::infer(m, input);
    const model::BeliefRenderer renderer(m);
    if (!renderer.has_loss_map()) throw config::ConfigError(a.model + ": a loss map needs a DAF (a generator with a PSD target)");
    const model::AgentPose agent{pose[0], pose[1], pose[2] * M_PI / 180};
    const auto t2 = std::chrono::steady_clock::now();
    model::LossMap map;
    const auto belief = m.belief ? std::optional(renderer.render(inf, input.psd, agent, "posterior", &map)) : std::nullopt;
    if (!belief) map = model::LossMapRenderer(m).render(inf, input.psd, agent);
    const auto t3 = std::chrono::steady_clock::now();
    const auto ms = [](auto a0, auto a1) { return std::chrono::duration<double, std::milli>(a1 - a0).count(); };
    const auto world = ego_to_world_array(inf.estimate.ego, agent);
    std::printf("%s: model %s loaded in %.0f ms; loss map %d x %d%s in %.1f ms\n", a.audio.c_str(), a.model.c_str(),
                ms(t0, t1), map.grid.cells, map.grid.cells, belief ? " and belief" : "", ms(t2, t3));
    if (!belief) std::fprintf(stderr, "%s: no belief calibration in the manifest (dafctl calibrate adds one); loss map only\n", a.model.c_str());
    std::printf("position: ego (%.2f, %.2f) m, world (%.2f, %.2f) m\n", inf.estimate.ego[0], inf.estimate.ego[1], world[0], world[1]);
    print_classes(inf.estimate);
    for (std::size_t k = 0; k < map.minima.size(); ++k)
      std::printf("minimum %zu: world (%.2f, %.2f) m, ego (%.2f, %.2f) m, loss %.4f\n", k + 1, map.minima[k].world[0],
                  map.minima[k].world[1], map.minima[k].ego[0], map.minima[k].ego[1], map.minima[k].value);
    if (belief) {
      const auto w = ego_to_world_array({static_cast<float>(belief->point[0]), static_cast<float>(belief->point[1])}, agent);
      std::printf("belief: point ego (%.2f, %.2f) m, world (%.2f, %.2f) m; the most probable cell holds %.4f\n",
                  belief->point[0], belief->point[1], w[0], w[1],
                  *std::max_element(belief->probability.begin(), belief->probability.end()));
    }
    if (!a.npy.empty()) {
      const auto n = static_cast<std::size_t>(map.grid.cells);
      io::write_npy(a.npy, {{n, n}, map.values});
      if (belief) io::write_npy(belief_npy_path(a.npy), {{n, n}, belief->probability});
    }
    if (!a.png.empty()) {
      std::optional<std::array<double, 2>> truth;
      if (!a.truth.empty()) {
        const auto t = comma_numbers(a.truth, "--truth", 2);
        const auto e = ego_to_world_array({static_cast<float>(t[0]), static_cast<float>(t[1])}, agent, true);
        truth = e;
      }
      model::write_loss_map_png(map, a.png, truth, 5, belief ? &*belief : nullptr);
    }
  } catch (const model::ModelError& e) {
    throw config::ConfigError(e.what());
  } catch (const model::ClipError& e) {
    throw config::ConfigError(a.audio + ": " + e.what());
  } catch (const io::IoError& e) {  // audio::AudioError too
    throw config::ConfigError(e.what());
  }
  return 0;
}

// ---- calibrate ----

struct CalibrateArgs {
  std::string model, data, split = "val";
  int threads = 0;
};

// Fits the belief of an existing model (training does it too) and writes it into its manifest.
int run_calibrate(const CalibrateArgs& a) {
  model::configure_torch(a.threads > 0 ? a.threads : cores());
  try {
    auto m = model::DafModel::load(a.model);
    const auto data = load_dataset(a.data, m.config.input);
    const auto idx = data.indices(a.split);
    if (idx.empty()) throw config::ConfigError(a.data + ": no instances in split '" + a.split + "'");
    if (a.split == "test") std::fprintf(stderr, "warning: calibrating on the test split; report figures of other rooms\n");
    const auto t0 = std::chrono::steady_clock::now();
    m.belief = model::fit_belief(m, data, idx);
    m.save(a.model);
    std::printf("%s: belief fitted on %zu %s sounds in %.1f s\n%s\n", a.model.c_str(),
                m.belief->fit.at("sounds").get<std::size_t>(), a.split.c_str(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), m.belief->to_json().dump(2).c_str());
  } catch (const model::ModelError& e) {
    throw config::ConfigError(e.what());
  }
  return 0;
}

// ---- eval-sound ----

struct EvalArgs {
  std::string model = "models/daf", modular, data, json, predictions, split = "test", split_name;
  std::vector<std::string> cross, ablation;
  std::size_t inversion_count = 200;
  int threads = 0;
};

// "NAME=A,B,C" -> NAME, {A, B, C}.
std::pair<std::string, std::vector<std::string>> parse_named_list(const std::string& text, std::size_t count,
                                                                  const std::string& option) {
  const auto eq = text.find('=');
  std::vector<std::string> parts;
  if (eq != std::string::npos) {
    std::stringstream ss(text.substr(eq + 1));
    for (std::string p; std::getline(ss, p, ',');) parts.push_back(p);
  }
  if (eq == std::string::npos || eq == 0 || parts.size() != count)
    throw config::ConfigError(option + " " + text + ": expected NAME=" + (count == 3 ? "DAF_DIR,MODULAR_DIR,DATA_DIR" : "MODEL_DIR"));
  return {text.substr(0, eq), parts};
}

std::string modular_sibling(const std::string& model_dir) {
  const auto parent = std::filesystem::path(model_dir).lexically_normal().parent_path();
  return (parent / "modular_predictor").string();
}

void print_row(const std::string& split, const std::string& method, const model::SoundMetrics& m) {
  std::printf("%-18s %-19s %8.3f %8.3f %8.3f %8.3f %8.3f %6zu\n", split.c_str(), method.c_str(), m.position_error_mean_m,
              m.position_error_median_m, m.category_top3, m.category_top1, m.material_top1, m.count);
  std::fflush(stdout);
}

std::vector<std::size_t> first_n(std::vector<std::size_t> v, std::size_t n) {
  if (n && v.size() > n) v.resize(n);
  return v;
}

// All four methods on one split.
// One JSON line per instance and method: the estimate beside the truth.
void write_predictions(std::ostream& out, const std::string& split, const std::string& method,
                       const std::vector<model::SoundEstimate>& est, const model::SoundDataset& data,
                       const std::vector<std::size_t>& which) {
  for (std::size_t k = 0; k < which.size(); ++k) {
    const auto& l = data.labels[which[k]];
    const auto& e = est[k];
    out << nlohmann::json{{"split", split}, {"method", method}, {"wav", l.wav}, {"room", l.room},
                          {"ego", e.ego}, {"true_ego", l.ego}, {"category", model::top_k(e.category.data(), kNumCategories, 3)},
                          {"true_category", l.category}, {"material", model::top_k(e.material.data(), 10, 1)[0]},
                          {"true_material", l.material}}.dump()
        << "\n";
  }
}

nlohmann::json evaluate_split(const std::string& name, const std::string& daf_dir, const std::string& modular_dir,
                              const model::SoundDataset& data, const EvalArgs& a, std::ostream* predictions) {
  nlohmann::json out;
  const auto idx = data.indices(a.split);
  if (idx.empty()) throw config::ConfigError(data.dir + ": no instances in split '" + a.split + "'");
  auto record = [&](const std::string& method, const std::vector<model::SoundEstimate>& est,
                    const std::vector<std::size_t>& which) -> nlohmann::json& {
    const auto m = model::score(est, data, which);
    if (predictions) write_predictions(*predictions, name, method, est, data, which);
    print_row(name, method, m);
    out[method] = model::to_json(m);
    return out[method];
  };
  std::vector<std::pair<std::string, model::BeliefMetrics>> beliefs;  // printed after the table
  auto record_belief = [&](const std::string& method, const model::BeliefEvaluation& ev) {
    const auto m = model::aggregate(ev.scores);
    model::add_to_json(m, out[method]);
    beliefs.emplace_back(method, m);
  };
  auto uncalibrated = [&](const std::string& dir) {
    std::fprintf(stderr, "%s: %s has no belief calibration (dafctl calibrate --model %s --data DIR): no belief figures\n",
                 name.c_str(), dir.c_str(), dir.c_str());
  };
  if (std::filesystem::exists(modular_dir + "/manifest.json")) {
    auto mp = model::DafModel::load(modular_dir);
    record("modular_predictor", model::encoder_estimates(mp, data, idx), idx);
    if (mp.belief) {
      const auto ev = model::belief_evaluations(mp, data, idx, {"encoder"}).at("encoder");
      record_belief("modular_predictor", ev);
      record("modular_posterior", ev.estimates, idx);  // its belief's point: daf_posterior's fair rival
      record_belief("modular_posterior", ev);
    } else {
      uncalibrated(modular_dir);
    }
  } else {
    std::fprintf(stderr, "%s: no modular predictor at %s, skipped\n", name.c_str(), modular_dir.c_str());
  }
  auto daf = model::DafModel::load(daf_dir);
  const auto sub = first_n(idx, a.inversion_count);
  ProgressBar inv_bar("gradient inversion", sub.size());
  record("gradient_inversion",
         model::inversion_estimates(daf, data, sub, {}, [&](std::size_t d, std::size_t t) { inv_bar.update(d, d == t); }), sub);
  record("daf", model::encoder_estimates(daf, data, idx), idx);
  if (daf.belief) {
    ProgressBar bel_bar("beliefs", idx.size());
    const auto ev = model::belief_evaluations(daf, data, idx, {"loss_map", "posterior", "encoder"},
                                              [&](std::size_t d, std::size_t t) { bel_bar.update(d, d == t); });
    record_belief("daf", ev.at("loss_map"));  // the paper's loss map, read as a belief
    record("daf_posterior", ev.at("posterior").estimates, idx);
    record_belief("daf_posterior", ev.at("posterior"));
    record("daf_encoder_posterior", ev.at("encoder").estimates, idx);  // the encoder's density alone
    record_belief("daf_encoder_posterior", ev.at("encoder"));
  } else {
    uncalibrated(daf_dir);
  }
  ProgressBar ref_bar("refinement", idx.size());
  record("daf_refined",
         model::refined_estimates(daf, data, idx, {}, [&](std::size_t d, std::size_t t) { ref_bar.update(d, d == t); }), idx);
  record("daf_loss_map_minimum", model::loss_map_estimates(daf, data, idx), idx);
  std::printf("%-18s %-22s %8s %8s %8s %8s %9s %8s\n", "beliefs", "method", "pct mean", "off map", "hpd50", "hpd90",
              "hpd90 m2", "nll");
  for (const auto& [method, m] : beliefs)
    std::printf("%-18s %-22s %8.3f %8zu %8.3f %8.3f %9.2f %8.3f\n", name.c_str(), method.c_str(), m.true_cell_percentile_mean,
                m.off_map_count, m.hpd50_coverage, m.hpd90_coverage, m.hpd90_area_m2_mean, m.nll_true_cell);
  return out;
}

int run_eval(const EvalArgs& a) {
  model::configure_torch(a.threads > 0 ? a.threads : cores());
  try {
    auto daf_probe = model::DafModel::load(a.model);  // fail early on a bad model
    const auto spec = daf_probe.config.input;
    nlohmann::json result;
    std::unique_ptr<std::ofstream> predictions;
    if (!a.predictions.empty()) {
      io::make_parent_directories(a.predictions);
      predictions = std::make_unique<std::ofstream>(a.predictions);
      if (!*predictions) throw config::ConfigError(a.predictions + ": cannot write");
    }
    std::printf("%-18s %-19s %8s %8s %8s %8s %8s %6s\n", "split", "method", "pos mean", "median", "cat top3", "top1",
                "material", "count");
    {
      const auto data = load_dataset(a.data, spec);
      const auto primary = a.split_name.empty() ? a.split : a.split_name;
      result["splits"][primary] =
          evaluate_split(primary, a.model, a.modular.empty() ? modular_sibling(a.model) : a.modular, data, a, predictions.get());
      // The shipped model first, so every variant has its reference on the same sounds.
      std::vector<std::string> variants{"reference=" + a.model};
      variants.insert(variants.end(), a.ablation.begin(), a.ablation.end());
      for (const auto& abl : a.ablation.empty() ? std::vector<std::string>{} : variants) {
        const auto [name, dirs] = parse_named_list(abl, 1, "--ablation");
        auto m = model::DafModel::load(dirs[0]);
        const auto d2 = m.config.input.describe() == spec.describe() ? data : load_dataset(a.data, m.config.input);
        const auto idx = d2.indices(a.split);
        const auto sm = model::score(model::encoder_estimates(m, d2, idx), d2, idx);
        print_row("ablation", name, sm);
        auto j = model::to_json(sm);
        j["model"] = dirs[0];
        j["target"] = m.config.target;
        j["generator_width"] = m.config.generator_width;
        j["reconstruction_mse"] = model::reconstruction_mse(m, d2, idx);
        if (m.generator && m.config.psd_target()) {  // maps cost the generator's width squared: a subset
          const auto sub = first_n(idx, a.inversion_count);
          const auto lm = model::score(model::loss_map_estimates(m, d2, sub), d2, sub);
          j["loss_map_count"] = sub.size();
          j["loss_map_minimum_error_mean_m"] = lm.position_error_mean_m;
          j["loss_map_minimum_error_median_m"] = lm.position_error_median_m;
          std::printf("%-18s %-19s loss map on %zu: minimum %.3f m (median %.3f)\n", "ablation", name.c_str(), sub.size(),
                      lm.position_error_mean_m, lm.position_error_median_m);
        }
        if (m.belief) {  // the belief it would publish, on every sound of the split
          const auto recipe = model::published_recipe(m);
          const auto ev = model::belief_evaluations(m, d2, idx, {recipe}).at(recipe);
          const auto bs = model::score(ev.estimates, d2, idx);
          const auto bm = model::aggregate(ev.scores);
          nlohmann::json b = {{"recipe", recipe}, {"position_error_mean_m", bs.position_error_mean_m},
                              {"position_error_median_m", bs.position_error_median_m}};
          model::add_to_json(bm, b);
          j["belief"] = b;
          std::printf("%-18s %-19s belief (%s) on %zu: point %.3f m (median %.3f), percentile %.3f, hpd50 %.3f, hpd90 %.3f"
                      " (%.1f m2), nll %.3f\n", "ablation", name.c_str(), recipe.c_str(), idx.size(), bs.position_error_mean_m,
                      bs.position_error_median_m, bm.true_cell_percentile_mean, bm.hpd50_coverage, bm.hpd90_coverage,
                      bm.hpd90_area_m2_mean, bm.nll_true_cell);
        }
        result["ablations"][name] = j;
      }
    }
    for (const auto& c : a.cross) {
      const auto [name, dirs] = parse_named_list(c, 3, "--cross");
      const auto data = load_dataset(dirs[2], spec);
      result["splits"][name] = evaluate_split(name, dirs[0], dirs[1], data, a, predictions.get());
    }
    result["inversion_count"] = a.inversion_count;
    if (!a.json.empty()) io::write_file_atomically(a.json, result.dump(2) + "\n");
  } catch (const model::ModelError& e) {
    throw config::ConfigError(e.what());
  } catch (const io::IoError& e) {  // audio::AudioError too
    throw config::ConfigError(e.what());
  }
  return 0;
}

struct ModelCommands final : CommandFamily {
  TrainArgs t;
  LossMapArgs l;
  CalibrateArgs c;
  EvalArgs e;
  void add(CLI::App& app, std::function<int()>& action) override {
    auto* train = app.add_subcommand("train", "Train the DAF (or the modular predictor) on a `dafctl dataset` directory");
    train->add_option("--config", t.config, "training config (YAML)")->capture_default_str();
    train->add_option("--data", t.data, "dataset directory (from dafctl dataset)")->required();
    train->add_option("--out", t.out, "model directory: checkpoint/ while training, then model.pt + manifest.json")->required();
    train->add_option("--set", t.set, "override a config key, e.g. --set epochs=2 (repeatable)");
    train->callback([this, &action] { action = [this] { return run_train(t); }; });

    auto* lm = app.add_subcommand("lossmap", "Infer a sound's object and render its loss map (paper Algorithm 1)");
    lm->add_option("--model", l.model, "DAF model directory")->capture_default_str();
    lm->add_option("--audio", l.audio, "binaural WAV (16-bit PCM or float32, 44.1 kHz)")->required();
    lm->add_option("--pose", l.pose, "the listening pose X,Y,YAW_DEG in the world frame")->capture_default_str();
    lm->add_option("--npy", l.npy,
                   "write the 80 x 80 map (float32, [row = ego y][col = ego x]) and the belief beside it as NAME_belief.npy");
    lm->add_option("--png", l.png, "write the loss map and the belief side by side, the agent, minima, point and --truth marked");
    lm->add_option("--truth", l.truth, "the true world position X,Y, starred on the PNG");
    lm->add_option("--threads", l.threads, "LibTorch threads (0: every core)");
    lm->callback([this, &action] { action = [this] { return run_lossmap(l); }; });

    auto* cal = app.add_subcommand("calibrate", "Fit a model's belief (temperature and weights) on a split and store it in its manifest");
    cal->add_option("--model", c.model, "model directory (DAF or modular predictor)")->required();
    cal->add_option("--data", c.data, "dataset directory")->required();
    cal->add_option("--split", c.split, "split to fit on (never the one you report)")->capture_default_str();
    cal->add_option("--threads", c.threads, "LibTorch threads (0: every core)");
    cal->callback([this, &action] { action = [this] { return run_calibrate(c); }; });

    auto* ev = app.add_subcommand("eval-sound", "Sound-inference accuracy of every method (the paper's Table II)");
    ev->add_option("--model", e.model, "DAF model directory")->capture_default_str();
    ev->add_option("--modular", e.modular, "modular predictor directory (default: modular_predictor beside --model)");
    ev->add_option("--data", e.data, "dataset directory")->required();
    ev->add_option("--split", e.split, "split to evaluate")->capture_default_str();
    ev->add_option("--split-name", e.split_name, "name of --split in the output (e.g. kitchen-to-study; default: the split)");
    ev->add_option("--json", e.json, "write {\"splits\": {SPLIT: {METHOD: metrics}}, \"ablations\": ...}");
    ev->add_option("--cross", e.cross, "another split NAME=DAF_DIR,MODULAR_DIR,DATA_DIR (repeatable), e.g. kitchen-to-study");
    ev->add_option("--ablation", e.ablation, "a variant NAME=MODEL_DIR scored on --data (repeatable)");
    ev->add_option("--predictions", e.predictions, "write every estimate beside its truth, one JSON line each");
    ev->add_option("--inversion-count", e.inversion_count,
                   "gradient inversion, and the ablations' loss maps, on the first N sounds of each split (0: all)")
        ->capture_default_str();
    ev->add_option("--threads", e.threads, "LibTorch threads (0: every core)");
    ev->callback([this, &action] { action = [this] { return run_eval(e); }; });
  }
};

}  // namespace

DAFCTL_COMMAND_FAMILY(ModelCommands, 70)

}  // namespace daf::dafctl
