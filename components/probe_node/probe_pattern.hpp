#pragma once
// Deterministic message contents for transport tests: the n-th message of
// each kind is a pure function of n, so a receiver (ours or another vendor's)
// can check every byte of what arrived.
#include <cstdint>

#include "daf/runtime/messages.hpp"

namespace daf::probe {

daf_msgs::RgbdFrame make_frame(std::uint32_t n, std::uint32_t width, std::uint32_t height);
daf_msgs::Pose2D make_pose(std::uint32_t n);
daf_msgs::BinauralAudio make_audio(std::uint32_t n, std::uint32_t frames);

// The audio sample the C interop peer uses too (exact in float32).
inline float audio_sample(std::uint32_t n, std::uint32_t i) {
  return static_cast<float>((n * 7919u + i) % 65536u) / 65536.0f - 0.5f;
}

// "" when `m` is exactly the n-th message, else what differs.
std::string check_frame(const daf_msgs::RgbdFrame& m, std::uint32_t n);
std::string check_pose(const daf_msgs::Pose2D& m, std::uint32_t n);
std::string check_audio(const daf_msgs::BinauralAudio& m, std::uint32_t n);

}  // namespace daf::probe
