#include "daf/vision/object_classifier.hpp"

#include <algorithm>
#include <cmath>

#include "daf/model/model_file.hpp"

namespace daf::vision {

nlohmann::json to_json(const ClassifierConfig& c) {
  return {{"crop", c.crop}, {"channels", c.channels}, {"hidden", c.hidden}, {"margin", c.margin}, {"temperature", c.temperature},
          {"mask_channels", c.mask_channels}};
}

ClassifierConfig classifier_config_from_json(const nlohmann::json& j) {
  ClassifierConfig c;
  c.crop = j.value("crop", c.crop);
  c.channels = j.value("channels", c.channels);
  c.hidden = j.value("hidden", c.hidden);
  c.margin = j.value("margin", c.margin);
  c.temperature = j.value("temperature", c.temperature);
  c.mask_channels = j.value("mask_channels", 0);  // absent in the models made before the mask head
  if (c.channels.size() != 3 || c.crop < 8 || c.crop % 4 != 0 || c.hidden < 1 || !(c.temperature > 0) || c.mask_channels < 0 ||
      c.mask_channels % 2 != 0)
    throw model::ModelError(
        "object classifier: 3 channel widths, a crop that is a multiple of 4, a positive temperature, an even mask_channels >= 0");
  return c;
}

std::vector<ObjectRegion> object_regions(const std::vector<float>& object_prob, int w, int h, int scale, const float* depth,
                                         int frame_width, float threshold) {
  std::vector<ObjectRegion> regions;
  std::vector<char> seen(object_prob.size(), 0);
  std::vector<std::size_t> stack;
  std::vector<float> depths;
  for (std::size_t start = 0; start < object_prob.size(); ++start) {
    if (seen[start] || object_prob[start] < threshold) continue;
    ObjectRegion r;
    r.x0 = r.y0 = 1 << 30;
    r.x1 = r.y1 = -1;
    seen[start] = 1;
    stack.assign(1, start);
    depths.clear();
    while (!stack.empty()) {
      const std::size_t p = stack.back();
      stack.pop_back();
      r.pixels.push_back(p);
      const int x = static_cast<int>(p % static_cast<std::size_t>(w)), y = static_cast<int>(p / static_cast<std::size_t>(w));
      r.x0 = std::min(r.x0, x), r.x1 = std::max(r.x1, x), r.y0 = std::min(r.y0, y), r.y1 = std::max(r.y1, y);
      const float d = depth[static_cast<std::size_t>(y * scale) * static_cast<std::size_t>(frame_width) + static_cast<std::size_t>(x * scale)];
      if (d > 0 && std::isfinite(d)) depths.push_back(d);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const auto q = static_cast<std::size_t>(ny * w + nx);
          if (seen[q] || object_prob[q] < threshold) continue;
          seen[q] = 1;
          stack.push_back(q);
        }
    }
    if (depths.empty()) continue;
    std::nth_element(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2), depths.end());
    r.depth = depths[depths.size() / 2];
    r.x0 *= scale, r.y0 *= scale;
    r.x1 = (r.x1 + 1) * scale - 1, r.y1 = (r.y1 + 1) * scale - 1;
    regions.push_back(std::move(r));
  }
  return regions;
}

RegionWindow::RegionWindow(const ObjectRegion& r, const ClassifierConfig& c, std::mt19937_64* jitter) : n(c.crop) {
  const float bw = static_cast<float>(r.x1 - r.x0 + 1), bh = static_cast<float>(r.y1 - r.y0 + 1);
  side = std::max(8.0f, std::max(bw, bh) * (1 + 2 * c.margin));
  cx = 0.5f * static_cast<float>(r.x0 + r.x1 + 1), cy = 0.5f * static_cast<float>(r.y0 + r.y1 + 1);
  if (jitter) {
    std::uniform_real_distribution<float> u(-1, 1);
    side *= std::exp(0.2f * u(*jitter));
    cx += 0.1f * side * u(*jitter);
    cy += 0.1f * side * u(*jitter);
  }
}

int RegionWindow::sample(float centre, int k) const {
  return static_cast<int>(std::floor(centre + (static_cast<float>(k) + 0.5f) / static_cast<float>(n) * side - 0.5f * side));
}

int RegionWindow::crop_of(float centre, int x) const {
  return static_cast<int>(std::floor((static_cast<float>(x) + 0.5f - centre + 0.5f * side) / side * static_cast<float>(n)));
}

void region_mask_target(const RegionWindow& w, const std::uint8_t* labels, int fw, int fh, int label, std::uint8_t* target) {
  for (int v = 0; v < w.n; ++v)
    for (int u = 0; u < w.n; ++u) {
      const int sx = w.frame_x(u), sy = w.frame_y(v);
      const bool inside = sx >= 0 && sy >= 0 && sx < fw && sy < fh;
      target[v * w.n + u] = inside && labels[static_cast<std::size_t>(sy) * static_cast<std::size_t>(fw) + static_cast<std::size_t>(sx)] == label;
    }
}

