#include "foxglove_views.hpp"

#include <nlohmann/json.hpp>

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

// `j` as JSON text with "data": the bytes in base64, appended by hand: a
// JSON string of a few hundred kB costs several times more through the library's escaping.
std::string with_data(const json& j, const std::uint8_t* data, std::size_t size) {
  auto text = j.dump();
  text.pop_back();  // the closing brace
  text += ",\"data\":\"";
  append_base64(text, data, size);
  text += "\"}";
  return text;
}

std::string grid_json(const daf_msgs::MessageHeader& h, const daf_msgs::GridInfo& info, const std::vector<Field>& fields) {
  const std::size_t cells = std::size_t{info.width()} * info.height();
  std::size_t stride = 0;
  json layout = json::array();
  for (const auto& f : fields) {
    layout.push_back({{"name", f.name}, {"offset", stride}, {"type", f.type}});
    stride += f.size;
  }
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
  return with_data({{"timestamp", stamp(h.stamp_ns())}, {"frame_id", "world"}, {"pose", pose(info.origin_x(), info.origin_y(), 0, info.origin_yaw())},
                    {"column_count", info.width()}, {"cell_size", {{"x", info.resolution()}, {"y", info.resolution()}}},
                    {"row_stride", info.width() * stride}, {"cell_stride", stride}, {"fields", layout}},
                   data.data(), data.size());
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
const json kPose = object({{"position", kVec3}, {"orientation", kQuat}});
const json kString = {{"type", "string"}};
const json kBytes = {{"type", "string"}, {"contentEncoding", "base64"}};
const json kInt = {{"type", "integer"}};
const json kAnyArray = {{"type", "array"}};

}  // namespace

// Written through a pointer into space made first: a character at a time
// through push_back cost about 3 ms a step for a camera image and two maps.
void append_base64(std::string& out, const std::uint8_t* data, std::size_t size) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const std::size_t start = out.size();
  out.resize(start + (size + 2) / 3 * 4);
  char* o = &out[start];
  std::size_t i = 0;
  for (; i + 2 < size; i += 3, o += 4) {
    const std::uint32_t v = (std::uint32_t{data[i]} << 16) | (std::uint32_t{data[i + 1]} << 8) | data[i + 2];
    o[0] = kDigits[v >> 18];
    o[1] = kDigits[(v >> 12) & 63];
    o[2] = kDigits[(v >> 6) & 63];
    o[3] = kDigits[v & 63];
  }
  if (i < size) {
    const std::uint32_t v = (std::uint32_t{data[i]} << 16) | (i + 1 < size ? std::uint32_t{data[i + 1]} << 8 : 0);
    o[0] = kDigits[v >> 18];
    o[1] = kDigits[(v >> 12) & 63];
    o[2] = i + 1 < size ? kDigits[(v >> 6) & 63] : '=';
    o[3] = '=';
  }
}

std::string base64(const std::uint8_t* data, std::size_t size) {
  std::string out;
  append_base64(out, data, size);
  return out;
}

std::string json_schema(const std::string& name) {
  json s;
  if (name == "foxglove.RawImage")
    s = object({{"timestamp", kTime}, {"frame_id", kString}, {"width", kInt}, {"height", kInt}, {"encoding", kString}, {"step", kInt}, {"data", kBytes}});
  else if (name == "foxglove.Grid")
    s = object({{"timestamp", kTime}, {"frame_id", kString}, {"pose", kPose}, {"column_count", kInt}, {"cell_size", kVec3},
                {"row_stride", kInt}, {"cell_stride", kInt}, {"fields", kAnyArray}, {"data", kBytes}});
  else if (name == "foxglove.FrameTransform")
    s = object({{"timestamp", kTime}, {"parent_frame_id", kString}, {"child_frame_id", kString}, {"translation", kVec3}, {"rotation", kQuat}});
  else if (name == "foxglove.SceneUpdate")
    s = object({{"deletions", kAnyArray}, {"entities", kAnyArray}});
  else
    throw std::invalid_argument("no JSON Schema for '" + name + "'");
  s["title"] = name;
  s["$comment"] = "A summary of Foxglove's schema of this name (https://docs.foxglove.dev/docs/sdk/schemas), for dafctl foxglove";
  return s.dump();
}

std::string raw_image(const daf_msgs::RgbdFrame& m) {
  if (m.rgb().size() != std::size_t{3} * m.width() * m.height())
    throw std::invalid_argument("RgbdFrame: " + std::to_string(m.rgb().size()) + " rgb bytes for " + std::to_string(m.width()) + "x" +
                                std::to_string(m.height()));
  return with_data({{"timestamp", stamp(m.header().stamp_ns())}, {"frame_id", "camera"}, {"width", m.width()}, {"height", m.height()},
                    {"encoding", "rgb8"}, {"step", 3 * m.width()}},
                   m.rgb().data(), m.rgb().size());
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
  return grid_json(m.header(), m.info(), {{"occupancy", kUint8, m.cells().data(), 1},
                                          {"confidence", kFloat32, reinterpret_cast<const std::uint8_t*>(m.confidence().data()), 4}});
}

std::string grid(const daf_msgs::SemanticGrid& m) {
  check_cells(m.info(), m.category(), "SemanticGrid category");
  check_cells(m.info(), m.confidence(), "SemanticGrid confidence");
  return grid_json(m.header(), m.info(), {{"category", kUint8, m.category().data(), 1},
                                          {"confidence", kFloat32, reinterpret_cast<const std::uint8_t*>(m.confidence().data()), 4}});
}

std::string grid(const daf_msgs::LossMap& m) {
  check_cells(m.info(), m.values(), "LossMap values");
  std::vector<Field> fields = {{"loss", kFloat32, reinterpret_cast<const std::uint8_t*>(m.values().data()), 4}};
  if (!m.probability().empty()) {
    check_cells(m.info(), m.probability(), "LossMap probability");
    fields.push_back({"probability", kFloat32, reinterpret_cast<const std::uint8_t*>(m.probability().data()), 4});
  }
  return grid_json(m.header(), m.info(), fields);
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
