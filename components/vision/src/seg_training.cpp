#include "daf/vision/seg_training.hpp"

#include <chrono>
#include <cmath>
#include <algorithm>
#include <random>
#include <thread>

#include "daf/model/checkpoint.hpp"
#include "daf/model/model_file.hpp"
#include "daf/model/torch_threads.hpp"

namespace daf::vision {


namespace {

ClassifierTrainConfig classifier_train_config(const config::Config& c) {
  c.require_only({"enabled", "crop", "channels", "hidden", "margin", "mask_channels", "epochs", "batch_size", "learning_rate", "copies"});
  ClassifierTrainConfig t;
  t.enabled = c.get_or<bool>("enabled", t.enabled);
  t.model.crop = c.get_or<int>("crop", t.model.crop);
  if (c.has("channels")) {
    t.model.channels.clear();
    for (double v : c.get<std::vector<double>>("channels")) t.model.channels.push_back(static_cast<int>(v));
  }
  t.model.hidden = c.get_or<int>("hidden", t.model.hidden);
  t.model.margin = static_cast<float>(c.get_or<double>("margin", t.model.margin));
  t.model.mask_channels = c.get_or<int>("mask_channels", t.model.mask_channels);
  if (t.model.mask_channels < 0 || t.model.mask_channels % 2 != 0) c.fail("mask_channels", "0 (no mask head) or an even width");
  t.epochs = c.get_or<int>("epochs", t.epochs);
  t.batch_size = c.get_or<int>("batch_size", t.batch_size);
  t.learning_rate = c.get_or<double>("learning_rate", t.learning_rate);
  t.copies = c.get_or<int>("copies", t.copies);
  if (t.model.channels.size() != 3) c.fail("channels", "expected 3 widths");
  if (t.model.crop < 8 || t.model.crop % 4 != 0) c.fail("crop", "a multiple of 4, at least 8");
  if (t.epochs < 1 || t.batch_size < 1 || t.copies < 1) c.fail("epochs", "epochs, batch_size and copies >= 1");
  return t;
}

}  // namespace

SegTrainConfig SegTrainConfig::from(const config::Config& c) {
  c.require_only({"model", "classifier", "epochs", "batch_size", "crop", "learning_rate", "final_learning_rate_fraction",
                  "weight_decay", "class_weight_power", "seed", "threads"});
  SegTrainConfig t;
  const auto m = c.child_or_empty("model");
  m.require_only({"channels", "decoder_channels", "use_depth", "depth_scale", "split_heads"});
  t.model.split_heads = m.get_or<bool>("split_heads", t.model.split_heads);
  t.classifier = classifier_train_config(c.child_or_empty("classifier"));
  if (m.has("channels")) {
    t.model.channels.clear();
    for (double v : m.get<std::vector<double>>("channels")) t.model.channels.push_back(static_cast<int>(v));
    if (t.model.channels.size() != 3) m.fail("channels", "expected 3 widths");
  }
  t.model.decoder_channels = m.get_or<int>("decoder_channels", t.model.decoder_channels);
  t.model.use_depth = m.get_or<bool>("use_depth", t.model.use_depth);
  t.model.depth_scale = static_cast<float>(m.get_or<double>("depth_scale", t.model.depth_scale));
  t.epochs = c.get_or<int>("epochs", t.epochs);
  t.batch_size = c.get_or<int>("batch_size", t.batch_size);
  t.crop = c.get_or<int>("crop", t.crop);
  t.learning_rate = c.get_or<double>("learning_rate", t.learning_rate);
  t.final_learning_rate_fraction = c.get_or<double>("final_learning_rate_fraction", t.final_learning_rate_fraction);
  t.weight_decay = c.get_or<double>("weight_decay", t.weight_decay);
  t.class_weight_power = c.get_or<double>("class_weight_power", t.class_weight_power);
  t.seed = c.get_or<std::uint64_t>("seed", t.seed);
  t.threads = c.get_or<int>("threads", t.threads);
  if (t.epochs < 1 || t.batch_size < 1 || t.crop < 16 || t.crop % 8 != 0) c.fail("crop", "epochs and batch_size >= 1, crop a multiple of 8 >= 16");
  return t;
}

nlohmann::json SegTrainConfig::to_json() const {
  nlohmann::json cl = {{"enabled", classifier.enabled}};
  if (classifier.enabled)
    cl.update({{"model", vision::to_json(classifier.model)}, {"epochs", classifier.epochs}, {"batch_size", classifier.batch_size},
               {"learning_rate", classifier.learning_rate}, {"copies", classifier.copies}});
  return {{"model", vision::to_json(model)}, {"classifier", cl}, {"epochs", epochs}, {"batch_size", batch_size}, {"crop", crop},
          {"learning_rate", learning_rate}, {"final_learning_rate_fraction", final_learning_rate_fraction},
          {"weight_decay", weight_decay}, {"class_weight_power", class_weight_power}, {"seed", seed}};
}

double calibration_error(const std::array<SegMetrics::Bin, 10>& bins) {
  double total = 0, err = 0;
  for (const auto& b : bins) {
    total += static_cast<double>(b.count);
    err += std::abs(b.predicted - b.observed);
  }
  return total > 0 ? err / total : 0;
}

namespace {

nlohmann::json reliability_json(const std::array<SegMetrics::Bin, 10>& bins) {
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t k = 0; k < bins.size(); ++k) {
    const auto& b = bins[k];
    const double n = static_cast<double>(b.count);
    rows.push_back({{"bin", {0.1 * static_cast<double>(k), 0.1 * static_cast<double>(k + 1)}}, {"count", b.count},
                    {"mean_predicted", n > 0 ? b.predicted / n : 0.0}, {"observed", n > 0 ? b.observed / n : 0.0}});
  }
  return rows;
}

nlohmann::json detection_json(const SegMetrics& m) {
  const auto rate = [](std::uint64_t a, std::uint64_t b) { return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0; };
  const auto row = [&](const SegMetrics::Detection& d, const char* key, double value) {
    return nlohmann::json{{key, value}, {"objects", d.objects}, {"p_detected", rate(d.detected, d.objects)},
                          {"p_categorised", rate(d.categorised, d.objects)}};
  };
  nlohmann::json cells = nlohmann::json::array(), by_range = nlohmann::json::array(), by_size = nlohmann::json::array();
  for (std::size_t r = 0; r < 5; ++r) {
    SegMetrics::Detection sum;
    for (std::size_t z = 0; z < 5; ++z) {
      const auto& d = m.detection[r][z];
      sum.objects += d.objects, sum.detected += d.detected, sum.categorised += d.categorised;
      auto cell = row(d, "range_max_m", SegMetrics::kRangeEdges[r]);
      cell["size_max_px"] = SegMetrics::kSizeEdges[z];
      cells.push_back(cell);
    }
    by_range.push_back(row(sum, "range_max_m", SegMetrics::kRangeEdges[r]));
  }
  for (std::size_t z = 0; z < 5; ++z) {
    SegMetrics::Detection sum;
    for (std::size_t r = 0; r < 5; ++r) {
      const auto& d = m.detection[r][z];
      sum.objects += d.objects, sum.detected += d.detected, sum.categorised += d.categorised;
    }
    by_size.push_back(row(sum, "size_max_px", SegMetrics::kSizeEdges[z]));
  }
  return {{"range_edges_m", SegMetrics::kRangeEdges}, {"size_edges_px", SegMetrics::kSizeEdges}, {"by_range", by_range},
          {"by_size", by_size}, {"cells", cells},
          {"rule", "an object is detected when at least half its pixels have P(object) >= 0.5, categorised when the mean "
                   "P(c | object) of those pixels ranks its category first"}};
}

}  // namespace

