// daf.features: the DAF's sound features (components/audio), equal to
// scipy.signal.stft(x, fs, nperseg=512, noverlap=384) magnitudes and
// scipy.signal.welch(x, fs) (spectral.hpp).
#include <pybind11/pybind11.h>

#include "arrays.hpp"
#include "daf/audio/features.hpp"
#include "daf/audio/spectral.hpp"

namespace daf::python {
namespace {

// One channel (1-D) or channels first (2-D: channels x samples).
py::array_t<float, py::array::c_style> signal_array(const py::array& x) {
  auto a = checked_array<float>(x, "the signal");
  if (a.ndim() != 1 && a.ndim() != 2)
    throw py::value_error("the signal must be 1-D (samples) or 2-D (channels x samples), got " + std::to_string(a.ndim()) + "-D");
  return a;
}

std::vector<py::ssize_t> leading(const py::array& a) {
  return a.ndim() == 2 ? std::vector<py::ssize_t>{a.shape(0)} : std::vector<py::ssize_t>{};
}

py::array stft(const py::array& x) {
  const auto a = signal_array(x);
  const auto channels = static_cast<std::size_t>(a.ndim() == 2 ? a.shape(0) : 1);
  const auto n = static_cast<std::size_t>(a.shape(a.ndim() - 1));
  if (n == 0) throw py::value_error("the signal is empty");
  const auto frames = audio::stft_frames(n);
  std::vector<float> out(channels * 257 * frames);
  {
    py::gil_scoped_release unlocked;
    for (std::size_t c = 0; c < channels; ++c) audio::stft_magnitude_into(a.data() + c * n, n, 1, out.data() + c * 257 * frames);
  }
  auto shape = leading(a);
  shape.insert(shape.end(), {257, static_cast<py::ssize_t>(frames)});
  return owning_array(std::move(out), shape);
}

py::array welch(const py::array& x, double fs) {
  const auto a = signal_array(x);
  if (!(fs > 0)) throw py::value_error("fs must be positive, got " + std::to_string(fs));
  const auto channels = static_cast<std::size_t>(a.ndim() == 2 ? a.shape(0) : 1);
  const auto n = static_cast<std::size_t>(a.shape(a.ndim() - 1));
  if (n < 256) throw py::value_error("welch needs at least 256 samples (one segment), got " + std::to_string(n));
  std::vector<float> out(channels * 129);
  {
    py::gil_scoped_release unlocked;
    for (std::size_t c = 0; c < channels; ++c) audio::welch_psd_into(a.data() + c * n, n, 1, fs, out.data() + c * 129);
  }
  auto shape = leading(a);
  shape.push_back(129);
  return owning_array(std::move(out), shape);
}

// The DAF's input features of a binaural clip, as the model computes them.
py::dict clip_features(const py::array& clip, int sample_rate) {
  const auto audio = clip_from_array(clip, sample_rate);
  audio::Features f;
  {
    py::gil_scoped_release unlocked;
    f = audio::compute_features(audio);
  }
  auto as_array = [](io::NpyArray& n) {
    return owning_array(std::move(n.data), std::vector<py::ssize_t>(n.shape.begin(), n.shape.end()));
  };
  py::dict d;
  d["stft"] = as_array(f.stft);
  d["psd"] = as_array(f.psd);
  return d;
}

}  // namespace
}  // namespace daf::python

PYBIND11_MODULE(_features, m) {
  using namespace daf::python;
  m.doc() = "The DAF's sound features, equal to scipy's (docs/python.md).";
  errors_as_value_error<>();
  m.def("stft", &stft, py::arg("x"),
        "|scipy.signal.stft(x, 44100, nperseg=512, noverlap=384)|: float32, 1-D (samples) or 2-D "
        "(channels x samples) -> (..., 257, frames) float32.");
  m.def("welch", &welch, py::arg("x"), py::arg("fs") = 44100.0,
        "scipy.signal.welch(x, fs) (Hann 256, overlap 128, density): float32 1-D or 2-D -> (..., 129) float32.");
  m.def("simd_path", [] { return std::string(daf::audio::simd_path_in_use()); },
        "Which compiled loops compute the features: 'avx512' or 'avx2' (the CPU has it) or 'portable'.");
  m.def(
      "use_simd_path",
      [](const std::string& path) {
        using daf::audio::SimdPath;
        if (path != "best" && path != "avx2" && path != "portable")
          throw py::value_error("use_simd_path: expected 'best', 'avx2' or 'portable', got '" + path + "'");
        daf::audio::use_simd_path(path == "best" ? SimdPath::best : path == "avx2" ? SimdPath::avx2 : SimdPath::portable);
      },
      py::arg("path"),
      "'best' (the default: AVX-512 or AVX2 where the CPU has it), 'avx2' (if the CPU has it; else the portable ones) or "
      "'portable'; the results are the same bits.");
  m.def("clip_features", &clip_features, py::arg("clip"), py::arg("sample_rate") = 44100,
        "A binaural clip (frames x 2, float32) -> {'stft': 2 x 257 x frames, 'psd': 2 x 129}, as `dafctl features` writes them.");
}
