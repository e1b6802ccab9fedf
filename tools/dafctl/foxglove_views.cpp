#include "foxglove_views.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "daf/taxonomy.hpp"

namespace daf::foxglove {
namespace {

using nlohmann::json;

// Foxglove's numeric field types (foxglove.PackedElementField).
constexpr int kUint8 = 1, kFloat32 = 7;
constexpr std::size_t kMaxPathPoints = 2000;

json stamp(std::int64_t ns) { return {{"sec", ns / 1000000000}, {"nsec", ns % 1000000000}}; }
json vec3(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
json quat(double w, double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}, {"w", w}}; }
json yaw_quat(double yaw) { return quat(std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)); }
json pose(double x, double y, double z, double yaw) { return {{"position", vec3(x, y, z)}, {"orientation", yaw_quat(yaw)}}; }
json color(double r, double g, double b, double a) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }

// Cells of interleaved fields: each field's bytes, cell after cell.
struct Field {
  std::string name;
  int type;
  const std::uint8_t* data;  // one value per cell, of the type's size
  std::size_t size;          // bytes per value
};

// A message of Foxglove's OMG IDL schemas (omgidl_schema below) in CDR
// (XCDR1, little-endian, the encapsulation header first), written by the
// DDS vendor's serializer into a string sized for it: the bulk bytes go
// through once, as they are (no base64, no JSON for the client to parse).
class CdrWriter {
 public:
  explicit CdrWriter(std::size_t bulk) : text_(bulk + 1024, '\0'), buffer_(text_.data(), text_.size()),
      cdr_(buffer_, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR) {
    cdr_.serialize_encapsulation();
  }
  CdrWriter& u32(std::uint32_t v) { cdr_ << v; return *this; }
  CdrWriter& f64(double v) { cdr_ << v; return *this; }
  CdrWriter& str(const std::string& v) { cdr_ << v; return *this; }
  CdrWriter& time(std::int64_t ns) { return u32(static_cast<std::uint32_t>(ns / 1000000000)).u32(static_cast<std::uint32_t>(ns % 1000000000)); }
  CdrWriter& bytes(const std::uint8_t* data, std::size_t size) {
    u32(static_cast<std::uint32_t>(size));
    cdr_.serializeArray(data, size);
    return *this;
  }
  std::string done() {
    text_.resize(cdr_.getSerializedDataLength());
    return std::move(text_);
  }

 private:
  std::string text_;
  eprosima::fastcdr::FastBuffer buffer_;
  eprosima::fastcdr::Cdr cdr_;
};

std::string grid_cdr(const daf_msgs::MessageHeader& h, const daf_msgs::GridInfo& info, const std::vector<Field>& fields) {
  const std::size_t cells = std::size_t{info.width()} * info.height();
  std::size_t stride = 0;
  for (const auto& f : fields) stride += f.size;
  std::vector<std::uint8_t> data(cells * stride);
  std::size_t offset = 0;
  for (const auto& f : fields) {
    std::uint8_t* to = data.data() + offset;
    const std::uint8_t* from = f.data;
    if (f.size == 1)
      for (std::size_t c = 0; c < cells; ++c) to[c * stride] = from[c];
    else
      for (std::size_t c = 0; c < cells; ++c) std::memcpy(to + c * stride, from + 4 * c, 4);
    offset += f.size;
  }
  CdrWriter w(data.size() + 64 * fields.size());
  const double yaw = info.origin_yaw();
  w.time(h.stamp_ns()).str("world");
  w.f64(info.origin_x()).f64(info.origin_y()).f64(0).f64(0).f64(0).f64(std::sin(yaw / 2)).f64(std::cos(yaw / 2));  // pose
  w.u32(info.width()).f64(info.resolution()).f64(info.resolution()).u32(static_cast<std::uint32_t>(info.width() * stride))
      .u32(static_cast<std::uint32_t>(stride));
  w.u32(static_cast<std::uint32_t>(fields.size()));
  offset = 0;
  for (const auto& f : fields) {
    w.str(f.name).u32(static_cast<std::uint32_t>(offset)).u32(static_cast<std::uint32_t>(f.type));  // an enum is 4 bytes in XCDR1
    offset += f.size;
  }
  return w.bytes(data.data(), data.size()).done();
}

// A confidence in [0, 1] as a byte, 255 for 1: what a panel colours by, in a
// fifth of the bytes (a map's cells are most of what a viewer takes; the
// topic's own CDR channel keeps the floats).
std::vector<std::uint8_t> in_255ths(const std::vector<float>& v) {
  std::vector<std::uint8_t> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = static_cast<std::uint8_t>(255.0 * std::clamp(v[i], 0.0f, 1.0f) + 0.5);  // rounded half up
  return out;
}

