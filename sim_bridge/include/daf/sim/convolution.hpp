#pragma once
// FFT convolution (FFTW), and the one lock every FFTW planner call takes.
#include <mutex>
#include <vector>

namespace daf::sim {

// FFTW's planner is not thread-safe: every plan creation and destruction in
// the simulator holds this lock (execution does not need it).
std::mutex& fftw_planner_mutex();

std::vector<double> fft_convolve(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace daf::sim
