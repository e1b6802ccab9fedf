#include "daf/vision/segmenter.hpp"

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
          {"depth_scale", c.depth_scale}};
}

SegConfig seg_config_from_json(const nlohmann::json& j) {
  SegConfig c;
  c.channels = j.value("channels", c.channels);
  c.decoder_channels = j.value("decoder_channels", c.decoder_channels);
  c.use_depth = j.value("use_depth", c.use_depth);
  c.depth_scale = j.value("depth_scale", c.depth_scale);
  if (c.channels.size() != 3 || c.decoder_channels < 1) throw model::ModelError("segmenter: channels needs 3 widths");
  return c;
}

SegNetImpl::SegNetImpl(const SegConfig& c) {
  const int c0 = c.channels[0], c1 = c.channels[1], c2 = c.channels[2], d = c.decoder_channels;
  stem = register_module("stem", conv_bn(c.use_depth ? 4 : 3, c0, 2));
  down1 = register_module("down1", conv_bn(c0, c1, 2));
  down2 = register_module("down2", conv_bn(c1, c2, 2));
  context = register_module("context", conv_bn(c2, c2, 1, 2));
  up1 = register_module("up1", conv_bn(c2 + c1, d, 1));
  up2 = register_module("up2", torch::nn::Sequential(torch::nn::Conv2d(torch::nn::Conv2dOptions(d + c0, c0, 1).bias(false)),
                                                       torch::nn::BatchNorm2d(c0), torch::nn::ReLU(torch::nn::ReLUOptions().inplace(true))));
  classifier = register_module("classifier", torch::nn::Conv2d(torch::nn::Conv2dOptions(c0, kSegClasses, 1)));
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
  model::write_model_files(dir, state, m);
}

Segmenter Segmenter::load(const std::string& dir) {
  const auto m = model::read_manifest(dir);
  SegConfig c;
  try {
    if (m.value("kind", std::string()) != "segmenter")
      throw model::ModelError("kind is '" + m.value("kind", std::string()) + "', not 'segmenter'");
    c = seg_config_from_json(m.at("model"));
  } catch (const std::exception& e) {
    throw model::ModelError(dir + "/manifest.json: " + e.what());
  }
  Segmenter s(c);
  s.manifest = m;
  model::NamedTensors state;
  model::append_state(state, "net.", *s.net);
  model::read_weights(dir, m, state);
  s.net->eval();
  return s;
}

Segmentation Segmenter::segment(const std::uint8_t* rgb, const float* depth, int width, int height, int scale) {
  if (scale != 1 && scale != 2) throw std::invalid_argument("segment: scale must be 1 or 2, not " + std::to_string(scale));
  torch::NoGradGuard no_grad;
  net->eval();
  const auto probs = torch::softmax(net->forward(seg_input(rgb, depth, 1, height, width, config), scale == 1), 1)[0];  // classes x h x w
  const auto [conf, label] = probs.max(0);
  const auto objects = probs.narrow(0, kLabelFirstCategory, kCategories);
  const auto object = objects.sum(0);
  const auto category = (objects / object.clamp_min(1e-12f)).contiguous();
  const auto copy = [](const torch::Tensor& t, auto& out) {
    const auto c = t.contiguous();
    using T = typename std::decay_t<decltype(out)>::value_type;
    out.assign(c.template data_ptr<T>(), c.template data_ptr<T>() + c.numel());
  };
  Segmentation s;
  s.width = static_cast<int>(probs.size(2));
  s.height = static_cast<int>(probs.size(1));
  s.scale = scale;
  copy(label.to(torch::kUInt8), s.labels);
  copy(conf, s.confidence);
  copy(object, s.object_prob);
  copy(category, s.category_prob);
  return s;
}

}  // namespace daf::vision
