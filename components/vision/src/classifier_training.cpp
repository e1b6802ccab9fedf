// Training the object classifier, the segmenter's second stage
// (object_classifier.hpp), on the regions its pixel network finds.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "daf/vision/seg_training.hpp"

namespace daf::vision {
namespace {

struct RegionSet {
  torch::Tensor crops, scalars, labels;
  torch::Tensor masks;  // N x crop x crop: the truth of the mask head (the region's category's pixels); empty without one
  std::array<std::size_t, kRegionClasses> per_class{};
  std::size_t size() const { return static_cast<std::size_t>(labels.size(0)); }
};

// A region's truth: its most common object category when that covers at
// least 30 % of its pixels, otherwise no object (the pixel network's false
// alarms). Read at the frame pixels the region's plane pixels stand for.
int region_label(const ObjectRegion& r, const std::uint8_t* labels, int plane_width, int frame_width, int scale) {
  std::array<std::size_t, kNumCategories> count{};
  for (auto p : r.pixels) {
    const auto x = p % static_cast<std::size_t>(plane_width), y = p / static_cast<std::size_t>(plane_width);
    const int l = labels[y * static_cast<std::size_t>(scale * frame_width) + x * static_cast<std::size_t>(scale)];
    if (l >= kLabelFirstCategory) ++count[static_cast<std::size_t>(l - kLabelFirstCategory)];
  }
  const auto best = std::max_element(count.begin(), count.end());
  return 10 * *best >= 3 * r.pixels.size() ? static_cast<int>(best - count.begin()) : kNoObject;
}

// The regions of the pixel network at the mapper's scale (2), each `copies`
// times: as found, then with a window moved and resized at random.
RegionSet region_set(Segmenter& seg, const FrameSet& f, const ClassifierConfig& c, int copies, std::uint64_t seed) {
  constexpr int kScale = 2;
  const bool was = seg.use_classifier;
  seg.use_classifier = false;
  std::mt19937_64 rng(seed);
  const auto px = static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height);
  const auto crop_floats = static_cast<std::size_t>(kRegionChannels * c.crop * c.crop);
  const auto mask_bytes = static_cast<std::size_t>(c.crop * c.crop);
  const bool with_mask = c.mask_channels > 0;
  std::vector<float> crops, scalars;
  std::vector<std::uint8_t> masks;
  std::vector<std::int64_t> labels;
  RegionSet out;
  const float fx = f.fx > 0 ? f.fx : 0.5f * static_cast<float>(f.width);
  for (std::size_t i = 0; i < f.count; ++i) {
    const FrameView view{&f.rgb[i * px * 3], &f.depth[i * px], f.width, f.height, fx};
    const auto s = seg.segment(view.rgb, view.depth, f.width, f.height, kScale, fx);
    const auto regions = object_regions(s.object_prob, s.width, s.height, kScale, view.depth, f.width);
    std::vector<int> id(s.object_prob.size(), -1);
    for (std::size_t r = 0; r < regions.size(); ++r)
      for (auto p : regions[r].pixels) id[p] = static_cast<int>(r);
    for (std::size_t r = 0; r < regions.size(); ++r) {
      const int label = region_label(regions[r], &f.labels[i * px], s.width, f.width, kScale);
      for (int k = 0; k < copies; ++k) {
        crops.resize(crops.size() + crop_floats);
        scalars.resize(scalars.size() + kRegionScalars);
        const RegionWindow w(regions[r], c, k == 0 ? nullptr : &rng);
        region_input(view, regions[r], w, static_cast<int>(r), id, s.width, kScale, &crops[crops.size() - crop_floats],
                     &scalars[scalars.size() - kRegionScalars]);
        if (with_mask) {
          masks.resize(masks.size() + mask_bytes);
          region_mask_target(w, &f.labels[i * px], f.width, f.height, kLabelFirstCategory + label, &masks[masks.size() - mask_bytes]);
        }
        labels.push_back(label);
        ++out.per_class[static_cast<std::size_t>(label)];
      }
    }
  }
  seg.use_classifier = was;
  const auto n = static_cast<std::int64_t>(labels.size());
  out.crops = torch::from_blob(crops.data(), {n, kRegionChannels, c.crop, c.crop}).clone();
  out.scalars = torch::from_blob(scalars.data(), {n, kRegionScalars}).clone();
  out.labels = torch::from_blob(labels.data(), {n}, torch::kInt64).clone();
  if (with_mask) out.masks = torch::from_blob(masks.data(), {n, c.crop, c.crop}, torch::kUInt8).clone();
  return out;
}

// The temperature that minimises the validation regions' negative log-likelihood.
float fit_temperature(ObjectClassifier& net, const RegionSet& val) {
  if (val.size() == 0) return 1.0f;
  torch::NoGradGuard no_grad;
  net->eval();
  const auto logits = net->forward(val.crops, val.scalars);
  float best = 1.0f;
  double best_nll = 1e300;
  for (float t = 0.5f; t <= 4.0f + 1e-6f; t += 0.05f) {
    const double nll = torch::nn::functional::cross_entropy(logits / t, val.labels).item<double>();
    if (nll < best_nll) best_nll = nll, best = t;
  }
  return best;
}

double accuracy(ObjectClassifier& net, const RegionSet& set) {
  if (set.size() == 0) return 0;
  torch::NoGradGuard no_grad;
  net->eval();
  return net->forward(set.crops, set.scalars).argmax(1).eq(set.labels).to(torch::kFloat64).mean().item<double>();
}

// Cross-entropy of the categories; with a mask head, plus the mean binary
// cross-entropy of the masks of the regions that are objects (Mask R-CNN's
// rule: a false region has no mask to learn).
torch::Tensor batch_loss(ObjectClassifier& net, const torch::Tensor& crops, const torch::Tensor& scalars, const torch::Tensor& labels,
                         const torch::Tensor& masks, bool flipped) {
  namespace F = torch::nn::functional;
  if (!net->has_mask()) return F::cross_entropy(net->forward(crops, scalars), labels);
  const auto rows = labels.ne(kNoObject).nonzero().squeeze(1);
  auto [logits, mask_logits] = net->forward_with_mask(crops, scalars, rows);
  auto loss = F::cross_entropy(logits, labels);
  if (rows.numel() == 0) return loss;
  auto target = masks.index_select(0, rows).to(torch::kFloat32);
  if (flipped) target = target.flip({2});
  return loss + F::binary_cross_entropy_with_logits(mask_logits, target);
}

}  // namespace

