#include "daf/vision/segmenter.hpp"

#include <algorithm>
#include <optional>

namespace daf::vision {
namespace {

torch::nn::Sequential conv_bn(int in, int out, int stride, int dilation = 1) {
  return torch::nn::Sequential(
      torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 3).stride(stride).padding(dilation).dilation(dilation).bias(false)),
      torch::nn::BatchNorm2d(out), torch::nn::ReLU(torch::nn::ReLUOptions().inplace(true)));
}

torch::Tensor up_to(const torch::Tensor& x, const torch::Tensor& like) {
  return torch::nn::functional::interpolate(
      x, torch::nn::functional::InterpolateFuncOptions().size(std::vector<int64_t>{like.size(2), like.size(3)}).mode(torch::kNearest));
}

}  // namespace

nlohmann::json to_json(const SegConfig& c) {
  return {{"channels", c.channels}, {"decoder_channels", c.decoder_channels}, {"use_depth", c.use_depth},
          {"depth_scale", c.depth_scale}, {"split_heads", c.split_heads}};
}

SegConfig seg_config_from_json(const nlohmann::json& j) {
  SegConfig c;
  c.channels = j.value("channels", c.channels);
  c.decoder_channels = j.value("decoder_channels", c.decoder_channels);
  c.use_depth = j.value("use_depth", c.use_depth);
  c.depth_scale = j.value("depth_scale", c.depth_scale);
  c.split_heads = j.value("split_heads", c.split_heads);  // absent in the models made before the heads were split
  if (c.channels.size() != 3 || c.decoder_channels < 1) throw model::ModelError("segmenter: channels needs 3 widths");
  return c;
}

// The split heads' logits: 3 stuff classes (background, furniture, object), then the 30 categories.
constexpr int kStuffClasses = 3;

SegNetImpl::SegNetImpl(const SegConfig& c) : split_heads(c.split_heads) {
  const int c0 = c.channels[0], c1 = c.channels[1], c2 = c.channels[2], d = c.decoder_channels;
  stem = register_module("stem", conv_bn(c.use_depth ? 4 : 3, c0, 2));
  down1 = register_module("down1", conv_bn(c0, c1, 2));
  down2 = register_module("down2", conv_bn(c1, c2, 2));
  context = register_module("context", conv_bn(c2, c2, 1, 2));
  up1 = register_module("up1", conv_bn(c2 + c1, d, 1));
  up2 = register_module("up2", torch::nn::Sequential(torch::nn::Conv2d(torch::nn::Conv2dOptions(d + c0, c0, 1).bias(false)),
                                                       torch::nn::BatchNorm2d(c0), torch::nn::ReLU(torch::nn::ReLUOptions().inplace(true))));
  const int outputs = c.split_heads ? kStuffClasses + kNumCategories : kSegClasses;
  classifier = register_module("classifier", torch::nn::Conv2d(torch::nn::Conv2dOptions(c0, outputs, 1)));
}

torch::Tensor SegNetImpl::probabilities(const torch::Tensor& logits) const {
  if (!split_heads) return torch::softmax(logits, 1);
  const auto stuff = torch::softmax(logits.narrow(1, 0, kStuffClasses), 1);
  const auto category = torch::softmax(logits.narrow(1, kStuffClasses, kNumCategories), 1);
  return torch::cat({stuff.narrow(1, 0, 2), category * stuff.narrow(1, 2, 1)}, 1);
}

torch::Tensor SegNetImpl::forward(const torch::Tensor& x, bool full_resolution) {
  const auto s1 = stem->forward(x);   // 1/2
  const auto s2 = down1->forward(s1);  // 1/4
  auto h = context->forward(down2->forward(s2));  // 1/8
  h = up1->forward(torch::cat({up_to(h, s2), s2}, 1));
  h = up2->forward(torch::cat({up_to(h, s1), s1}, 1));
  if (!full_resolution) return classifier->forward(h);
  return torch::nn::functional::interpolate(
      classifier->forward(h), torch::nn::functional::InterpolateFuncOptions()
                                  .size(std::vector<int64_t>{x.size(2), x.size(3)})
                                  .mode(torch::kBilinear)
                                  .align_corners(false));
}

