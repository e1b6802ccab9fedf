// The Foxglove views against hand-computed cases: a 2 x 2 grid's CDR, its
// interleaved cells and pose, an image's CDR, a transform's quaternion, and
// bad sizes refused by name. (tests/node/check_foxglove.mjs decodes the CDR
// with Foxglove's own IDL and reader.)
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>

#include "foxglove_views.hpp"

namespace daf::foxglove {
namespace {

using nlohmann::json;

// CDR (XCDR1, little-endian) by hand: each value aligned to its size from
// the end of the 4-byte encapsulation header.
struct Bytes {
  std::string b = std::string("\x00\x01\x00\x00", 4);
  void align(std::size_t n) {
    while ((b.size() - 4) % n) b.push_back('\0');
  }
  template <class T>
  Bytes& put(T v) {
    align(sizeof v);
    char c[sizeof v];
    std::memcpy(c, &v, sizeof v);
    b.append(c, sizeof v);
    return *this;
  }
  Bytes& str(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size() + 1));
    b += s;
    b.push_back('\0');
    return *this;
  }
  Bytes& raw(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    b += s;
    return *this;
  }
};

TEST(FoxgloveViews, AGridInterleavesItsFieldsCellByCellInFoxglovesCdr) {
  daf_msgs::SemanticGrid m;
  m.header().stamp_ns(1500000000);
  m.info().resolution(0.5);
  m.info().origin_x(-1.0);
  m.info().origin_y(2.0);
  m.info().origin_yaw(M_PI / 2);
  m.info().width(2);
  m.info().height(2);
  m.category({3, 255, 7, 0});
  m.confidence({0.5f, 0.0f, 1.0f, 0.25f});
  // Per cell the category, then the confidence in 255ths (0.5 -> 127.5 -> 128, 0.25 -> 63.75 -> 64).
  const std::string cells = std::string("\x03\x80\xff\x00\x07\xff\x00\x40", 8);
  Bytes want;
  want.put<std::uint32_t>(1).put<std::uint32_t>(500000000).str("world");                       // timestamp, frame_id
  want.put(-1.0).put(2.0).put(0.0).put(0.0).put(0.0).put(std::sin(M_PI / 4)).put(std::cos(M_PI / 4));  // pose
  want.put<std::uint32_t>(2).put(0.5).put(0.5).put<std::uint32_t>(4).put<std::uint32_t>(2);  // columns, cell size, strides
  want.put<std::uint32_t>(2).str("category").put<std::uint32_t>(0).put<std::uint32_t>(1);     // UINT8
  want.str("confidence").put<std::uint32_t>(1).put<std::uint32_t>(1);                          // UINT8
  want.raw(cells);
  EXPECT_EQ(grid(m), want.b);
  EXPECT_NE(omgidl_schema("foxglove::Grid").find("struct Grid {"), std::string::npos);
  EXPECT_THROW(omgidl_schema("foxglove::Nothing"), std::invalid_argument);
}

TEST(FoxgloveViews, AnImageTransformsAndBadSizes) {
  daf_msgs::RgbdFrame f;
  f.width(2);
  f.height(1);
  f.rgb({1, 2, 3, 4, 5, 6});
  f.header().stamp_ns(7);
  Bytes img;
  img.put<std::uint32_t>(0).put<std::uint32_t>(7).str("camera").put<std::uint32_t>(2).put<std::uint32_t>(1).str("rgb8").put<std::uint32_t>(6);
  img.raw("\x01\x02\x03\x04\x05\x06");
  EXPECT_EQ(raw_image(f), img.b);
  daf_msgs::Pose2D p;
  p.x(1.5);
  p.y(-2);
  p.yaw(M_PI);
  const auto tf = json::parse(frame_transform(p));
  EXPECT_EQ(tf["child_frame_id"], "base_link");
  EXPECT_DOUBLE_EQ(tf["translation"]["x"].get<double>(), 1.5);
  EXPECT_NEAR(tf["rotation"]["z"].get<double>(), 1.0, 1e-12);
  f.rgb().pop_back();
  EXPECT_THROW(raw_image(f), std::invalid_argument);
  daf_msgs::OccupancyGrid o;
  o.info().width(3);
  o.info().height(2);
  o.cells(std::vector<std::uint8_t>(5, 0));
  try {
    grid(o);
    ADD_FAILURE() << "a grid of 5 cells for 3 x 2 was converted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("OccupancyGrid cells: 5 values for 3x2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace daf::foxglove
