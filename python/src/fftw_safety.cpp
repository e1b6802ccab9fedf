#include "fftw_safety.hpp"

#include <fftw3.h>

namespace daf::python {

void make_fftw_planner_thread_safe() {
  fftw_make_planner_thread_safe();
  fftwf_make_planner_thread_safe();
}

}  // namespace daf::python
