// The WAV reader on arbitrary bytes: an AudioError or a consistent Audio, never a crash.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "daf/audio/wav.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto a = daf::audio::parse_wav({reinterpret_cast<const char*>(data), size}, "fuzz.wav");
    if (a.channels <= 0 || a.sample_rate <= 0 || a.samples.size() % static_cast<std::size_t>(a.channels) != 0) std::abort();
  } catch (const daf::audio::AudioError&) {
  }
  return 0;
}