torch::Tensor seg_input(const std::uint8_t* rgb, const float* depth, int n, int h, int w, const SegConfig& c) {
  auto colour = torch::from_blob(const_cast<std::uint8_t*>(rgb), {n, h, w, 3}, torch::kUInt8)
                    .permute({0, 3, 1, 2})
                    .to(torch::kFloat32)
                    .div_(255.0f)
                    .sub_(0.5f);
  if (!c.use_depth) return colour.contiguous();
  auto d = torch::from_blob(const_cast<float*>(depth), {n, 1, h, w}, torch::kFloat32).div(c.depth_scale).sub_(0.5f);
  return torch::cat({colour, d}, 1).contiguous();
}

Segmenter::Segmenter(const SegConfig& c) : config(c), net(c) {}

void Segmenter::save(const std::string& dir) const {
  model::NamedTensors state;
  model::append_state(state, "net.", *net);
  nlohmann::json m = manifest;
  m["kind"] = "segmenter";
  m["model"] = to_json(config);
  if (has_classifier()) {
    model::append_state(state, "classifier.", *classifier);
    m["model"]["classifier"] = to_json(classifier_config);
  } else {
    m["model"].erase("classifier");
  }
  model::write_model_files(dir, state, m);
}

Segmenter Segmenter::load(const std::string& dir) {
  const auto m = model::read_manifest(dir);
  SegConfig c;
  std::optional<ClassifierConfig> cc;
  try {
    if (m.value("kind", std::string()) != "segmenter")
      throw model::ModelError("kind is '" + m.value("kind", std::string()) + "', not 'segmenter'");
    c = seg_config_from_json(m.at("model"));
    if (m.at("model").contains("classifier")) cc = classifier_config_from_json(m.at("model").at("classifier"));
  } catch (const std::exception& e) {
    throw model::ModelError(dir + "/manifest.json: " + e.what());
  }
  Segmenter s(c);
  s.manifest = m;
  if (cc) s.set_classifier(*cc, ObjectClassifier(*cc));
  model::NamedTensors state;
  model::append_state(state, "net.", *s.net);
  if (cc) model::append_state(state, "classifier.", *s.classifier);
  model::read_weights(dir, m, state);
  s.net->eval();
  if (cc) s.classifier->eval();
  return s;
}

void Segmenter::set_classifier(const ClassifierConfig& c, ObjectClassifier n) {
  classifier_config = c;
  classifier = std::move(n);
}

namespace {

constexpr std::int64_t kRegionBatch = 8;

// The answer being built, pixel by pixel: P(background) and P(furniture)
// here, P(object) and P(category | object) in the Segmentation. Kept
// apart rather than as 32 label planes, so that the network's two heads
// fill them directly and the labels are read off once, at the end.
struct StuffPlanes {
  std::vector<float> background, furniture;
};

// The kNumCategories planes of px pixels at v, each pixel divided by the
// planes' sum there, into `out`; the sums into `sum` (P(object), when the
// planes are the labels' probabilities).
void divide_by_their_sum(const float* v, std::size_t px, std::vector<float>& sum, std::vector<float>& out) {
  sum.assign(v, v + px);
  for (int k = 1; k < kNumCategories; ++k) {
    const float* plane = v + static_cast<std::size_t>(k) * px;
    for (std::size_t p = 0; p < px; ++p) sum[p] += plane[p];
  }
  out.resize(px * kNumCategories);
  for (int k = 0; k < kNumCategories; ++k) {
    const float* plane = v + static_cast<std::size_t>(k) * px;
    float* o = out.data() + static_cast<std::size_t>(k) * px;
    for (std::size_t p = 0; p < px; ++p) o[p] = plane[p] / std::max(sum[p], 1e-12f);
  }
}

// The split heads' answer from their logits (classes x h x w planes): the
// stuff head's softmax gives the first three, the category head's softmax
// P(category | object). The exponentials by LibTorch (vectorised), the
// sums and divisions plane by plane here: LibTorch's softmax over the
// channels of planes strides across them (0.45 ms; the exponentials alone
// 0.18 ms), and on channels-last logits over a slice of the channels 0.65 ms.
StuffPlanes from_split_logits(const torch::Tensor& logits, Segmentation& s) {
  const auto px = static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height);
  const auto stuff = torch::softmax(logits.narrow(0, 0, kStuffClasses), 0).contiguous();
  const float* st = stuff.data_ptr<float>();
  StuffPlanes planes{{st, st + px}, {st + px, st + 2 * px}};
  s.object_prob.assign(st + 2 * px, st + 3 * px);
  const auto category_logits = logits.narrow(0, kStuffClasses, kNumCategories);
  const auto e = (category_logits - category_logits.amax(0, true)).exp_().contiguous();
  std::vector<float> sum;
  divide_by_their_sum(e.data_ptr<float>(), px, sum, s.category_prob);  // sum >= 1: the largest term is exp(0)
  return planes;
}

