#include "model_commands.hpp"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <thread>

#include "daf/model/training.hpp"
#include "daf/runtime/errors.hpp"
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
  for (const char* k : {"total", "category", "material", "position", "kl", "reconstruction"}) {
    auto it = t.find(k);
    if (it == t.end()) continue;
    std::snprintf(buf, sizeof buf, " %s %.4g", k, it->second);
    s += buf;
  }
  return s;
}

int run_train(const TrainArgs& a) {
  auto cfg_file = runtime::Config::load_file(a.config);
  for (const auto& kv : a.set) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw runtime::ConfigError("--set " + kv + ": expected KEY=VALUE");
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
    throw runtime::ConfigError(e.what());
  } catch (const std::runtime_error& e) {
    throw runtime::ConfigError(e.what());
  }
  return 0;
}

}  // namespace

void add_model_commands(CLI::App& app, std::function<int()>& action) {
  static TrainArgs t;
  auto* train = app.add_subcommand("train", "Train the DAF (or the modular predictor) on a `dafctl dataset` directory");
  train->add_option("--config", t.config, "training config (YAML)")->capture_default_str();
  train->add_option("--data", t.data, "dataset directory (from dafctl dataset)")->required();
  train->add_option("--out", t.out, "model directory: checkpoint/ while training, then model.pt + manifest.json")->required();
  train->add_option("--set", t.set, "override a config key, e.g. --set epochs=2 (repeatable)");
  train->callback([&action] { action = [] { return run_train(t); }; });
}

}  // namespace daf::dafctl
