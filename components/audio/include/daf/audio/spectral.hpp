#pragma once
// The DAF's sound features, equal to scipy's (the scipy.signal.welch and stft reference pages):
//   stft_magnitude: |scipy.signal.stft(x, fs, nperseg=512, noverlap=384)|:
//     periodic Hann, nperseg/2 zeros at both ends, zero padding to whole hops,
//     rfft(w * frame) / sum(w); 257 bins x frames.
//   welch_psd: scipy.signal.welch(x, fs) defaults: periodic Hann 256, overlap
//     128, constant detrend per segment, density scaling |X|^2 / (fs sum w^2),
//     every bin but DC and Nyquist doubled, mean over segments; 129 bins.
// One channel at a time, in double precision, several frames at a time with
// one frame in each SIMD lane (src/lane_fft.hpp): compiled for AVX-512, AVX2
// and any CPU, the best the CPU has chosen at run time, all giving the same
// bits.
#include <cstddef>
#include <vector>

namespace daf::audio {

// Which compiled loops run: the best the CPU has (the default), AVX2 (where
// the CPU has it) or the portable ones (for tests and benchmarks of those
// paths); process-wide.
enum class SimdPath { best, avx2, portable };
void use_simd_path(SimdPath path);
const char* simd_path_in_use();  // "avx512", "avx2" or "portable"

// Both write into caller-owned memory and read every `stride`-th sample (an
// interleaved channel), so repeated calls allocate nothing. nperseg must be
// a power of two, at least 8 (std::invalid_argument naming it otherwise).
std::size_t stft_frames(std::size_t n, std::size_t nperseg = 512, std::size_t hop = 128);
void stft_magnitude_into(const float* x, std::size_t n, std::size_t stride, float* out /* bins x frames */,
                         std::size_t nperseg = 512, std::size_t hop = 128);
void welch_psd_into(const float* x, std::size_t n, std::size_t stride, double fs, float* out /* bins */,
                    std::size_t nperseg = 256, std::size_t hop = 128);

}  // namespace daf::audio
