// `dafctl frames`, `dafctl train-seg`, `dafctl eval-seg`: the segmenter's
// data, training and evaluation.
#include "command_family.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>

#include "daf/io/atomic_file.hpp"
#include "daf/model/model_file.hpp"
#include "daf/model/torch_threads.hpp"
#include "daf/runtime/errors.hpp"
#include "daf/sim/object_catalog.hpp"
#include "daf/sim/frame_dataset.hpp"
#include "daf/vision/frame_set.hpp"
#include "daf/vision/seg_training.hpp"
#include "progress_bar.hpp"

namespace daf::dafctl {
namespace {

using config::ConfigError;

struct FramesArgs {
  std::string config, out, sim_config_dir = DAF_SIM_CONFIG_DIR;
  int jobs = 0;
};

int run_frames(const FramesArgs& a) {
  const auto cfg = sim::FrameDatasetConfig::load(a.config, a.sim_config_dir);
  const int jobs = a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  sim::FrameProgress progress;
  std::unique_ptr<ProgressBar> bar;
  std::mutex m;
  const auto t0 = std::chrono::steady_clock::now();
  const auto made = sim::generate_frames(cfg, a.out, jobs, progress, [&] {
    std::lock_guard<std::mutex> lock(m);
    if (!bar) bar = std::make_unique<ProgressBar>("frames", progress.total, progress.already);
    bar->update(progress.done, progress.already + progress.done == progress.total);
  });
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %zu frames (%zu made in %.1f s with %d threads)\n", a.out.c_str(), progress.total, made, secs, jobs);
  return 0;
}

struct TrainSegArgs {
  std::string config, data, out;
  std::vector<std::string> sets;
};

void print_metrics(const char* what, const vision::SegMetrics& m) {
  static const auto catalog = sim::ObjectCatalog::load(DAF_SIM_CONFIG_DIR "/objects.yaml");
  std::printf("%s: %zu frames, mean IoU %.3f (objects %.3f), pixel accuracy %.3f, any-object IoU %.3f\n", what, m.frames,
              m.mean_iou, m.mean_object_iou, m.pixel_accuracy, m.any_object_iou);
  std::printf("  P(object) >= 0.5: IoU %.3f, recall %.3f, precision %.3f (of the false, %.3f within 2 px of an object); "
              "on object pixels, category top-1 %.3f, top-3 %.3f\n",
              m.objectness_iou, m.object_recall, m.object_precision, m.false_object_near_share, m.category_top1, m.category_top3);
  for (int k = 0; k < vision::kSegClasses; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    if (!m.support[ks]) continue;
    const std::string name = k == 0 ? "background" : k == 1 ? "furniture" : catalog.categories[ks - 2].name;
    std::printf("  %-20s IoU %.3f  (%llu px)\n", name.c_str(), m.iou[ks], static_cast<unsigned long long>(m.support[ks]));
  }
}

// The reliability tables and the detector model, as eval-seg prints them.
void print_calibration(const vision::SegMetrics& m) {
  std::printf("reliability (bin: pixels, mean predicted, observed)   objectness ECE %.3f, category ECE %.3f\n",
              vision::calibration_error(m.objectness_reliability), vision::calibration_error(m.category_reliability));
  for (std::size_t k = 0; k < 10; ++k) {
    const auto& o = m.objectness_reliability[k];
    const auto& c = m.category_reliability[k];
    const auto mean = [](double v, std::uint64_t n) { return n ? v / static_cast<double>(n) : 0.0; };
    std::printf("  %.1f-%.1f  P(object): %9llu %.3f %.3f   top P(c|object): %8llu %.3f %.3f\n", 0.1 * k, 0.1 * (k + 1),
                static_cast<unsigned long long>(o.count), mean(o.predicted, o.count), mean(o.observed, o.count),
                static_cast<unsigned long long>(c.count), mean(c.predicted, c.count), mean(c.observed, c.count));
  }
  const auto j = vision::to_json(m).at("detector");
  std::printf("detector (objects, P(detected), P(detected and categorised))\n");
  for (const auto& r : j.at("by_range"))
    std::printf("  range < %4.0f m: %5llu %.3f %.3f\n", std::min(99.0, r.at("range_max_m").get<double>()),
                r.at("objects").get<unsigned long long>(), r.at("p_detected").get<double>(), r.at("p_categorised").get<double>());
  for (const auto& r : j.at("by_size"))
    std::printf("  size < %6.0f px: %5llu %.3f %.3f\n", std::min(1e5, r.at("size_max_px").get<double>()),
                r.at("objects").get<unsigned long long>(), r.at("p_detected").get<double>(), r.at("p_categorised").get<double>());
}

int run_train_seg(const TrainSegArgs& a) {
  auto yaml = config::Config::load_file(a.config);
  for (const auto& s : a.sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw ConfigError("--set " + s + ": expected KEY=VALUE");
    yaml.set_path(s.substr(0, eq), s.substr(eq + 1));
  }
  const auto cfg = vision::SegTrainConfig::from(yaml);
  vision::FrameSet train, val;
  try {
    train = vision::load_frames(a.data, "train");
    val = vision::load_frames(a.data, "val");
  } catch (const std::runtime_error& e) {
    throw ConfigError(e.what());
  }
  std::printf("%s: %zu train and %zu val frames of %d x %d\n", a.data.c_str(), train.count, val.count, train.width, train.height);
  std::unique_ptr<ProgressBar> bar;
  vision::SegTrainCallbacks cb;
  cb.resumed = [](int next) { std::printf("resuming at epoch %d\n", next + 1); };
  cb.batch = [&](int epoch, std::size_t b, std::size_t n, double loss) {
    if (b == 1) bar = std::make_unique<ProgressBar>("epoch " + std::to_string(epoch + 1) + " loss", n);
    if (b % 10 == 0 || b == n) {
      char label[64];
      std::snprintf(label, sizeof label, "epoch %d loss %.3f", epoch + 1, loss);
      bar->relabel(label);
      bar->update(b, b == n);
    }
  };
  cb.epoch = [](int epoch, int epochs, double secs, double loss, const vision::SegMetrics& v) {
    std::printf("epoch %d/%d %.1f s | loss %.4f | val: mean IoU %.3f, objects %.3f, pixel accuracy %.3f\n", epoch, epochs, secs,
                loss, v.mean_iou, v.mean_object_iou, v.pixel_accuracy);
    std::fflush(stdout);
  };
  cb.regions = [](const char* split, std::size_t n, const std::array<std::size_t, vision::kRegionClasses>& per_class) {
    std::printf("object classifier: %zu %s regions, %zu of them no object\n", n, split, per_class[vision::kNoObject]);
    std::fflush(stdout);
  };
  cb.classifier_epoch = [](int epoch, int epochs, double secs, double loss, double acc) {
    std::printf("object classifier epoch %d/%d %.1f s | loss %.4f | val accuracy %.3f\n", epoch, epochs, secs, loss, acc);
    std::fflush(stdout);
  };
  try {
    auto seg = vision::train_segmenter(train, val, cfg, a.out, a.data, cb);
    print_metrics("val", vision::evaluate_segmenter(seg, val));
  } catch (const model::ModelError& e) {
    throw ConfigError(e.what());
  }
  std::printf("model in %s\n", a.out.c_str());
  return 0;
}

struct EvalSegArgs {
  std::string model = "models/seg", data, split = "test", json;
  int threads = 0;
  bool no_classifier = false, no_mask = false, store_detector = false;
};

int run_eval_seg(const EvalSegArgs& a) {
  model::configure_torch(a.threads > 0 ? a.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  try {
    auto seg = vision::Segmenter::load(a.model);
    if (a.store_detector && (a.no_classifier || a.no_mask))
      throw ConfigError("eval-seg: --store-detector measures the model as it runs, not with --no-classifier or --no-mask");
    if (a.no_mask && !(seg.has_classifier() && seg.classifier->has_mask()))
      throw ConfigError("eval-seg: --no-mask: " + a.model + " has no mask head");
    seg.use_classifier = !a.no_classifier;
    seg.use_mask = !a.no_mask;
    const auto frames = vision::load_frames(a.data, a.split);
    const auto t0 = std::chrono::steady_clock::now();
    const auto m = vision::evaluate_segmenter(seg, frames);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / frames.count;
    print_metrics(a.split.c_str(), m);
    print_calibration(m);
    std::printf("%.1f ms per frame%s\n", ms, seg.has_classifier() && seg.use_classifier ? " (with the object classifier)" : "");
    if (!a.json.empty()) {
      auto j = vision::to_json(m);
      j["model"] = a.model;
      j["data"] = a.data;
      j["split"] = a.split;
      j["ms_per_frame"] = ms;
      j["object_classifier"] = seg.has_classifier() && seg.use_classifier;
      j["mask_head"] = seg.has_classifier() && seg.use_classifier && seg.classifier->has_mask() && seg.use_mask;
      j["weights"] = seg.manifest.value("weights", nlohmann::json());  // which model these figures are of (test_seg_accuracy)
      io::write_file_atomically(a.json, j.dump(2) + "\n");
    }
    if (a.store_detector) {  // the planner's detector model (docs/vision.md), kept with the model it describes
      seg.manifest["detector"] = vision::to_json(m).at("detector");
      seg.manifest["detector"]["measured_on"] = {{"data", a.data}, {"split", a.split}, {"frames", m.frames}};
      seg.save(a.model);
      std::printf("detector model stored in %s/manifest.json\n", a.model.c_str());
    }
  } catch (const model::ModelError& e) {
    throw ConfigError(e.what());
  } catch (const std::runtime_error& e) {
    throw ConfigError(e.what());
  }
  return 0;
}

struct VisionCommands final : CommandFamily {
  FramesArgs f;
  TrainSegArgs t;
  EvalSegArgs e;
  void add(CLI::App& app, std::function<int()>& action) override {
    auto* frames = app.add_subcommand("frames", "Render RGB-D frames with labels for the segmenter (parallel, resumable)");
    frames->add_option("--config", f.config, "frame dataset config (e.g. config/vision/frames.yaml)")->required();
    frames->add_option("--out", f.out, "output directory: <split>/NNNNNN_{rgb,depth,label}.png, frames.json")->required();
    frames->add_option("--jobs", f.jobs, "threads (default: all cores)");
    frames->add_option("--sim-config-dir", f.sim_config_dir, "directory of the room families and objects")->capture_default_str();
    frames->callback([this, &action] { action = [this] { return run_frames(f); }; });

    auto* train = app.add_subcommand("train-seg", "Train the segmenter on rendered frames (resumable)");
    train->add_option("--config", t.config, "training config (e.g. config/train/seg.yaml)")->required();
    train->add_option("--data", t.data, "frames directory (dafctl frames)")->required();
    train->add_option("--out", t.out, "model directory")->required();
    train->add_option("--set", t.sets, "override a config key: KEY=VALUE");
    train->callback([this, &action] { action = [this] { return run_train_seg(t); }; });

    auto* ev = app.add_subcommand("eval-seg", "Mean and per-category IoU of a segmenter on a split of frames");
    ev->add_option("--model", e.model, "segmenter directory")->capture_default_str();
    ev->add_option("--data", e.data, "frames directory")->required();
    ev->add_option("--split", e.split, "train | val | test")->capture_default_str();
    ev->add_option("--json", e.json, "write the metrics here");
    ev->add_option("--threads", e.threads, "LibTorch threads (default: all cores)");
    ev->add_flag("--no-classifier", e.no_classifier, "the pixel network alone, without the object classifier (an ablation)");
    ev->add_flag("--no-mask", e.no_mask, "each region's pixels as the pixel network drew them, without the mask head (an ablation)");
    ev->add_flag("--store-detector", e.store_detector, "store the detector model (detection by range and size) in the model's manifest");
    ev->callback([this, &action] { action = [this] { return run_eval_seg(e); }; });
  }
};

}  // namespace

DAFCTL_COMMAND_FAMILY(VisionCommands, 80)

}  // namespace daf::dafctl
