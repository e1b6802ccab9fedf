#include "arrays.hpp"

namespace daf::python {

audio::Audio clip_from_array(const py::array& samples, int sample_rate) {
  const auto a = checked_array<float>(samples, "the clip");
  if (a.ndim() != 2 || a.shape(1) != 2) {
    std::string shape;
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    throw py::value_error("the clip must have shape (frames, 2), left then right, got (" + shape + ")");
  }
  if (sample_rate <= 0) throw py::value_error("sample_rate must be positive, got " + std::to_string(sample_rate));
  audio::Audio clip;
  clip.sample_rate = sample_rate;
  clip.channels = 2;
  clip.samples.assign(a.data(), a.data() + a.size());
  return clip;
}

}  // namespace daf::python