nlohmann::json to_json(const SegMetrics& m) {
  nlohmann::json iou = nlohmann::json::object();
  for (int k = 0; k < kSegClasses; ++k)
    if (m.support[static_cast<std::size_t>(k)] > 0) iou[std::to_string(k)] = m.iou[static_cast<std::size_t>(k)];
  return {{"mean_iou", m.mean_iou}, {"mean_object_iou", m.mean_object_iou}, {"pixel_accuracy", m.pixel_accuracy}, {"any_object_iou", m.any_object_iou},
          {"objectness_iou", m.objectness_iou}, {"object_recall", m.object_recall}, {"object_precision", m.object_precision},
          {"false_object_near_share", m.false_object_near_share}, {"category_top1_given_object", m.category_top1}, {"category_top3_given_object", m.category_top3},
          {"frames", m.frames}, {"iou_by_label", iou},
          {"objectness_calibration_error", calibration_error(m.objectness_reliability)},
          {"category_calibration_error", calibration_error(m.category_reliability)},
          {"reliability", {{"objectness", reliability_json(m.objectness_reliability)}, {"category", reliability_json(m.category_reliability)}}},
          {"detector", detection_json(m)}};
}

namespace {

std::size_t bin_of(double v, const std::array<double, 5>& edges) {
  std::size_t k = 0;
  while (k + 1 < edges.size() && v >= edges[k]) ++k;
  return k;
}

void add_reliability(std::array<SegMetrics::Bin, 10>& bins, float p, bool truth) {
  auto& b = bins[static_cast<std::size_t>(std::clamp(static_cast<int>(p * 10), 0, 9))];
  ++b.count;
  b.predicted += p;
  b.observed += truth;
}

// The true objects of one frame (8-connected pixels of one category label),
// each scored against the segmentation into the detector table.
void score_objects(const std::uint8_t* labels, const float* depth, int w, int h, const Segmentation& seg, SegMetrics& m) {
  const auto px = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::vector<char> seen(px, 0);
  std::vector<std::size_t> stack, pixels;
  std::vector<float> depths;
  for (std::size_t start = 0; start < px; ++start) {
    const int label = labels[start];
    if (seen[start] || label < kLabelFirstCategory) continue;
    seen[start] = 1;
    stack.assign(1, start);
    pixels.clear();
    depths.clear();
    while (!stack.empty()) {
      const std::size_t p = stack.back();
      stack.pop_back();
      pixels.push_back(p);
      if (depth[p] > 0) depths.push_back(depth[p]);
      const int x = static_cast<int>(p % static_cast<std::size_t>(w)), y = static_cast<int>(p / static_cast<std::size_t>(w));
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const auto q = static_cast<std::size_t>(ny * w + nx);
          if (!seen[q] && labels[q] == label) seen[q] = 1, stack.push_back(q);
        }
    }
    if (depths.empty()) continue;
    std::nth_element(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2), depths.end());
    auto& cell = m.detection[bin_of(depths[depths.size() / 2], SegMetrics::kRangeEdges)][bin_of(static_cast<double>(pixels.size()), SegMetrics::kSizeEdges)];
    ++cell.objects;
    std::array<double, kNumCategories> mean{};
    std::size_t found = 0;
    for (auto p : pixels) {
      if (seg.object_prob[p] < 0.5f) continue;
      ++found;
      for (int k = 0; k < kNumCategories; ++k) mean[static_cast<std::size_t>(k)] += seg.category_prob[static_cast<std::size_t>(k) * px + p];
    }
    if (2 * found < pixels.size()) continue;
    ++cell.detected;
    const auto truth = static_cast<std::size_t>(label - kLabelFirstCategory);
    cell.categorised += std::max_element(mean.begin(), mean.end()) - mean.begin() == static_cast<std::ptrdiff_t>(truth);
  }
}

