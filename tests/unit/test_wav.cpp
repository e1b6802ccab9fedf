#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "daf/audio/wav.hpp"

namespace {

using daf::audio::Audio;
using daf::audio::AudioError;

TEST(Wav, Float32RoundTripIsExact) {
  Audio a;
  a.sample_rate = 44100;
  a.channels = 2;
  for (int i = 0; i < 1000; ++i) a.samples.push_back(std::sin(i * 0.01f) * 0.9f);
  const auto path = ::testing::TempDir() + "/rt.wav";
  daf::audio::write_wav(path, a);
  const auto b = daf::audio::read_wav(path);
  EXPECT_EQ(b.sample_rate, 44100);
  EXPECT_EQ(b.channels, 2);
  EXPECT_EQ(b.samples, a.samples);
  EXPECT_EQ(b.frames(), 500u);
}

TEST(Wav, Pcm16ByHand) {
  Audio a;
  a.channels = 1;
  a.samples = {0.0f, 0.5f, -1.0f, 2.0f};
  const auto path = ::testing::TempDir() + "/pcm.wav";
  daf::audio::write_wav(path, a, daf::audio::WavFormat::Pcm16);
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
  ASSERT_EQ(bytes.size(), 44u + 8u);
  std::int16_t s[4];
  std::memcpy(s, bytes.data() + 44, 8);
  EXPECT_EQ(s[0], 0);
  EXPECT_EQ(s[1], 16384);   // round(0.5 * 32767)
  EXPECT_EQ(s[2], -32767);
  EXPECT_EQ(s[3], 32767);   // clipped
  const auto b = daf::audio::read_wav(path);
  EXPECT_FLOAT_EQ(b.samples[1], 16384 / 32768.0f);
}

TEST(Wav, BadFilesAreNamedErrorsAndWritesAreAtomic) {
  const auto junk = ::testing::TempDir() + "/junk.wav";
  std::ofstream(junk) << "not a wav file at all";
  EXPECT_THROW(daf::audio::read_wav(junk), AudioError);
  EXPECT_THROW(daf::audio::read_wav("/nonexistent.wav"), AudioError);
  Audio a;
  a.samples = {0.1f};
  // A folder that does not exist yet is made; one that cannot be (a file is in
  // the way) is a named error.
  const auto nested = ::testing::TempDir() + "/wav_out_" + std::to_string(::getpid()) + "/a/b/x.wav";
  daf::audio::write_wav(nested, a);
  EXPECT_EQ(daf::audio::read_wav(nested).samples, a.samples);
  try {
    daf::audio::write_wav(junk + "/x.wav", a);
    FAIL();
  } catch (const daf::io::IoError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(junk + "/x.wav: cannot create its folder", 0), 0u) << e.what();
  }
  a.channels = 2;  // 1 sample, 2 channels: inconsistent
  const auto out = ::testing::TempDir() + "/never.wav";
  EXPECT_THROW(daf::audio::write_wav(out, a), AudioError);
  EXPECT_FALSE(std::ifstream(out).good());
}

}  // namespace
