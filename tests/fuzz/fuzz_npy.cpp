// The .npy reader on arbitrary bytes: an IoError or an array whose shape
// matches its data, never a crash or a huge allocation.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "daf/io/npy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto a = daf::io::parse_npy({reinterpret_cast<const char*>(data), size}, "fuzz.npy");
    std::size_t count = 1;
    for (const auto d : a.shape) count *= d;
    if (count != a.data.size()) std::abort();
  } catch (const daf::io::IoError&) {
  }
  return 0;
}