// True object pixels grown by `r` pixels (a square neighbourhood).
std::vector<char> near_objects(const std::uint8_t* labels, int w, int h, int r) {
  std::vector<char> near(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (labels[static_cast<std::size_t>(y * w + x)] < kLabelFirstCategory) continue;
      for (int ny = std::max(0, y - r); ny <= std::min(h - 1, y + r); ++ny)
        for (int nx = std::max(0, x - r); nx <= std::min(w - 1, x + r); ++nx) near[static_cast<std::size_t>(ny * w + nx)] = 1;
    }
  return near;
}

}  // namespace

SegMetrics evaluate_segmenter(Segmenter& s, const FrameSet& f) {
  SegMetrics m;
  std::array<std::uint64_t, kSegClasses> inter{}, uni{}, support{};
  std::uint64_t correct = 0, total = 0, obj_inter = 0, obj_union = 0;
  std::uint64_t soft_inter = 0, soft_true = 0, soft_pred = 0, top1 = 0, top3 = 0, false_near = 0;
  const auto px = static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height);
  for (std::size_t i = 0; i < f.count; ++i) {
    const auto seg = s.segment(&f.rgb[i * px * 3], &f.depth[i * px], f.width, f.height, 1, f.fx);
    score_objects(&f.labels[i * px], &f.depth[i * px], f.width, f.height, seg, m);
    const auto near = near_objects(&f.labels[i * px], f.width, f.height, 2);
    for (std::size_t p = 0; p < px; ++p) {
      const int t = f.labels[i * px + p], y = seg.labels[p];
      ++support[static_cast<std::size_t>(t)];
      correct += t == y;
      const bool to = t >= kLabelFirstCategory, yo = y >= kLabelFirstCategory;
      obj_inter += to && yo;
      obj_union += to || yo;
      const bool so = seg.object_prob[p] >= 0.5f;
      soft_inter += to && so;
      soft_true += to;
      soft_pred += so;
      false_near += so && !to && near[p];
      add_reliability(m.objectness_reliability, seg.object_prob[p], to);
      if (to) {  // the rank of the true category in P(c | object)
        const float pt = seg.category_prob[static_cast<std::size_t>(t - kLabelFirstCategory) * px + p];
        int above = 0;
        float top = 0;
        for (int k = 0; k < kNumCategories; ++k) {
          const float v = seg.category_prob[static_cast<std::size_t>(k) * px + p];
          above += v > pt;
          top = std::max(top, v);
        }
        top1 += above == 0;
        top3 += above < 3;
        add_reliability(m.category_reliability, top, above == 0);
      }
      ++total;
      if (t == y) {
        ++inter[static_cast<std::size_t>(t)];
        ++uni[static_cast<std::size_t>(t)];
      } else {
        ++uni[static_cast<std::size_t>(t)];
        ++uni[static_cast<std::size_t>(y)];
      }
    }
  }
  m.frames = f.count;
  m.support = support;
  int present = 0, objects = 0;
  for (int k = 0; k < kSegClasses; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    if (uni[ks]) m.iou[ks] = static_cast<double>(inter[ks]) / static_cast<double>(uni[ks]);
    if (!support[ks]) continue;
    m.mean_iou += m.iou[ks];
    ++present;
    if (k >= kLabelFirstCategory) {
      m.mean_object_iou += m.iou[ks];
      ++objects;
    }
  }
  m.mean_iou /= std::max(1, present);
  m.mean_object_iou /= std::max(1, objects);
  m.pixel_accuracy = total ? static_cast<double>(correct) / static_cast<double>(total) : 0;
  m.any_object_iou = obj_union ? static_cast<double>(obj_inter) / static_cast<double>(obj_union) : 0;
  const auto ratio = [](std::uint64_t a, std::uint64_t b) { return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0; };
  m.objectness_iou = ratio(soft_inter, soft_true + soft_pred - soft_inter);
  m.object_recall = ratio(soft_inter, soft_true);
  m.object_precision = ratio(soft_inter, soft_pred);
  m.false_object_near_share = ratio(false_near, soft_pred - soft_inter);
  m.category_top1 = ratio(top1, soft_true);
  m.category_top3 = ratio(top3, soft_true);
  return m;
}

