#include "daf/runtime/message_validation.hpp"
#include "daf/taxonomy.hpp"

#include <cmath>
#include <limits>
#include <tuple>
#include <type_traits>
#include <utility>

namespace daf::runtime {
namespace {

// The IDL's category and material arrays are the taxonomy's (daf/taxonomy.hpp).
template <class Array>
constexpr std::size_t extent_of = std::tuple_size<std::decay_t<Array>>::value;
static_assert(daf_msgs::NUM_CATEGORIES == kNumCategories && daf_msgs::NUM_MATERIALS == kNumMaterials,
              "SoundInference.idl's constants differ from daf/taxonomy.hpp");
static_assert(extent_of<decltype(std::declval<daf_msgs::SoundInference>().category_prob())> == kNumCategories &&
                  extent_of<decltype(std::declval<daf_msgs::SoundInference>().material_prob())> == kNumMaterials &&
                  extent_of<decltype(std::declval<daf_msgs::ObjectCandidate>().category_prob())> == kNumCategories,
              "an IDL category or material array differs from daf/taxonomy.hpp");

// Whether every value lies in [lo, hi] (NaN lies nowhere), tested without a
// branch per value so that the loop vectorises (this file is built at -O3): a
// frame's 150 000 depths took 68 us with std::isfinite and an early return.
template <class Seq, class T>
bool all_within(const Seq& values, T lo, T hi) {
  const T* v = values.data();
  unsigned ok = 1;  // a bool here is not vectorised (GCC 12)
  for (std::size_t i = 0, n = values.size(); i < n; ++i) ok &= (v[i] >= lo) & (v[i] <= hi);
  return ok != 0;
}

template <class Seq>
bool all_finite(const Seq& values) {
  using T = typename Seq::value_type;
  return all_within(values, std::numeric_limits<T>::lowest(), std::numeric_limits<T>::max());
}

std::string sized(const char* field, std::size_t actual, std::size_t expected) {
  return std::string(field) + " has " + std::to_string(actual) + " elements, expected " + std::to_string(expected);
}

// The first non-empty reason, so callers can chain checks.
std::string first(std::initializer_list<std::string> reasons) {
  for (const auto& r : reasons)
    if (!r.empty()) return r;
  return {};
}

std::string check_finite(const char* field, double v) {
  return std::isfinite(v) ? std::string() : std::string(field) + " is not finite";
}

std::string check_grid_payload(const daf_msgs::GridInfo& info, std::size_t a, const char* a_name, std::size_t b,
                               const char* b_name) {
  if (auto r = validate_message(info); !r.empty()) return r;
  const std::size_t cells = std::size_t{info.width()} * info.height();
  if (a != cells) return sized(a_name, a, cells);
  if (b != cells) return sized(b_name, b, cells);
  return {};
}

}  // namespace

std::string validate_message(const daf_msgs::MessageHeader& m) {
  if (m.stamp_ns() < 0) return "header.stamp_ns is negative";
  if (m.frame_id().size() > 256) return "header.frame_id is longer than 256 characters";
  return {};
}

std::string validate_message(const daf_msgs::GridInfo& m) {
  if (!std::isfinite(m.resolution()) || m.resolution() <= 0) return "info.resolution must be a positive number";
  if (m.width() == 0 || m.height() == 0) return "info has an empty grid";
  if (m.width() > kMaxGridSide || m.height() > kMaxGridSide)
    return "info grid " + std::to_string(m.width()) + " x " + std::to_string(m.height()) + " exceeds " +
           std::to_string(kMaxGridSide);
  return first({check_finite("info.origin_x", m.origin_x()), check_finite("info.origin_y", m.origin_y()),
                check_finite("info.origin_yaw", m.origin_yaw())});
}

std::string validate_message(const daf_msgs::Pose2D& m) {
  return first({validate_message(m.header()), check_finite("x", m.x()), check_finite("y", m.y()),
                check_finite("yaw", m.yaw())});
}

std::string validate_message(const daf_msgs::BinauralAudio& m) {
  if (auto r = validate_message(m.header()); !r.empty()) return r;
  if (m.sample_rate() == 0 || m.sample_rate() > kMaxSampleRate)
    return "sample_rate " + std::to_string(m.sample_rate()) + " is out of range (1.." +
           std::to_string(kMaxSampleRate) + ")";
  if (m.channels() == 0 || m.channels() > kMaxAudioChannels)
    return "channels " + std::to_string(m.channels()) + " is out of range (1.." +
           std::to_string(kMaxAudioChannels) + ")";
  if (m.samples().size() % m.channels() != 0)
    return "samples has " + std::to_string(m.samples().size()) + " values, not a multiple of " +
           std::to_string(m.channels()) + " channels";
  if (!all_finite(m.samples())) return "samples contain NaN or infinity";
  if (m.listener_valid() && !(std::isfinite(m.listener_x()) && std::isfinite(m.listener_y()) && std::isfinite(m.listener_yaw())))
    return "the listener pose is not finite";
  return {};
}

std::string validate_message(const daf_msgs::RgbdFrame& m) {
  if (auto r = validate_message(m.header()); !r.empty()) return r;
  if (m.width() == 0 || m.height() == 0 || m.width() > kMaxImageSide || m.height() > kMaxImageSide)
    return "image size " + std::to_string(m.width()) + " x " + std::to_string(m.height()) + " is out of range";
  const std::size_t pixels = std::size_t{m.width()} * m.height();
  if (m.rgb().size() != 3 * pixels) return sized("rgb", m.rgb().size(), 3 * pixels);
  if (m.depth().size() != pixels) return sized("depth", m.depth().size(), pixels);
  if (!m.category().empty() && m.category().size() != pixels) return sized("category", m.category().size(), pixels);
  if (!m.instance().empty() && m.instance().size() != pixels) return sized("instance", m.instance().size(), pixels);
  if (!all_within(m.depth(), 0.0f, std::numeric_limits<float>::max())) return "depth contains NaN, infinite or negative values";
  const auto& k = m.intrinsics();
  if (!(k.fx() > 0) || !(k.fy() > 0) || !std::isfinite(k.fx()) || !std::isfinite(k.fy()) ||
      !std::isfinite(k.cx()) || !std::isfinite(k.cy()))
    return "intrinsics must be finite with positive focal lengths";
  const auto& p = m.camera_pose();
  for (const double v : {p.x(), p.y(), p.z(), p.qw(), p.qx(), p.qy(), p.qz()})
    if (!std::isfinite(v)) return "camera_pose is not finite";
  const double qn = p.qw() * p.qw() + p.qx() * p.qx() + p.qy() * p.qy() + p.qz() * p.qz();
  if (std::abs(qn - 1.0) > 1e-3) return "camera_pose quaternion is not unit length";
  return {};
}

std::string validate_message(const daf_msgs::OccupancyGrid& m) {
  if (auto r = validate_message(m.header()); !r.empty()) return r;
  if (auto r = check_grid_payload(m.info(), m.cells().size(), "cells", m.confidence().size(), "confidence");
      !r.empty())
    return r;
  for (const auto c : m.cells())
    if (c != 0 && c != 100 && c != 255) return "cells hold a value other than 0, 100 or 255";
  if (!all_finite(m.confidence())) return "confidence contains NaN or infinity";
  return {};
}

std::string validate_message(const daf_msgs::SemanticGrid& m) {
  if (auto r = validate_message(m.header()); !r.empty()) return r;
  if (auto r = check_grid_payload(m.info(), m.category().size(), "category", m.confidence().size(), "confidence");
      !r.empty())
    return r;
  for (const auto c : m.category())
    if (c != 255 && c >= m.num_categories()) return "category holds an index >= num_categories";
  if (!all_finite(m.confidence())) return "confidence contains NaN or infinity";
  return {};
}

std::string validate_message(const daf_msgs::ObjectCandidates& m) {
  if (auto r = validate_message(m.header()); !r.empty()) return r;
  for (const auto& c : m.candidates())
  {
    if (!std::isfinite(c.x()) || !std::isfinite(c.y()) || !std::isfinite(c.score()))
      return "a candidate has a non-finite position or score";
    if (c.category() >= c.category_prob().size()) return "a candidate's category is not one of the " + std::to_string(kNumCategories);
    for (const float p : c.category_prob())
      if (!std::isfinite(p) || p < 0 || p > 1) return "a candidate's category_prob holds a value outside [0, 1]";
  }
  return {};
}

std::string validate_message(const daf_msgs::LossMap& m) {
  if (auto r = validate_message(m.header()); !r.empty()) return r;
  if (auto r = check_grid_payload(m.info(), m.values().size(), "values", m.values().size(), "values"); !r.empty())
    return r;
  if (!all_finite(m.values())) return "values contain NaN or infinity";
  for (const auto& mn : m.minima())
    if (!std::isfinite(mn.x()) || !std::isfinite(mn.y()) || !std::isfinite(mn.value()))
      return "a minimum is not finite";
  if (m.probability().empty()) return {};  // no belief
  if (m.probability().size() != m.values().size()) return sized("probability", m.probability().size(), m.values().size());
  double sum = 0;
  for (const float p : m.probability()) {
    if (!std::isfinite(p) || p < 0) return "probability holds a negative or non-finite value";
    sum += p;
  }
  if (std::abs(sum - 1) > 1e-3) return "probability sums to " + std::to_string(sum) + ", not 1";
  return first({check_finite("belief_x", m.belief_x()), check_finite("belief_y", m.belief_y())});
}

std::string validate_message(const daf_msgs::SoundInference& m) {
  if (auto r = validate_message(m.header()); !r.empty()) return r;
  for (const float p : m.category_prob())
    if (!std::isfinite(p) || p < 0 || p > 1) return "category_prob holds a value outside [0, 1]";
  for (const float p : m.material_prob())
    if (!std::isfinite(p) || p < 0 || p > 1) return "material_prob holds a value outside [0, 1]";
  if (m.latent_mean().size() != m.latent_std().size())
    return sized("latent_std", m.latent_std().size(), m.latent_mean().size());
  if (!all_finite(m.latent_mean()) || !all_finite(m.latent_std())) return "latent contains NaN or infinity";
  return first({check_finite("ego_x", m.ego_x()), check_finite("ego_y", m.ego_y()),
                check_finite("global_x", m.global_x()), check_finite("global_y", m.global_y())});
}

std::string validate_message(const daf_msgs::AgentAction& m) {
  if (auto r = validate_message(m.header()); !r.empty()) return r;
  const auto a = static_cast<int>(m.action());
  if (a < static_cast<int>(daf_msgs::MOVE_FORWARD) || a > static_cast<int>(daf_msgs::TORSO_DOWN))
    return "action " + std::to_string(a) + " is not a known action";
  return {};
}

std::string validate_message(const daf_msgs::EpisodeStart& m) { return validate_message(m.header()); }

std::string validate_message(const daf_msgs::EpisodeStatus& m) {
  if (auto r = validate_message(m.header()); !r.empty()) return r;
  const auto& k = m.metrics();
  for (const double v : {k.spl(), k.sna(), k.spl_toolkit(), k.sna_toolkit(), k.path_length(), k.shortest_path(),
                         k.final_distance()})
    if (!std::isfinite(v)) return "metrics hold a non-finite value";
  return {};
}

std::string validate_message(const daf_msgs::ComponentHealth& m) {
  if (auto r = validate_message(m.header()); !r.empty()) return r;
  const auto s = static_cast<int>(m.state());
  if (s < static_cast<int>(daf_msgs::STARTING) || s > static_cast<int>(daf_msgs::STOPPING))
    return "state " + std::to_string(s) + " is not a known health state";
  return {};
}

std::string validate_message(const daf_msgs::Blob& m) { return validate_message(m.header()); }

std::string validate_message(const daf_msgs::PlainBlob& m) {
  if (m.size() > m.data().size()) return "size exceeds the payload capacity";
  return {};
}

}  // namespace daf::runtime
