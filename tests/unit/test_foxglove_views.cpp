// The Foxglove views against hand-computed cases: base64 against RFC 4648's
// test vectors, a 2 x 2 grid's interleaved cells and pose, an image's bytes,
// a transform's quaternion, and bad sizes refused by name.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>

#include "foxglove_views.hpp"

namespace daf::foxglove {
namespace {

using nlohmann::json;

std::string b64(const std::string& s) { return base64(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()); }

TEST(FoxgloveViews, Base64IsRfc4648) {
  EXPECT_EQ(b64(""), "");
  EXPECT_EQ(b64("f"), "Zg==");
  EXPECT_EQ(b64("fo"), "Zm8=");
  EXPECT_EQ(b64("foo"), "Zm9v");
  EXPECT_EQ(b64("foob"), "Zm9vYg==");
  EXPECT_EQ(b64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(b64("foobar"), "Zm9vYmFy");
}

TEST(FoxgloveViews, AGridInterleavesItsFieldsCellByCell) {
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
  const auto j = json::parse(grid(m));
  EXPECT_EQ(j["timestamp"]["sec"], 1);
  EXPECT_EQ(j["timestamp"]["nsec"], 500000000);
  EXPECT_EQ(j["frame_id"], "world");
  EXPECT_EQ(j["column_count"], 2);
  EXPECT_EQ(j["cell_stride"], 5);  // a byte and a float
  EXPECT_EQ(j["row_stride"], 10);
  EXPECT_DOUBLE_EQ(j["cell_size"]["x"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["pose"]["position"]["x"].get<double>(), -1.0);
  EXPECT_NEAR(j["pose"]["orientation"]["z"].get<double>(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(j["pose"]["orientation"]["w"].get<double>(), std::sqrt(0.5), 1e-12);
  EXPECT_EQ(j["fields"][0], (json{{"name", "category"}, {"offset", 0}, {"type", 1}}));
  EXPECT_EQ(j["fields"][1], (json{{"name", "confidence"}, {"offset", 1}, {"type", 7}}));
  // The bytes by hand: per cell the category, then the float's 4 little-endian bytes.
  std::string cells;
  const std::uint8_t cat[4] = {3, 255, 7, 0};
  const float conf[4] = {0.5f, 0.0f, 1.0f, 0.25f};
  for (int i = 0; i < 4; ++i) {
    cells.push_back(static_cast<char>(cat[i]));
    char f[4];
    std::memcpy(f, &conf[i], 4);
    cells.append(f, 4);
  }
  EXPECT_EQ(j["data"], b64(cells));
}

TEST(FoxgloveViews, AnImageTransformsAndBadSizes) {
  daf_msgs::RgbdFrame f;
  f.width(2);
  f.height(1);
  f.rgb({1, 2, 3, 4, 5, 6});
  const auto img = json::parse(raw_image(f));
  EXPECT_EQ(img["encoding"], "rgb8");
  EXPECT_EQ(img["step"], 6);
  EXPECT_EQ(img["data"], "AQIDBAUG");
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
