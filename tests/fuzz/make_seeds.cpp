// Writes the seed corpora of the fuzz targets (tests/fuzz/corpus): small
// valid WAV and .npy files, and a serialized example of every message type
// (first byte: the type's index, as fuzz_messages reads it). The YAML seeds
// are copies of the project's own config files (tests/fuzz/README.md).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "daf/io/npy.hpp"
#include "daf/audio/wav.hpp"
#include "message_pick.hpp"

namespace {

void write(const std::string& path, const void* data, std::size_t size) {
  std::ofstream(path, std::ios::binary).write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// A small, valid instance of each type: some sequences filled, so the seed reaches past the header.
template <class T>
void fill(T& m) {
  if constexpr (std::is_same_v<T, daf_msgs::BinauralAudio>) {
    m.sample_rate(44100);
    m.channels(2);
    m.samples().assign(64, 0.25f);
    m.listener_valid(true);
    m.listener_x(1.5);
    m.listener_yaw(0.5);
  } else if constexpr (std::is_same_v<T, daf_msgs::ObjectCandidates>) {
    m.candidates().resize(2);
    m.candidates()[0].category_prob()[3] = 1.0f;
  } else if constexpr (std::is_same_v<T, daf_msgs::OccupancyGrid>) {
    m.info().width(4);
    m.info().height(2);
    m.info().resolution(0.1);
    m.cells().assign(8, 0);
    m.confidence().assign(8, 0.5f);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds CORPUS_DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  for (const char* d : {"wav", "npy", "messages"}) std::filesystem::create_directories(dir + "/" + d);
  daf::audio::Audio a;
  a.channels = 2;
  a.samples = {0.0f, 0.5f, -0.5f, 1.0f, 0.25f, -1.0f};
  daf::audio::write_wav(dir + "/wav/float32.wav", a, daf::audio::WavFormat::Float32);
  daf::audio::write_wav(dir + "/wav/pcm16.wav", a, daf::audio::WavFormat::Pcm16);
  daf::io::write_npy(dir + "/npy/2x3.npy", {{2, 3}, {1, 2, 3, 4, 5, 6}});
  daf::io::write_npy(dir + "/npy/vector.npy", {{4}, {1, 2, 3, 4}});
  for (int i = 0; i < daf::fuzz::kMessageTypes; ++i)
    daf::fuzz::with_message_type(i, [&](auto msg) {
      using T = decltype(msg);
      fill(msg);
      typename daf::runtime::MessageTraits<T>::TypeSupport type;
      eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
      if (!type.serialize(&msg, &payload) || payload.length > 65536) return;  // PlainBlob's fixed 1 MB: no seed
      std::string bytes(1, static_cast<char>(i));
      bytes.append(reinterpret_cast<const char*>(payload.data), payload.length);
      write(dir + "/messages/" + std::string(daf::runtime::MessageTraits<T>::type_name + 10) + ".cdr", bytes.data(), bytes.size());
    });
  return 0;
}
