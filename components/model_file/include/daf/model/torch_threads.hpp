#pragma once
// LibTorch's thread count and the heap setting every Torch process needs.

namespace daf::model {

// Every entry point calls this first. LibTorch starts with one thread, so
// the count is set explicitly; and glibc would hand each tensor above its
// mmap threshold back to the kernel when freed, so the next one page-faults
// its memory in again (measured: 3x slower training, two thirds of it in
// the kernel): tensors up to 32 MB stay in the heap.
void configure_torch(int threads);

}  // namespace daf::model
