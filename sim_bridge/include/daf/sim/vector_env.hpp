#pragma once
// N Find-Fallen episodes stepped together, for training learning agents
// (no DDS). Each environment k is an Episode of its own: after reset(s) it
// plays episodes 0, 1, 2, ... of the seed vector_env_seed(s, k), exactly as
// a single Episode with that seed and those indices would (same room, fall,
// sound, views and reward for the same actions), whatever N and the thread
// count. The environments are stepped on one persistent WorkerPool, each on
// one thread.
//
// Autoreset, same step: when an action ends environment k's episode, its
// result and last observation are kept as the "final" ones, the next
// episode starts at once, and the observation written for k is the new
// episode's first (reset_mask()[k] = 1). reward, terminated and truncated
// are those of the action that ended the old episode.
//
// Observations are written into buffers allocated once, environment-major
// and contiguous, which Python wraps without a copy: rgb N x H x W x 3
// (uint8), depth N x H x W (float32, m, 0 = no return), pose N x 3 (x, y,
// yaw; float64), camera height N (float32, m), and the episode's binaural
// sound N x max_audio_frames x 2 (float32, 44.1 kHz, heard at the start
// pose), written at each reset, zero-padded, its length in audio_frames.
// With labels, the category and instance images too (ground truth: not for
// an agent under evaluation).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "daf/sim/episode.hpp"
#include "daf/sim/worker_pool.hpp"

namespace daf::sim {

constexpr std::size_t kMaxVectorEnvs = 256;
// Image sides the vector environment renders: the learning sizes and the
// benchmark's camera (the stack's default), and 256.
constexpr int kVectorEnvResolutions[] = {64, 128, 256, 300};

// The seed environment k of a vector environment seeded `seed` plays.
std::uint64_t vector_env_seed(std::uint64_t seed, std::size_t k);

struct VectorEnvConfig {
  EpisodeConfig episode;  // its camera's width x height is the resolution (square)
  std::size_t envs = 8;
  int threads = 2;        // of the pool, the caller's included
  bool labels = false;
  // A sound longer than this is refused (the step throws, naming it), not
  // cut. Bounded by its parts: a fall's impacts, each impact's 2 s at most,
  // the 3 s room response; the longest of 2000 trial sounds was 5.08 s.
  std::size_t max_audio_frames = 10 * 44100;
  // Called on the pool's thread right after environment k starts an episode
  // (at reset() and at every autoreset), before its observation is written:
  // the seam for work done once per episode, such as the DAF's inference of
  // its sound into the caller's own buffers. Calls for different k may run
  // at once; an exception fails the step or reset that made the call.
  std::function<void(std::size_t k, const Episode& episode)> on_episode_start;
  // Throws std::invalid_argument naming the first setting out of range.
  void validate() const;
};

class VectorEnv {
 public:
  VectorEnv(const EpisodeWorld& world, const VectorEnvConfig& config);

  // Every environment to episode 0 of its seed.
  void reset(std::uint64_t seed);
  // One action per environment (0..3, action_name's order). Checks them all
  // first: std::invalid_argument naming the first bad one, nothing stepped.
  // std::logic_error before reset().
  void step(const std::int64_t* actions, std::size_t count);

  std::size_t size() const { return config_.envs; }
  int width() const { return config_.episode.camera.width; }
  int height() const { return config_.episode.camera.height; }
  const VectorEnvConfig& config() const { return config_; }
  const Episode& episode(std::size_t k) const { return *episodes_.at(k); }
  std::uint64_t seed() const { return seed_; }

  struct Buffers {
    std::vector<std::uint8_t> rgb, category, terminated, truncated, reset_mask;
    std::vector<float> depth, camera_height, reward, audio;
    std::vector<std::uint16_t> instance;
    std::vector<double> pose;
    std::vector<std::int32_t> audio_frames, episode_step, index;
    std::vector<std::uint64_t> episode_id;
    // The step's outcome per environment (the ended episode's, at a reset).
    std::vector<std::uint8_t> collided, torso_limit, claim, claim_succeeded;
  };
  const Buffers& buffers() const { return buf_; }

  // The last episode environment k ended, and its last observation (valid
  // when reset_mask()[k] after a step).
  struct Final {
    EpisodeResult result;
    std::uint64_t episode_id = 0;
    std::vector<std::uint8_t> rgb;
    std::vector<float> depth;
    double pose[3] = {0, 0, 0};
    float camera_height = 0;
  };
  const Final& final_of(std::size_t k) const { return finals_.at(k); }

 private:
  void step_one(std::size_t k, std::int64_t action);
  bool may_end(std::size_t k, std::int64_t action) const;
  void start_episode(std::size_t k);  // its sound, then the hook
  void write_observation(std::size_t k);
  void write_sound(std::size_t k);
  void keep_final(std::size_t k);

  const EpisodeWorld* world_;
  VectorEnvConfig config_;
  WorkerPool pool_;
  std::uint64_t seed_ = 0;
  std::vector<std::unique_ptr<Episode>> episodes_;
  std::vector<Final> finals_;
  std::vector<std::size_t> order_;  // of the step's tasks
  Buffers buf_;
};

}  // namespace daf::sim
