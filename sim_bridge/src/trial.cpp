#include "daf/sim/trial.hpp"

#include <algorithm>
#include <cmath>

#include "daf/frames.hpp"
#include "daf/sim/binaural_rir.hpp"
#include "daf/sim/convolution.hpp"
#include "daf/sim/impact_synthesis.hpp"

namespace daf::sim {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

Eigen::Vector2d free_point(const Scene& s, double clearance, std::mt19937_64& rng) {
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d p(uniform(rng, 0, s.room.size.x()), uniform(rng, 0, s.room.size.y()));
    if (s.is_free(p, clearance)) return p;
  }
  throw AcousticsError(s.id + ": no free floor left for an object or the agent");
}

}  // namespace

Eigen::Vector2d Trial::egocentric() const { return world_to_ego(fall.rest, {agent.x, agent.y}, agent.yaw); }

Trial sample_trial(const Scene& scene, const ObjectCatalog& catalog, std::uint64_t seed, const TrialConfig& c) {
  std::mt19937_64 rng(seed);
  Trial t;
  t.seed = seed;
  t.target = catalog.sample(std::uniform_int_distribution<int>(0, kNumCategories - 1)(rng), rng);
  const auto& mat = catalog.material(t.target.material);
  const double restitution = mat.restitution * catalog.floor(scene.floor_material).hardness;
  const double radius = 0.5 * std::max(t.target.extent.y(), 0.02);
  for (int attempt = 0; attempt < 200; ++attempt) {
    t.drop = free_point(scene, 0.3, rng);
    t.drop_height = uniform(rng, c.drop_min, c.drop_max);
    const double angle = uniform(rng, -M_PI, M_PI), speed = uniform(rng, 0, c.push_max);
    FallParams p;
    p.drop = t.drop;
    p.height = t.drop_height;
    p.push = {speed * std::cos(angle), speed * std::sin(angle)};
    p.restitution = restitution;
    p.object_radius = radius;
    t.fall = simulate_fall(scene, p);
    bool placed = false;
    for (int k = 0; k < 200 && !placed; ++k) {
      const auto a = free_point(scene, 0.35, rng);
      if ((a - t.drop).norm() < c.min_agent_distance || (a - t.fall.rest).norm() < c.min_agent_distance) continue;
      t.agent = {a.x(), a.y(), uniform(rng, -M_PI, M_PI)};
      placed = true;
    }
    if (placed) break;
    if (attempt == 199) throw AcousticsError(scene.id + ": no agent pose at least " + std::to_string(c.min_agent_distance) + " m from a drop");
  }
  const int n = std::uniform_int_distribution<int>(c.distractors_min, c.distractors_max)(rng);
  for (int i = 0; i < n; ++i) {
    const bool same = uniform(rng, 0, 1) < c.same_category_share;
    const int category = same ? t.target.category : std::uniform_int_distribution<int>(0, kNumCategories - 1)(rng);
    PlacedObject d{catalog.sample(category, rng), {}};
    do d.position = free_point(scene, 0.2, rng);
    while ((d.position - t.fall.rest).norm() < 0.3);
    t.distractors.push_back(d);
  }
  return t;
}

