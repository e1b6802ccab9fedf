#include "daf/audio/wav.hpp"

#include "daf/io/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace daf::audio {
namespace {

constexpr std::uint16_t kPcm = 1;
constexpr std::uint16_t kFloat = 3;
constexpr std::uint16_t kExtensible = 0xFFFE;

template <class T>
T get(std::string_view b, std::size_t at) {
  T v;
  std::memcpy(&v, b.data() + at, sizeof v);  // WAV is little-endian, as is every target here
  return v;
}

template <class T>
void put(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

}  // namespace

Audio read_wav(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw AudioError(path + ": cannot open");
  std::ostringstream bytes;  // (GCC 12 warns of a null dereference inside istreambuf_iterator)
  bytes << in.rdbuf();
  return parse_wav(bytes.str(), path);
}

Audio parse_wav(std::string_view b, const std::string& path) {
  if (b.size() < 12 || std::memcmp(b.data(), "RIFF", 4) != 0 || std::memcmp(b.data() + 8, "WAVE", 4) != 0)
    throw AudioError(path + ": not a RIFF/WAVE file");
  std::uint16_t format = 0, channels = 0, bits = 0;
  std::uint32_t rate = 0;
  std::size_t data_at = 0, data_size = 0;
  for (std::size_t at = 12; at + 8 <= b.size();) {
    const std::string id(b.data() + at, 4);
    const std::size_t size = get<std::uint32_t>(b, at + 4);
    const std::size_t body = at + 8;
    if (body + size > b.size() && id != "data") throw AudioError(path + ": chunk '" + id + "' runs past the end");
    if (id == "fmt ") {
      if (size < 16) throw AudioError(path + ": fmt chunk too short");
      format = get<std::uint16_t>(b, body);
      channels = get<std::uint16_t>(b, body + 2);
      rate = get<std::uint32_t>(b, body + 4);
      bits = get<std::uint16_t>(b, body + 14);
      if (format == kExtensible && size >= 26) format = get<std::uint16_t>(b, body + 24);
    } else if (id == "data") {
      data_at = body;
      data_size = std::min(size, b.size() - body);
    }
    at = body + size + (size & 1);
  }
  if (channels == 0 || rate == 0) throw AudioError(path + ": no valid fmt chunk");
  if (rate > 1'000'000) throw AudioError(path + ": sample rate " + std::to_string(rate) + " Hz is not plausible");
  if (data_at == 0) throw AudioError(path + ": no data chunk");
  const bool pcm16 = format == kPcm && bits == 16, float32 = format == kFloat && bits == 32;
  if (!pcm16 && !float32)
    throw AudioError(path + ": unsupported sample format " + std::to_string(format) + " with " +
                     std::to_string(bits) + " bits (16-bit PCM and 32-bit float are read)");
  Audio a;
  a.sample_rate = static_cast<int>(rate);
  a.channels = channels;
  const std::size_t width = bits / 8, n = data_size / width / channels * channels;
  a.samples.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    a.samples[i] = pcm16 ? get<std::int16_t>(b, data_at + 2 * i) / 32768.0f : get<float>(b, data_at + 4 * i);
  return a;
}

void write_wav(const std::string& path, const Audio& audio, WavFormat format) {
  if (audio.channels <= 0 || audio.sample_rate <= 0 || audio.samples.size() % audio.channels != 0)
    throw AudioError(path + ": audio has inconsistent channels, rate or sample count");
  const bool pcm = format == WavFormat::Pcm16;
  const std::uint16_t bits = pcm ? 16 : 32, block = static_cast<std::uint16_t>(audio.channels * bits / 8);
  const std::uint32_t data = static_cast<std::uint32_t>(audio.samples.size() * bits / 8);
  std::string out;
  out.reserve(44 + data);
  out += "RIFF";
  put<std::uint32_t>(out, 36 + data);
  out += "WAVEfmt ";
  put<std::uint32_t>(out, 16);
  put<std::uint16_t>(out, pcm ? kPcm : kFloat);
  put<std::uint16_t>(out, static_cast<std::uint16_t>(audio.channels));
  put<std::uint32_t>(out, static_cast<std::uint32_t>(audio.sample_rate));
  put<std::uint32_t>(out, static_cast<std::uint32_t>(audio.sample_rate) * block);
  put<std::uint16_t>(out, block);
  put<std::uint16_t>(out, bits);
  out += "data";
  put<std::uint32_t>(out, data);
  for (const float s : audio.samples) {
    if (pcm)
      put<std::int16_t>(out, static_cast<std::int16_t>(std::lround(std::clamp(s, -1.0f, 1.0f) * 32767.0f)));
    else
      put<float>(out, s);
  }
  io::write_file_atomically(path, out);
}

}  // namespace daf::audio
