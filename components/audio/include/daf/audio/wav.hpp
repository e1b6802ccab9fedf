#pragma once
// WAV files: 16-bit PCM and 32-bit float, any channel count, interleaved.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "daf/io/io_error.hpp"

namespace daf::audio {

// A sound file that cannot be read or is not a sound; a file that cannot be
// written is an io::IoError, its base.
class AudioError : public io::IoError {
 public:
  using io::IoError::IoError;
};

struct Audio {
  int sample_rate = 44100;
  int channels = 1;
  std::vector<float> samples;  // interleaved by frame
  std::size_t frames() const { return channels > 0 ? samples.size() / static_cast<std::size_t>(channels) : 0; }
};

enum class WavFormat { Pcm16, Float32 };

// Reads PCM 16-bit or IEEE float 32-bit (plain or WAVE_FORMAT_EXTENSIBLE).
// Anything else, or a damaged file, is an AudioError naming the file.
Audio read_wav(const std::string& path);
// The same from the file's bytes; `name` is what errors call it.
Audio parse_wav(std::string_view bytes, const std::string& name);
// Writes atomically (a temporary file renamed into place): an error never
// leaves a partial file behind. PCM16 clips to [-1, 1].
void write_wav(const std::string& path, const Audio& audio, WavFormat format = WavFormat::Float32);

}  // namespace daf::audio