template <class T>
void check_cells(const daf_msgs::GridInfo& info, const std::vector<T>& v, const char* what) {
  if (v.size() != std::size_t{info.width()} * info.height())
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(v.size()) + " values for " + std::to_string(info.width()) + "x" +
                                std::to_string(info.height()) + " cells");
}

json entity(const daf_msgs::MessageHeader& h, const std::string& id) {
  return {{"timestamp", stamp(h.stamp_ns())}, {"frame_id", "world"}, {"id", id}, {"lifetime", {{"sec", 0}, {"nsec", 0}}},
          {"frame_locked", false}, {"metadata", json::array()}, {"arrows", json::array()}, {"cubes", json::array()},
          {"spheres", json::array()}, {"cylinders", json::array()}, {"lines", json::array()}, {"triangles", json::array()},
          {"texts", json::array()}, {"models", json::array()}};
}

std::string scene_update(const json& e) { return json{{"deletions", json::array()}, {"entities", json::array({e})}}.dump(); }

// A JSON Schema object of these properties.
json object(const json& properties) { return {{"type", "object"}, {"properties", properties}}; }
const json kTime = object({{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}}}});
const json kVec3 = object({{"x", {{"type", "number"}}}, {"y", {{"type", "number"}}}, {"z", {{"type", "number"}}}});
const json kQuat = object({{"x", {{"type", "number"}}}, {"y", {{"type", "number"}}}, {"z", {{"type", "number"}}}, {"w", {{"type", "number"}}}});
const json kString = {{"type", "string"}};
const json kAnyArray = {{"type", "array"}};

}  // namespace

std::string json_schema(const std::string& name) {
  json s;
  if (name == "foxglove.FrameTransform")
    s = object({{"timestamp", kTime}, {"parent_frame_id", kString}, {"child_frame_id", kString}, {"translation", kVec3}, {"rotation", kQuat}});
  else if (name == "foxglove.SceneUpdate")
    s = object({{"deletions", kAnyArray}, {"entities", kAnyArray}});
  else
    throw std::invalid_argument("no JSON Schema for '" + name + "'");
  s["title"] = name;
  s["$comment"] = "A summary of Foxglove's schema of this name (https://docs.foxglove.dev/docs/sdk/schemas), for dafctl foxglove";
  return s.dump();
}

// Foxglove's definitions (github.com/foxglove/foxglove-sdk, schemas/omgidl/foxglove),
// comments left out and the includes resolved: a schema of a channel is whole.
std::string omgidl_schema(const std::string& name) {
  static const std::string kTimeIdl = "module foxglove {\nstruct Time {\n  uint32 sec;\n  uint32 nsec;\n};\n};\n";
  static const std::string kPoseIdl =
      "module foxglove {\nstruct Vector3 {\n  double x;\n  double y;\n  double z;\n};\n};\n"
      "module foxglove {\nstruct Quaternion {\n  double x;\n  double y;\n  double z;\n  double w;\n};\n};\n"
      "module foxglove {\nstruct Pose {\n  Vector3 position;\n  Quaternion orientation;\n};\n};\n";
  if (name == "foxglove::RawImage")
    return kTimeIdl +
           "module foxglove {\nstruct RawImage {\n  Time timestamp;\n  string frame_id;\n  uint32 width;\n  uint32 height;\n"
           "  string encoding;\n  uint32 step;\n  sequence<uint8> data;\n};\n};\n";
  if (name == "foxglove::Grid")
    return kTimeIdl + kPoseIdl +
           "module foxglove {\nstruct Vector2 {\n  double x;\n  double y;\n};\n};\n"
           "module foxglove {\nenum NumericType {\n  UNKNOWN,\n  UINT8,\n  INT8,\n  UINT16,\n  INT16,\n  UINT32,\n  INT32,\n  FLOAT32,\n"
           "  FLOAT64\n};\n};\n"
           "module foxglove {\nstruct PackedElementField {\n  string name;\n  uint32 offset;\n  NumericType type;\n};\n};\n"
           "module foxglove {\nstruct Grid {\n  Time timestamp;\n  string frame_id;\n  Pose pose;\n  uint32 column_count;\n"
           "  Vector2 cell_size;\n  uint32 row_stride;\n  uint32 cell_stride;\n  sequence<PackedElementField> fields;\n"
           "  sequence<uint8> data;\n};\n};\n";
  throw std::invalid_argument("no OMG IDL schema for '" + name + "'");
}

std::string raw_image(const daf_msgs::RgbdFrame& m) {
  if (m.rgb().size() != std::size_t{3} * m.width() * m.height())
    throw std::invalid_argument("RgbdFrame: " + std::to_string(m.rgb().size()) + " rgb bytes for " + std::to_string(m.width()) + "x" +
                                std::to_string(m.height()));
  CdrWriter w(m.rgb().size());
  w.time(m.header().stamp_ns()).str("camera").u32(m.width()).u32(m.height()).str("rgb8").u32(3 * m.width());
  return w.bytes(m.rgb().data(), m.rgb().size()).done();
}