TrialSound render_trial_sound(const Trial& trial, const Scene& scene, const ObjectCatalog& catalog, const Hrtf& hrtf,
                              const TrialConfig& c) {
  const double fs = c.rir.sample_rate;
  const auto& mat = catalog.material(trial.target.material);
  const auto& floor = catalog.floor(scene.floor_material);
  const auto& object_modes = cached_mode_table(trial.target.material, trial.target.size_bucket);
  const auto& floor_modes = cached_mode_table(floor.modes, floor.bucket);
  std::mt19937_64 rng(trial.seed ^ 0xA5A5A5A5A5A5A5A5ull);
  ImpactOptions io;
  io.sample_rate = fs;
  io.mass_kg = trial.target.mass;
  io.resonance = mat.resonance;
  // The source: each impact's modal sound at its time, its level the
  // material's amp scaled by the normal speed over the first impact's,
  // later impacts +-2 dB.
  // This thread's buffers for the source, the room response and the ears,
  // reused from trial to trial: fresh ones cost more in page faults than
  // the arithmetic that fills them.
  thread_local std::vector<double> source;
  thread_local BinauralRir rir;
  thread_local std::vector<std::vector<double>> ears;
  source.clear();
  const auto& impacts = trial.fall.impacts;
  for (std::size_t i = 0; i < impacts.size(); ++i) {
    const auto sound = synthesize_impact(object_modes, floor_modes, io, rng);
    double gain = mat.amp * impacts[i].normal_speed / impacts.front().normal_speed;
    if (i > 0) gain *= std::pow(10.0, uniform(rng, -2, 2) / 20);
    const auto start = static_cast<std::size_t>(std::lround(impacts[i].time_s * fs));
    if (source.size() < start + sound.samples.size()) source.resize(start + sound.samples.size(), 0.0);
    for (std::size_t k = 0; k < sound.samples.size(); ++k) source[start + k] += gain * sound.samples[k];
  }
  // One room response from the first impact (the bounces stay within a few
  // tens of centimetres) to the agent's head.
  const Eigen::Vector3d src(impacts.front().position.x(), impacts.front().position.y(),
                            std::max(0.5 * trial.target.extent.z(), 0.01));
  const Eigen::Vector3d lis(trial.agent.x, trial.agent.y, c.listener_height);
  RirOptions ro = c.rir;
  ro.seed = trial.seed;
  binaural_room_impulse_response(scene.room, src, lis, trial.agent.yaw, hrtf, ro, rir);
  fft_convolve_many(source, {&rir.left, &rir.right}, ears);
  auto& left = ears[0];
  auto& right = ears[1];
  // The recording: trimmed at the start, and stopping when the sound stops.
  const auto trim = static_cast<std::size_t>(std::lround(c.trim_start_s * fs));
  double peak = 0;
  for (std::size_t i = 0; i < left.size(); ++i) peak = std::max({peak, std::abs(left[i]), std::abs(right[i])});
  const double floor_level = peak * std::pow(10.0, c.silence_db / 20);
  std::size_t end = left.size();
  while (end > trim + 1 && std::abs(left[end - 1]) < floor_level && std::abs(right[end - 1]) < floor_level) --end;
  TrialSound out;
  out.sample_rate = static_cast<int>(fs);
  out.interleaved.reserve(2 * (end - trim));
  for (std::size_t i = trim; i < end; ++i) {
    out.interleaved.push_back(static_cast<float>(left[i]));
    out.interleaved.push_back(static_cast<float>(right[i]));
  }
  for (const auto& imp : impacts) out.impact_times_s.push_back(imp.time_s - c.trim_start_s);
  return out;
}

nlohmann::json trial_metadata(const Trial& t, const Scene& s, const ObjectCatalog& catalog, const TrialSound& sound) {
  using nlohmann::json;
  json impacts = json::array();
  for (std::size_t i = 0; i < t.fall.impacts.size(); ++i)
    impacts.push_back({{"time_s", sound.impact_times_s[i]}, {"normal_speed", t.fall.impacts[i].normal_speed},
                       {"x", t.fall.impacts[i].position.x()}, {"y", t.fall.impacts[i].position.y()}});
  json distractors = json::array();
  for (const auto& d : t.distractors)
    distractors.push_back({{"category", d.object.category}, {"category_name", catalog.categories[static_cast<std::size_t>(d.object.category)].name},
                           {"material", d.object.material}, {"size", d.object.size}, {"x", d.position.x()}, {"y", d.position.y()}});
  const auto ego = t.egocentric();
  return {{"seed", t.seed},
          {"room", {{"id", s.id}, {"family", s.family}, {"index", s.index},
                    {"size", {s.room.size.x(), s.room.size.y(), s.room.size.z()}},
                    {"floor", s.floor_material}, {"walls", s.wall_material}, {"ceiling", s.ceiling_material}}},
          {"category", t.target.category},
          {"category_name", catalog.categories[static_cast<std::size_t>(t.target.category)].name},
          {"material", t.target.material},
          {"material_index", material_index(t.target.material)},
          {"size", t.target.size},
          {"mass", t.target.mass},
          {"global_position", {t.fall.rest.x(), t.fall.rest.y()}},
          {"egocentric_position", {ego.x(), ego.y()}},
          {"agent", {{"x", t.agent.x}, {"y", t.agent.y}, {"yaw", t.agent.yaw}}},
          {"drop", {{"x", t.drop.x()}, {"y", t.drop.y()}, {"height", t.drop_height}}},
          {"impacts", impacts},
          {"distractors", distractors},
          {"sample_rate", sound.sample_rate},
          {"duration_s", static_cast<double>(sound.interleaved.size() / 2) / sound.sample_rate}};
}

}  // namespace daf::sim