void region_input(const FrameView& f, const ObjectRegion& r, const RegionWindow& w, int id, const std::vector<int>& region_id,
                  int plane_width, int scale, float* crop, float* scalars) {
  const float bw = static_cast<float>(r.x1 - r.x0 + 1), bh = static_cast<float>(r.y1 - r.y0 + 1);
  const int n = w.n;
  const auto plane = static_cast<std::size_t>(n * n);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      const int sx = w.frame_x(u), sy = w.frame_y(v);
      const auto o = static_cast<std::size_t>(v * n + u);
      if (sx < 0 || sy < 0 || sx >= f.width || sy >= f.height) {
        for (int k = 0; k < kRegionChannels; ++k) crop[static_cast<std::size_t>(k) * plane + o] = 0;
        continue;
      }
      const auto s = static_cast<std::size_t>(sy) * static_cast<std::size_t>(f.width) + static_cast<std::size_t>(sx);
      for (int k = 0; k < 3; ++k) crop[static_cast<std::size_t>(k) * plane + o] = f.rgb[s * 3 + static_cast<std::size_t>(k)] / 255.0f - 0.5f;
      const float d = f.depth[s];
      // Depth about the region's, in 0.25 m units: the object's relief and its step to the floor.
      crop[3 * plane + o] = d > 0 && std::isfinite(d) ? std::clamp((d - r.depth) / 0.25f, -2.0f, 2.0f) : 0.0f;
      const auto q = static_cast<std::size_t>(sy / scale) * static_cast<std::size_t>(plane_width) + static_cast<std::size_t>(sx / scale);
      crop[4 * plane + o] = region_id[q] == id ? 1.0f : 0.0f;
    }
  // Sizes in metres from the pixel footprint at the region's depth.
  const float metre_per_px = r.depth / f.fx;
  const float area_px = static_cast<float>(r.pixels.size() * static_cast<std::size_t>(scale * scale));
  scalars[0] = std::log(bw * metre_per_px / 0.1f);
  scalars[1] = std::log(bh * metre_per_px / 0.1f);
  scalars[2] = 0.5f * std::log(area_px * metre_per_px * metre_per_px / 0.01f);
  scalars[3] = r.depth / 5.0f - 0.5f;
  scalars[4] = std::log(area_px) / 5.0f;
}

namespace {
void add_block(torch::nn::Sequential& s, int in, int out, bool pool) {
  s->push_back(torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 3).padding(1).bias(false)));
  s->push_back(torch::nn::BatchNorm2d(out));
  s->push_back(torch::nn::ReLU(torch::nn::ReLUOptions().inplace(true)));
  if (pool) s->push_back(torch::nn::MaxPool2d(torch::nn::MaxPool2dOptions(2)));
}

torch::nn::Sequential block(int in, int out) {
  torch::nn::Sequential s;
  add_block(s, in, out, false);
  return s;
}

torch::Tensor up2x(const torch::Tensor& x) {
  return torch::nn::functional::interpolate(
      x, torch::nn::functional::InterpolateFuncOptions().scale_factor(std::vector<double>{2, 2}).mode(torch::kNearest));
}

// Where in `features` the skips of the mask head are read: after the first
// and the second block's ReLU (crop and 1/2), and after the third's (1/4).
constexpr std::size_t kSkipCrop = 2, kSkipHalf = 6, kLastConv = 10;
}  // namespace

ObjectClassifierImpl::ObjectClassifierImpl(const ClassifierConfig& c) {
  torch::nn::Sequential f;
  add_block(f, kRegionChannels, c.channels[0], true);
  add_block(f, c.channels[0], c.channels[1], true);
  add_block(f, c.channels[1], c.channels[2], false);
  f->push_back(torch::nn::AdaptiveAvgPool2d(torch::nn::AdaptiveAvgPool2dOptions(1)));
  f->push_back(torch::nn::Flatten());
  features = register_module("features", f);
  head = register_module("head", torch::nn::Sequential(torch::nn::Linear(c.channels[2] + kRegionScalars, c.hidden),
                                                       torch::nn::ReLU(torch::nn::ReLUOptions().inplace(true)),
                                                       torch::nn::Linear(c.hidden, kRegionClasses)));
  if (c.mask_channels == 0) return;
  // A small decoder as in U-Net: up from 1/4 to 1/2 with the second block's
  // features, then to the crop with the first's.
  const int m = c.mask_channels;
  mask_up1 = register_module("mask_up1", block(c.channels[2] + c.channels[1], m));
  mask_up2 = register_module("mask_up2", block(m + c.channels[0], m / 2));
  mask_out = register_module("mask_out", torch::nn::Conv2d(torch::nn::Conv2dOptions(m / 2, 1, 1)));
}

torch::Tensor ObjectClassifierImpl::forward(const torch::Tensor& crops, const torch::Tensor& scalars) {
  return head->forward(torch::cat({features->forward(crops), scalars}, 1));
}

ObjectClassifierImpl::Features ObjectClassifierImpl::features_of(const torch::Tensor& crops) {
  Features f;
  torch::Tensor x = crops;
  std::size_t i = 0;
  for (auto& layer : *features) {
    x = layer.forward(x);
    if (i == kSkipCrop) f.at_crop = x;
    if (i == kSkipHalf) f.at_half = x;
    if (i == kLastConv) f.at_quarter = x;
    ++i;
  }
  f.pooled = x;
  return f;
}

torch::Tensor ObjectClassifierImpl::logits(const Features& f, const torch::Tensor& scalars) {
  return head->forward(torch::cat({f.pooled, scalars}, 1));
}

torch::Tensor ObjectClassifierImpl::mask_logits(const Features& f, const torch::Tensor& rows) {
  auto h = mask_up1->forward(torch::cat({up2x(f.at_quarter.index_select(0, rows)), f.at_half.index_select(0, rows)}, 1));
  h = mask_up2->forward(torch::cat({up2x(h), f.at_crop.index_select(0, rows)}, 1));
  return mask_out->forward(h).squeeze(1);
}

std::pair<torch::Tensor, torch::Tensor> ObjectClassifierImpl::forward_with_mask(const torch::Tensor& crops, const torch::Tensor& scalars,
                                                                                const torch::Tensor& mask_rows) {
  if (!has_mask() || !mask_rows.defined()) return {forward(crops, scalars), torch::Tensor()};
  const auto f = features_of(crops);
  return {logits(f, scalars), mask_logits(f, mask_rows)};
}

}  // namespace daf::vision
