#pragma once
// Every extension links its own copy of the libraries it wraps, so the
// process-wide FFTW planner lock of daf/sim/convolution.hpp exists once per
// extension, while FFTW's planner is one for the interpreter. FFTW's own
// lock (fftw_make_planner_thread_safe, FFTW >= 3.3.5) guards it across all
// of them; every extension that plans calls this at import.
namespace daf::python {

void make_fftw_planner_thread_safe();

}  // namespace daf::python