nlohmann::json train_object_classifier(Segmenter& seg, const FrameSet& train, const FrameSet& val, const ClassifierTrainConfig& c,
                                       std::uint64_t seed, const SegTrainCallbacks& cb) {
  torch::manual_seed(seed);
  const auto tr = region_set(seg, train, c.model, c.copies, seed);
  const auto va = region_set(seg, val, c.model, 1, seed + 1);
  if (cb.regions) {
    cb.regions("train", tr.size(), tr.per_class);
    cb.regions("val", va.size(), va.per_class);
  }
  if (tr.size() == 0) throw model::ModelError("object classifier: the pixel network found no regions in the training frames");
  ObjectClassifier net(c.model);
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(c.learning_rate).weight_decay(1e-4));
  const auto n = static_cast<std::int64_t>(tr.size());
  nlohmann::json history = nlohmann::json::array();
  for (int epoch = 0; epoch < c.epochs; ++epoch) {
    const auto t0 = std::chrono::steady_clock::now();
    const double lr = c.learning_rate * (0.05 + 0.95 * 0.5 * (1 + std::cos(M_PI * epoch / c.epochs)));
    for (auto& group : opt.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    net->train();
    const auto order = torch::randperm(n, torch::kInt64);
    double sum = 0;
    std::int64_t batches = 0;
    for (std::int64_t b = 0; b < n; b += c.batch_size, ++batches) {
      const auto idx = order.narrow(0, b, std::min<std::int64_t>(c.batch_size, n - b));
      auto crops = tr.crops.index_select(0, idx);
      const bool flip = torch::rand({1}).item<float>() < 0.5f;  // left-right: the categories have no handedness
      if (flip) crops = crops.flip({3});
      opt.zero_grad();
      auto loss = batch_loss(net, crops, tr.scalars.index_select(0, idx), tr.labels.index_select(0, idx),
                             net->has_mask() ? tr.masks.index_select(0, idx) : torch::Tensor(), flip);
      loss.backward();
      opt.step();
      sum += loss.item<double>();
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double acc = accuracy(net, va);
    history.push_back({{"epoch", epoch + 1}, {"seconds", secs}, {"train_loss", sum / static_cast<double>(batches)}, {"val_accuracy", acc}});
    if (cb.classifier_epoch) cb.classifier_epoch(epoch + 1, c.epochs, secs, sum / static_cast<double>(batches), acc);
  }
  auto config = c.model;
  config.temperature = fit_temperature(net, va);
  net->eval();
  seg.set_classifier(config, net);
  nlohmann::json regions = nlohmann::json::object();
  regions["train"] = tr.per_class;
  regions["val"] = va.per_class;
  return {{"history", history}, {"temperature", config.temperature}, {"regions_per_class", regions},
          {"val_accuracy", accuracy(net, va)}};
}

}  // namespace daf::vision