// The joint head's answer from its probabilities over the 32 labels.
StuffPlanes from_label_probabilities(const torch::Tensor& probs, Segmentation& s) {
  const auto px = static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height);
  const auto t = probs.contiguous();
  const float* q = t.data_ptr<float>();
  StuffPlanes planes{{q, q + px}, {q + px, q + 2 * px}};
  divide_by_their_sum(q + static_cast<std::size_t>(kLabelFirstCategory) * px, px, s.object_prob, s.category_prob);
  return planes;
}

// Sets pixel i to a region's answer: P(object) = m * P(object | region),
// P(category | object) the region's, the rest split between background and
// furniture as the pixel network split them (m: the mask's probability
// that the pixel is the region's object, 1 without a mask).
void set_pixel(StuffPlanes& planes, Segmentation& s, std::size_t px, std::size_t i, const float* region, float m) {
  float object = 0;
  for (int k = 0; k < kNumCategories; ++k) object += region[k];
  const float none = 1 - m * object;
  const float bg = planes.background[i], furniture = planes.furniture[i], rest = bg + furniture;
  planes.background[i] = rest > 0 ? none * bg / rest : none;
  planes.furniture[i] = rest > 0 ? none * furniture / rest : 0;
  s.object_prob[i] = m * object;
  for (int k = 0; k < kNumCategories; ++k)
    s.category_prob[static_cast<std::size_t>(k) * px + i] = object > 0 ? region[k] / object : 1.0f / kNumCategories;
}

