#include "daf/model/inference.hpp"

#include <algorithm>

namespace daf::model {

InputBatch gather_inputs(const SoundDataset& d, const std::vector<std::size_t>& idx) {
  const auto n = static_cast<long>(idx.size());
  const long ss = d.spec.spec_size(), xs = d.spec.xcorr_size(), ps = d.spec.spectra_size();
  InputBatch b{torch::empty({n, 2, d.spec.bands, d.spec.frames}), torch::empty({n, xs}), torch::empty({n, ps})};
  float* sp = b.spec.data_ptr<float>();
  float* xp = b.xcorr.data_ptr<float>();
  float* pp = b.psd.data_ptr<float>();
  for (long k = 0; k < n; ++k) {
    const std::size_t i = idx[static_cast<std::size_t>(k)];
    std::copy_n(d.spec_of(i), ss, sp + k * ss);
    std::copy_n(d.xcorr_of(i), xs, xp + k * xs);
    std::copy_n(d.psd_of(i), ps, pp + k * ps);
  }
  return b;
}

InputBatch to_batch(const SoundInput& in, const InputSpec& s) {
  auto copy = [](const std::vector<float>& v) { return torch::tensor(v); };
  return {copy(in.spec).view({1, 2, s.bands, s.frames}), copy(in.xcorr).view({1, -1}), copy(in.psd).view({1, s.spectra_size()})};
}

std::vector<Inference> infer(DafModel& model, const InputBatch& b) {
  torch::NoGradGuard no_grad;
  model.eval();
  const auto out = model.encode(b.spec, b.xcorr, b.psd);
  const auto pos = out.position.contiguous(), cat = out.category.contiguous(), mat = out.material.contiguous();
  const auto mu = out.mu.contiguous(), lv = out.logvar.contiguous();
  const long n = pos.size(0), l = mu.size(1);
  std::vector<Inference> res(static_cast<std::size_t>(n));
  for (long k = 0; k < n; ++k) {
    auto& r = res[static_cast<std::size_t>(k)];
    std::copy_n(pos.data_ptr<float>() + 2 * k, 2, r.estimate.ego.begin());
    std::copy_n(cat.data_ptr<float>() + kNumCategories * k, kNumCategories, r.estimate.category.begin());
    std::copy_n(mat.data_ptr<float>() + kNumMaterials * k, kNumMaterials, r.estimate.material.begin());
    r.mu.assign(mu.data_ptr<float>() + l * k, mu.data_ptr<float>() + l * (k + 1));
    r.logvar.assign(lv.data_ptr<float>() + l * k, lv.data_ptr<float>() + l * (k + 1));
    if (out.mixture.defined()) {
      const auto mix = out.mixture[k].contiguous();
      r.mixture.assign(mix.data_ptr<float>(), mix.data_ptr<float>() + mix.numel());
    }
  }
  return res;
}

Inference infer(DafModel& model, const SoundInput& input) {
  return infer(model, to_batch(input, model.config.input)).front();
}

std::vector<Inference> infer(DafModel& model, const SoundDataset& d, const std::vector<std::size_t>& idx,
                             std::size_t batch_size) {
  std::vector<Inference> all;
  for (std::size_t s = 0; s < idx.size(); s += batch_size) {
    const std::vector<std::size_t> part(idx.begin() + static_cast<long>(s),
                                        idx.begin() + static_cast<long>(std::min(idx.size(), s + batch_size)));
    auto r = infer(model, gather_inputs(d, part));
    all.insert(all.end(), r.begin(), r.end());
  }
  return all;
}

}  // namespace daf::model
