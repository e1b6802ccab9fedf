#include "daf/model/torch_threads.hpp"

#include <torch/torch.h>

#include <malloc.h>

#include <algorithm>

namespace daf::model {

void configure_torch(int threads) {
  torch::set_num_threads(std::max(1, threads));
  static const bool heap_tuned = [] {
    mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest allowed threshold
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_TOP_PAD, 64 << 20);
    return true;
  }();
  (void)heap_tuned;
}

}  // namespace daf::model