// Replaces the pixel network's answer on each object region by the object
// classifier's. With a mask head, every pixel of the window of a region
// called an object takes the answer of the window whose object it most
// probably is; the other regions' own pixels take their answer.
void classify_regions(ObjectClassifier& net, const ClassifierConfig& c, const FrameView& f, int scale, bool use_mask, StuffPlanes& planes,
                      Segmentation& s) {
  const int w = s.width, h = s.height;
  const auto px = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  const auto regions = object_regions(s.object_prob, w, h, scale, f.depth, f.width);
  if (regions.empty()) return;
  std::vector<int> id(px, -1);
  for (std::size_t r = 0; r < regions.size(); ++r)
    for (auto p : regions[r].pixels) id[p] = static_cast<int>(r);
  // The network sees batches of one size only, the regions padded with
  // zeros to a whole number of kRegionBatch: each batch size it met kept
  // LibTorch's kernels and buffers for that shape, and a process that met
  // every count from 1 to 40 grew by 50 MB in 300 episodes (the soak).
  const auto n = static_cast<std::int64_t>(regions.size());
  const auto padded = (n + kRegionBatch - 1) / kRegionBatch * kRegionBatch;
  auto crops = torch::zeros({padded, kRegionChannels, c.crop, c.crop});
  auto scalars = torch::zeros({padded, kRegionScalars});
  std::vector<RegionWindow> windows;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    windows.emplace_back(regions[r], c);
    region_input(f, regions[r], windows.back(), static_cast<int>(r), id, w, scale, crops[static_cast<std::int64_t>(r)].data_ptr<float>(),
                 scalars[static_cast<std::int64_t>(r)].data_ptr<float>());
  }
  crops = crops.contiguous(torch::MemoryFormat::ChannelsLast);  // as the pixel network's input (segment)
  const bool masked = use_mask && net->has_mask();
  // answers: each region's class probabilities; masks: crop x crop probabilities, of the regions masked.
  std::vector<torch::Tensor> answers, masks(regions.size());
  const auto probabilities = [&](const torch::Tensor& logits) { return torch::softmax(logits / c.temperature, 1); };
  for (std::int64_t b = 0; b < padded; b += kRegionBatch) {
    if (!masked) {
      answers.push_back(probabilities(net->forward(crops.narrow(0, b, kRegionBatch), scalars.narrow(0, b, kRegionBatch))));
      continue;
    }
    const auto features = net->features_of(crops.narrow(0, b, kRegionBatch));
    answers.push_back(probabilities(net->logits(features, scalars.narrow(0, b, kRegionBatch))));
    // Masks only for the regions called objects: below 0.5, P(object) * m
    // would stay below it too, and most regions are false alarms.
    const auto p_object = 1 - answers.back().select(1, kNoObject);
    const auto real = torch::arange(kRegionBatch, torch::kInt64).lt(n - b);
    const auto rows = p_object.ge(0.5f).logical_and(real).nonzero().squeeze(1);
    if (rows.numel() == 0) continue;
    const auto m = torch::sigmoid(net->mask_logits(features, rows));
    for (std::int64_t k = 0; k < rows.numel(); ++k) masks[static_cast<std::size_t>(b + rows[k].item<std::int64_t>())] = m[k].contiguous();
  }
  const auto p = torch::cat(answers, 0).contiguous();
  const float* q = p.data_ptr<float>();
  // Each pixel of a masked window: the window that makes it most probably an object.
  std::vector<float> best(px, -1), best_mask(px, 0);
  std::vector<int> owner(px, -1);
  for (std::size_t r = 0; r < regions.size(); ++r) {
    if (!masks[r].defined()) continue;
    const float* mq = masks[r].data_ptr<float>();
    const auto& win = windows[r];
    const float p_object = 1 - q[r * kRegionClasses + kNoObject];
    const int x0 = std::max(0, static_cast<int>(std::floor((win.cx - 0.5f * win.side) / static_cast<float>(scale))));
    const int y0 = std::max(0, static_cast<int>(std::floor((win.cy - 0.5f * win.side) / static_cast<float>(scale))));
    const int x1 = std::min(w - 1, static_cast<int>(std::ceil((win.cx + 0.5f * win.side) / static_cast<float>(scale))));
    const int y1 = std::min(h - 1, static_cast<int>(std::ceil((win.cy + 0.5f * win.side) / static_cast<float>(scale))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        // The plane pixel's centre in frame pixels.
        const int u = win.crop_u(x * scale + scale / 2), v = win.crop_v(y * scale + scale / 2);
        if (u < 0 || v < 0 || u >= c.crop || v >= c.crop) continue;
        const float mk = mq[v * c.crop + u];
        const auto i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
        if (p_object * mk > best[i]) best[i] = p_object * mk, best_mask[i] = mk, owner[i] = static_cast<int>(r);
      }
  }
  // The regions not masked keep their own pixels at their answer, unless a masked window took them.
  for (std::size_t r = 0; r < regions.size(); ++r)
    if (!masks[r].defined())
      for (auto i : regions[r].pixels)
        if (owner[i] < 0) set_pixel(planes, s, px, i, q + r * kRegionClasses, 1.0f);
  for (std::size_t i = 0; i < px; ++i)
    if (owner[i] >= 0) set_pixel(planes, s, px, i, q + static_cast<std::size_t>(owner[i]) * kRegionClasses, best_mask[i]);
}

