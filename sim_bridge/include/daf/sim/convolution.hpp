#pragma once
// FFT convolution (FFTW), and the one lock every FFTW planner call takes.
#include <mutex>
#include <vector>

namespace daf::sim {

// The process's one FFTW planner lock (FFTW's planner is not thread-safe):
// plan creation and destruction hold it, execution does not need it.
std::mutex& fftw_planner_mutex();

// `source` convolved with each of `responses`, its transform computed once.
std::vector<std::vector<double>> fft_convolve_many(const std::vector<double>& source,
                                                   const std::vector<const std::vector<double>*>& responses);

}  // namespace daf::sim
