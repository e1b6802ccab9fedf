#pragma once
// One Find-Fallen trial in a scene: the target object and its distractors,
// the agent's start pose, the drop, the fall, and the sound of it at the
// agent's ears.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <vector>

#include "daf/frames.hpp"
#include "daf/sim/fall.hpp"
#include "daf/sim/hrtf.hpp"
#include "daf/sim/object_catalog.hpp"
#include "daf/sim/room_impulse_response.hpp"

namespace daf::sim {

struct TrialConfig {
  double drop_min = 1.5, drop_max = 2.8;  // m (the benchmark's, Gan et al. 2022)
  double min_agent_distance = 2.0;        // m, from the drop place and from where the target rests
  double push_max = 0.3;                  // m/s, "a small random push"
  double listener_height = 1.5;           // m, the agent's head
  int distractors_min = 2, distractors_max = 7;
  double same_category_share = 0.3;       // of distractors from the target's own category
  double trim_start_s = 0.1;              // cut from the recording's start, as the benchmark did
  double silence_db = -60;                // the recording stops when the sound stays below this re its peak
  RirOptions rir;
};

using daf::AgentPose;  // daf/frames.hpp

struct PlacedObject {
  ObjectInstance object;
  Eigen::Vector2d position{0, 0};
};

struct Trial {
  std::uint64_t seed = 0;
  ObjectInstance target;
  AgentPose agent;
  Eigen::Vector2d drop{0, 0};
  double drop_height = 0;
  FallResult fall;
  std::vector<PlacedObject> distractors;

  Eigen::Vector2d rest() const { return fall.rest; }
  Eigen::Vector2d egocentric() const;  // where the target rests, agent frame
};

// Throws AcousticsError when the scene has no valid placement.
Trial sample_trial(const Scene& scene, const ObjectCatalog& catalog, std::uint64_t seed, const TrialConfig& config = {});

struct TrialSound {
  std::vector<float> interleaved;  // left, right
  int sample_rate = 44100;
  std::vector<double> impact_times_s;  // in the recording (after the trim)
};

TrialSound render_trial_sound(const Trial& trial, const Scene& scene, const ObjectCatalog& catalog, const Hrtf& hrtf,
                              const TrialConfig& config = {});

// What a dataset line or `dafctl sim impact --meta` records.
nlohmann::json trial_metadata(const Trial& trial, const Scene& scene, const ObjectCatalog& catalog,
                              const TrialSound& sound);

}  // namespace daf::sim