// Each pixel's most probable label of the 32 and its probability:
// background, furniture, or the likeliest category at P(object) times its
// P(category | object); on a tie the earlier label, as before. Plane by
// plane, so that the loops run over contiguous pixels and vectorise.
void label_pixels(const StuffPlanes& planes, Segmentation& s) {
  const auto px = static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height);
  std::vector<float> best(s.category_prob.begin(), s.category_prob.begin() + static_cast<std::ptrdiff_t>(px));
  std::vector<std::int32_t> which(px, 0);
  for (std::int32_t k = 1; k < kNumCategories; ++k) {
    const float* v = s.category_prob.data() + static_cast<std::size_t>(k) * px;
    for (std::size_t p = 0; p < px; ++p) {
      const bool more = v[p] > best[p];
      best[p] = more ? v[p] : best[p];
      which[p] = more ? k : which[p];
    }
  }
  s.labels.resize(px);
  s.confidence.resize(px);
  for (std::size_t p = 0; p < px; ++p) {
    const float bg = planes.background[p], furniture = planes.furniture[p], object = s.object_prob[p] * best[p];
    float top = bg;
    std::uint8_t label = kLabelBackground;
    if (furniture > top) top = furniture, label = kLabelFurniture;
    if (object > top) top = object, label = static_cast<std::uint8_t>(kLabelFirstCategory + which[p]);
    s.labels[p] = label;
    s.confidence[p] = top;
  }
}

}  // namespace

torch::Tensor Segmenter::logits(const std::uint8_t* rgb, const float* depth, int width, int height, int scale) {
  torch::NoGradGuard no_grad;
  net->eval();
  // The network halves the image three times: a side that is not a multiple
  // of 8 (the benchmark's 300) lays its coarse cells off the skips' grid,
  // and the stuff IoU fell from 0.97 / 0.85 (background / furniture) to 0.86
  // / 0.59 at 300 px while 280 and 304 kept them (docs/vision.md). The
  // image is padded to a multiple of 8 by repeating its last row and
  // column, and the output cropped back.
  const int padded_h = (height + 7) / 8 * 8, padded_w = (width + 7) / 8 * 8;
  auto input = seg_input(rgb, depth, 1, height, width, config);
  if (padded_h != height || padded_w != width)
    input = torch::nn::functional::pad(input, torch::nn::functional::PadFuncOptions({0, padded_w - width, 0, padded_h - height})
                                                  .mode(torch::kReplicate));
  // Channels-last input: oneDNN's convolutions take 0.6 of the time they
  // take on planes (2.0 against 3.5 ms, docs/performance.md). The logits
  // come out channels-last too, and are made planes again (0.2 ms).
  input = input.contiguous(torch::MemoryFormat::ChannelsLast);
  const auto out = net->forward(input, scale == 1)[0];  // classes x h x w
  return out.narrow(1, 0, (height + scale - 1) / scale).narrow(2, 0, (width + scale - 1) / scale).contiguous();
}

Segmentation Segmenter::segment(const std::uint8_t* rgb, const float* depth, int width, int height, int scale, float fx) {
  if (scale != 1 && scale != 2) throw std::invalid_argument("segment: scale must be 1 or 2, not " + std::to_string(scale));
  torch::NoGradGuard no_grad;
  const auto logits = this->logits(rgb, depth, width, height, scale);
  Segmentation s;
  s.width = static_cast<int>(logits.size(2));
  s.height = static_cast<int>(logits.size(1));
  s.scale = scale;
  auto planes = net->split_heads ? from_split_logits(logits, s) : from_label_probabilities(net->probabilities(logits.unsqueeze(0))[0], s);
  if (has_classifier() && use_classifier) {
    classifier->eval();
    const FrameView f{rgb, depth, width, height, fx > 0 ? fx : 0.5f * static_cast<float>(width)};
    classify_regions(classifier, classifier_config, f, scale, use_mask, planes, s);
  }
  label_pixels(planes, s);
  return s;
}

}  // namespace daf::vision