namespace {

// Class weights from the training labels: (frequency / max frequency)^-power,
// capped at 50: over the 32 labels, or (split heads) over background,
// furniture and object, then over the categories among the objects.
torch::Tensor weights_of(const std::vector<double>& count, double power) {
  const double mx = *std::max_element(count.begin(), count.end());
  std::vector<float> w(count.size());
  for (std::size_t k = 0; k < count.size(); ++k)
    w[k] = count[k] > 0 ? static_cast<float>(std::min(50.0, std::pow(count[k] / mx, -power))) : 0.0f;
  return torch::tensor(w);
}

struct ClassWeights {
  torch::Tensor labels, stuff, categories;
};

ClassWeights class_weights(const FrameSet& f, double power) {
  std::vector<double> count(kSegClasses, 0.0);
  for (auto l : f.labels) ++count[l];
  std::vector<double> stuff{count[0], count[1], 0.0}, categories(count.begin() + kLabelFirstCategory, count.end());
  for (double c : categories) stuff[2] += c;
  return {weights_of(count, power), weights_of(stuff, power), weights_of(categories, power)};
}

// A batch of random crops (and flips) of random frames.
std::pair<torch::Tensor, torch::Tensor> batch(const FrameSet& f, const SegConfig& mc, int n, int crop, std::mt19937_64& rng) {
  const auto px = static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height);
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(n * crop * crop * 3)), lab(static_cast<std::size_t>(n * crop * crop));
  std::vector<float> dep(static_cast<std::size_t>(n * crop * crop));
  for (int b = 0; b < n; ++b) {
    const std::size_t i = std::uniform_int_distribution<std::size_t>(0, f.count - 1)(rng);
    const int x0 = std::uniform_int_distribution<int>(0, f.width - crop)(rng), y0 = std::uniform_int_distribution<int>(0, f.height - crop)(rng);
    const bool flip = rng() & 1;
    for (int y = 0; y < crop; ++y)
      for (int x = 0; x < crop; ++x) {
        const int sx = x0 + (flip ? crop - 1 - x : x);
        const std::size_t src = i * px + static_cast<std::size_t>((y0 + y) * f.width + sx);
        const auto dst = static_cast<std::size_t>((b * crop + y) * crop + x);
        for (int c = 0; c < 3; ++c) rgb[dst * 3 + static_cast<std::size_t>(c)] = f.rgb[src * 3 + static_cast<std::size_t>(c)];
        dep[dst] = f.depth[src];
        lab[dst] = f.labels[src];
      }
  }
  auto x = seg_input(rgb.data(), dep.data(), n, crop, crop, mc);
  auto y = torch::from_blob(lab.data(), {n, crop, crop}, torch::kUInt8).to(torch::kLong);
  return {x, y};
}

