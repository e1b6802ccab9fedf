#include <gtest/gtest.h>

#include <fstream>

#include "daf/audio/features.hpp"
#include "daf/audio/npy.hpp"

namespace {

using namespace daf::audio;

TEST(Npy, RoundTripAndHeaderByHand) {
  NpyArray a{{2, 3}, {1, 2, 3, 4, 5, 6}};
  const auto path = ::testing::TempDir() + "/a.npy";
  write_npy(path, a);
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(bytes.substr(0, 6), "\x93NUMPY");
  EXPECT_EQ((bytes.size() - 24) % 64, 0u);  // header padded to 64 bytes, then 24 bytes of data
  EXPECT_NE(bytes.find("'descr': '<f4', 'fortran_order': False, 'shape': (2,3), }"), std::string::npos);
  const auto b = read_npy(path);
  EXPECT_EQ(b.shape, a.shape);
  EXPECT_EQ(b.data, a.data);
  NpyArray one{{4}, {1, 2, 3, 4}};
  write_npy(path, one);
  EXPECT_EQ(read_npy(path).shape, (std::vector<std::size_t>{4}));
}

TEST(Npy, BadFilesAreNamedErrors) {
  const auto path = ::testing::TempDir() + "/bad.npy";
  std::ofstream(path) << "hello";
  EXPECT_THROW(read_npy(path), AudioError);
  EXPECT_THROW(write_npy(path, NpyArray{{3}, {1, 2}}), AudioError);
}

TEST(Features, ShapesFollowScipy) {
  Audio a;
  a.channels = 2;
  a.samples.assign(2 * 88200, 0.1f);
  const auto f = compute_features(a, 2);
  // (88200 + 512 - 512) / 128 = 689.06 -> padded to 690 hops + 1 = 691 frames
  EXPECT_EQ(f.stft.shape, (std::vector<std::size_t>{2, 257, 691}));
  EXPECT_EQ(f.psd.shape, (std::vector<std::size_t>{2, 129}));
  // A constant signal: detrended Welch segments are zero.
  for (const float v : f.psd.data) EXPECT_NEAR(v, 0.0f, 1e-12f);
}

}  // namespace
