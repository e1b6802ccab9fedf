// release_free_memory() against the kernel's count of this process's
// resident pages (/proc/self/statm): memory freed inside the heap, held
// there by a live block above it, is resident until released, and no
// longer after (what the soak saw in the sound processes: free_memory.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <vector>

#include "daf/runtime/free_memory.hpp"

namespace {

long resident_kb() {
  long size = 0, resident = 0;
  std::ifstream("/proc/self/statm") >> size >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

TEST(FreeMemory, PagesFreedInsideTheHeapAreGivenBack) {
  // 2000 blocks of 60 KiB (below glibc's mmap threshold: from the heap),
  // every page written; then all freed but every 50th, which keeps the heap
  // from shrinking at its top.
  constexpr std::size_t kBlocks = 2000, kBytes = 60 * 1024;
  std::vector<char*> blocks;
  for (std::size_t i = 0; i < kBlocks; ++i) {
    blocks.push_back(static_cast<char*>(std::malloc(kBytes)));
    std::memset(blocks.back(), 1, kBytes);
  }
  for (std::size_t i = 0; i < kBlocks; ++i)
    if (i % 50 != 49) std::free(blocks[i]), blocks[i] = nullptr;
  const long held = resident_kb();
  daf::runtime::release_free_memory();
  const long released = held - resident_kb();
  const long freed_kb = static_cast<long>((kBlocks - kBlocks / 50) * kBytes / 1024);  // 114 MiB
  EXPECT_GT(released, freed_kb * 8 / 10) << "held " << held << " kB, released " << released << " kB of " << freed_kb << " kB freed";
  for (char* b : blocks) std::free(b);
}

}  // namespace