// The joint head: cross-entropy over the 32 labels with their weights.
// Split heads: the stuff head over background, furniture and object, and
// the category head over the object pixels, each with its own weights.
torch::Tensor seg_loss(const torch::Tensor& logits, const torch::Tensor& y, const ClassWeights& weights, bool split) {
  namespace F = torch::nn::functional;
  if (!split) return F::cross_entropy(logits, y, F::CrossEntropyFuncOptions().weight(weights.labels));
  const auto stuff = F::cross_entropy(logits.narrow(1, 0, 3), y.clamp_max(kLabelFirstCategory),
                                      F::CrossEntropyFuncOptions().weight(weights.stuff));
  const auto is_object = y >= kLabelFirstCategory;
  if (!is_object.any().item<bool>()) return stuff;
  const auto category_target = torch::where(is_object, y - kLabelFirstCategory, torch::full_like(y, -100));
  const auto category = F::cross_entropy(logits.narrow(1, 3, kNumCategories), category_target,
                                         F::CrossEntropyFuncOptions().weight(weights.categories).ignore_index(-100));
  return stuff + category;
}

}  // namespace

Segmenter train_segmenter(const FrameSet& train, const FrameSet& val, const SegTrainConfig& cfg, const std::string& out_dir,
                          const std::string& data_dir, const SegTrainCallbacks& cb) {
  const int threads = cfg.threads > 0 ? cfg.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  model::configure_torch(threads);
  if (train.width < cfg.crop || train.height < cfg.crop) throw model::ModelError(data_dir + ": frames smaller than the crop");
  const nlohmann::json key = {{"config", cfg.to_json()}, {"data", data_dir}, {"train_frames", train.count}, {"val_frames", val.count}};
  model::Checkpoint ckpt(out_dir, key);
  if (ckpt.finished()) return Segmenter::load(out_dir);
  ckpt.open();
  torch::manual_seed(cfg.seed);
  Segmenter seg = ckpt.resuming() ? Segmenter::load(ckpt.dir()) : Segmenter(cfg.model);
  torch::optim::Adam opt(seg.net->parameters(), torch::optim::AdamOptions(cfg.learning_rate).weight_decay(cfg.weight_decay));
  const int start = ckpt.restore(opt);
  if (ckpt.resuming() && cb.resumed) cb.resumed(start);
  const auto weights = class_weights(train, cfg.class_weight_power);
  // An epoch is one random crop per training frame.
  const std::size_t batches = std::max<std::size_t>(1, train.count / static_cast<std::size_t>(cfg.batch_size));
  for (int epoch = start; epoch < cfg.epochs; ++epoch) {
    const auto t0 = std::chrono::steady_clock::now();
    const double lr = model::set_cosine_learning_rate<torch::optim::Adam, torch::optim::AdamOptions>(
        opt, cfg.learning_rate, cfg.final_learning_rate_fraction, epoch, cfg.epochs);
    std::mt19937_64 rng(cfg.seed * 1000003 + static_cast<std::uint64_t>(epoch));  // resume draws the same crops
    seg.net->train();
    double sum = 0;
    for (std::size_t b = 0; b < batches; ++b) {
      auto [x, y] = batch(train, cfg.model, cfg.batch_size, cfg.crop, rng);
      opt.zero_grad();
      auto loss = seg_loss(seg.net->forward(x), y, weights, cfg.model.split_heads);
      loss.backward();
      opt.step();
      sum += loss.item<double>();
      if (cb.batch) cb.batch(epoch, b + 1, batches, sum / static_cast<double>(b + 1));
    }
    const auto val_metrics = val.count ? evaluate_segmenter(seg, val) : SegMetrics{};
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    seg.save(ckpt.dir());
    ckpt.commit(opt, epoch + 1, secs,
                {{"epoch", epoch + 1}, {"seconds", secs}, {"learning_rate", lr}, {"train_loss", sum / static_cast<double>(batches)},
                 {"val_mean_iou", val_metrics.mean_iou}, {"val_mean_object_iou", val_metrics.mean_object_iou}});
    if (cb.epoch) cb.epoch(epoch + 1, cfg.epochs, secs, sum / static_cast<double>(batches), val_metrics);
  }
  nlohmann::json classifier_history;
  if (cfg.classifier.enabled) classifier_history = train_object_classifier(seg, train, val, cfg.classifier, cfg.seed, cb);
  seg.manifest = {{"run_key", key},
                  {"training", {{"config", cfg.to_json()}, {"data", data_dir}, {"frames", {{"train", train.count}, {"val", val.count}}},
                                {"generated_by", model::read_json_or_null(data_dir + "/frames.json")},
                                {"seconds", ckpt.seconds()}, {"threads", threads}, {"machine", model::machine_description()},
                                {"history", ckpt.history()}, {"classifier", classifier_history}}}};
  if (val.count) seg.manifest["metrics"]["val"] = to_json(evaluate_segmenter(seg, val));
  seg.save(out_dir);
  ckpt.remove();
  return seg;
}

}  // namespace daf::vision