std::string camera_transform(const daf_msgs::RgbdFrame& m) {
  const auto& p = m.camera_pose();
  return json{{"timestamp", stamp(m.header().stamp_ns())}, {"parent_frame_id", "world"}, {"child_frame_id", "camera"},
              {"translation", vec3(p.x(), p.y(), p.z())}, {"rotation", quat(p.qw(), p.qx(), p.qy(), p.qz())}}
      .dump();
}

std::string grid(const daf_msgs::OccupancyGrid& m) {
  check_cells(m.info(), m.cells(), "OccupancyGrid cells");
  check_cells(m.info(), m.confidence(), "OccupancyGrid confidence");
  const auto confidence = in_255ths(m.confidence());
  return grid_cdr(m.header(), m.info(), {{"occupancy", kUint8, m.cells().data(), 1}, {"confidence", kUint8, confidence.data(), 1}});
}

std::string grid(const daf_msgs::SemanticGrid& m) {
  check_cells(m.info(), m.category(), "SemanticGrid category");
  check_cells(m.info(), m.confidence(), "SemanticGrid confidence");
  const auto confidence = in_255ths(m.confidence());
  return grid_cdr(m.header(), m.info(), {{"category", kUint8, m.category().data(), 1}, {"confidence", kUint8, confidence.data(), 1}});
}

std::string grid(const daf_msgs::LossMap& m) {
  check_cells(m.info(), m.values(), "LossMap values");
  std::vector<Field> fields = {{"loss", kFloat32, reinterpret_cast<const std::uint8_t*>(m.values().data()), 4}};
  if (!m.probability().empty()) {
    check_cells(m.info(), m.probability(), "LossMap probability");
    fields.push_back({"probability", kFloat32, reinterpret_cast<const std::uint8_t*>(m.probability().data()), 4});
  }
  return grid_cdr(m.header(), m.info(), fields);
}

std::string frame_transform(const daf_msgs::Pose2D& m) {
  return json{{"timestamp", stamp(m.header().stamp_ns())}, {"parent_frame_id", "world"}, {"child_frame_id", "base_link"},
              {"translation", vec3(m.x(), m.y(), 0)}, {"rotation", yaw_quat(m.yaw())}}
      .dump();
}

std::string scene(const daf_msgs::ObjectCandidates& m) {
  auto e = entity(m.header(), "candidates");
  for (const auto& c : m.candidates()) {
    e["cubes"].push_back({{"pose", pose(c.x(), c.y(), 0.05, 0)}, {"size", vec3(0.15, 0.15, 0.1)}, {"color", color(1.0, 0.6, 0.1, 0.8)}});
    const auto name = c.category() < kNumCategories ? std::string(kCategoryNames[c.category()]) : std::string("?");
    char label[96];
    std::snprintf(label, sizeof label, "%s %.2f", name.c_str(), c.category() < 30 ? c.category_prob()[c.category()] : 0.0f);
    e["texts"].push_back({{"pose", pose(c.x(), c.y(), 0.3, 0)}, {"billboard", true}, {"font_size", 14}, {"scale_invariant", true},
                          {"color", color(1, 1, 1, 1)}, {"text", label}});
  }
  return scene_update(e);
}

std::string scene(const daf_msgs::SoundInference& m) {
  auto e = entity(m.header(), "sound_" + m.method());
  const bool truth = m.method() == "truth";
  e["spheres"].push_back({{"pose", pose(m.global_x(), m.global_y(), 0.1, 0)}, {"size", vec3(0.25, 0.25, 0.25)},
                          {"color", truth ? color(0.1, 0.9, 0.2, 0.9) : color(0.9, 0.2, 0.9, 0.8)}});
  e["texts"].push_back({{"pose", pose(m.global_x(), m.global_y(), 0.45, 0)}, {"billboard", true}, {"font_size", 14},
                        {"scale_invariant", true}, {"color", color(1, 1, 1, 1)}, {"text", truth ? "true object" : m.method() + " estimate"}});
  return scene_update(e);
}

std::string PathView::add(const daf_msgs::Pose2D& m) {
  if (m.header().episode_id() != episode_) points_.clear();
  episode_ = m.header().episode_id();
  points_.emplace_back(m.x(), m.y());
  if (points_.size() > kMaxPathPoints) points_.erase(points_.begin());  // a bounded message, however long the episode
  json points = json::array();
  for (const auto& [x, y] : points_) points.push_back(vec3(x, y, 0.02));
  auto e = entity(m.header(), "path");
  e["lines"].push_back({{"type", 0}, {"pose", pose(0, 0, 0, 0)}, {"thickness", 0.04}, {"scale_invariant", false}, {"points", points},
                        {"color", color(0.2, 0.6, 1.0, 1.0)}, {"colors", json::array()}, {"indices", json::array()}});
  return scene_update(e);
}

}  // namespace daf::foxglove
