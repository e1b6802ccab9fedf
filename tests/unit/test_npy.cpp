#include <gtest/gtest.h>

#include <fstream>

#include "daf/audio/features.hpp"
#include "daf/io/npy.hpp"

namespace {

using namespace daf::audio;
using namespace daf::io;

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
  EXPECT_THROW(read_npy(path), IoError);
  EXPECT_THROW(write_npy(path, NpyArray{{3}, {1, 2}}), IoError);
}

// Headers a hostile or broken writer could produce: each an IoError naming the file.
TEST(Npy, MalformedShapesAreNamedErrors) {
  const auto npy = [](const std::string& shape, std::size_t floats) {
    std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + ", }\n";
    std::string b = "\x93NUMPY";
    b += '\x01';
    b += '\x00';
    b += static_cast<char>(header.size() & 0xff);
    b += static_cast<char>(header.size() >> 8);
    return b + header + std::string(floats * 4, '\0');
  };
  EXPECT_EQ(parse_npy(npy("(2, 3)", 6), "x.npy").shape, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(parse_npy(npy("()", 1), "x.npy").data.size(), 1u);  // a scalar
  for (const auto& [shape, floats] : std::vector<std::pair<std::string, std::size_t>>{
           {"(a, 3)", 3}, {"(-2, 3)", 6}, {"(4611686018427387904, 4)", 0}, {"(99999999999999999, 1)", 1}, {"[2, 3]", 6}, {"(2, 3)", 5}}) {
    try {
      parse_npy(npy(shape, floats), "bad.npy");
      ADD_FAILURE() << shape << " was accepted";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.npy"), std::string::npos) << e.what();
    }
  }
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
