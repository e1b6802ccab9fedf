#pragma once
// FFT convolution (FFTW), the one lock every FFTW planner call takes, and
// each thread's kept transforms.
#include <fftw3.h>

#include <cstddef>
#include <mutex>
#include <vector>

namespace daf::sim {

// The process's one FFTW planner lock (FFTW's planner is not thread-safe):
// plan creation and destruction hold it, execution does not need it.
std::mutex& fftw_planner_mutex();

// One thread's real transforms of one length, planned once (FFTW_ESTIMATE)
// on arrays it keeps: forward takes `time` to `spectrum`, inverse takes
// `accumulator` to `time` (unscaled), `kept` holds a spectrum across calls.
// Reused from call to call, they cost no allocation, page faults or
// planning; the plans are those a fresh call would make, so the results
// are the same bits.
struct RealFftWorkspace {
  std::vector<float> time;
  std::vector<fftwf_complex> spectrum, accumulator, kept;
  fftwf_plan forward = nullptr, inverse = nullptr;

  explicit RealFftWorkspace(std::size_t nfft);
  ~RealFftWorkspace();
  RealFftWorkspace(const RealFftWorkspace&) = delete;
  RealFftWorkspace& operator=(const RealFftWorkspace&) = delete;
};
// The calling thread's workspace of length nfft (made at its first use).
RealFftWorkspace& fft_workspace(std::size_t nfft);

// `source` convolved with each of `responses`, its transform computed once:
// as new vectors, or into `out` (one a response, their memory reused).
std::vector<std::vector<double>> fft_convolve_many(const std::vector<double>& source,
                                                   const std::vector<const std::vector<double>*>& responses);
void fft_convolve_many(const std::vector<double>& source, const std::vector<const std::vector<double>*>& responses,
                       std::vector<std::vector<double>>& out);

}  // namespace daf::sim
