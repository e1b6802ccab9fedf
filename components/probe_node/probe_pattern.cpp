#include "probe_pattern.hpp"

#include <string>

namespace daf::probe {

daf_msgs::RgbdFrame make_frame(std::uint32_t n, std::uint32_t width, std::uint32_t height) {
  daf_msgs::RgbdFrame f;
  f.header().seq(n);
  f.header().frame_id("probe_camera");
  f.width(width);
  f.height(height);
  f.intrinsics().fx(width / 2.0);
  f.intrinsics().fy(width / 2.0);
  f.intrinsics().cx(width / 2.0);
  f.intrinsics().cy(height / 2.0);
  f.camera_pose().qw(1.0);
  const std::size_t pixels = std::size_t{width} * height;
  f.rgb().resize(3 * pixels);
  for (std::size_t i = 0; i < f.rgb().size(); ++i) f.rgb()[i] = static_cast<std::uint8_t>(n * 131u + i * 7u);
  f.depth().resize(pixels);
  for (std::size_t i = 0; i < pixels; ++i) f.depth()[i] = static_cast<float>((n + i) % 4096u) * 0.001f;
  return f;
}

daf_msgs::Pose2D make_pose(std::uint32_t n) {
  daf_msgs::Pose2D p;
  p.header().seq(n);
  p.header().frame_id("world");
  p.x(n * 0.25);
  p.y(-0.5 * n);
  p.yaw(static_cast<double>(n % 12) * 0.5);
  return p;
}

daf_msgs::BinauralAudio make_audio(std::uint32_t n, std::uint32_t frames) {
  daf_msgs::BinauralAudio a;
  a.header().seq(n);
  a.header().frame_id("probe_head");
  a.sample_rate(44100);
  a.channels(2);
  a.samples().resize(2 * std::size_t{frames});
  for (std::uint32_t i = 0; i < a.samples().size(); ++i) a.samples()[i] = audio_sample(n, i);
  return a;
}

std::string check_frame(const daf_msgs::RgbdFrame& m, std::uint32_t n) {
  if (m.header().seq() != n) return "frame seq " + std::to_string(m.header().seq()) + ", expected " + std::to_string(n);
  const auto expected = make_frame(n, m.width(), m.height());
  if (m.rgb() != expected.rgb()) return "frame " + std::to_string(n) + ": rgb bytes differ";
  if (m.depth() != expected.depth()) return "frame " + std::to_string(n) + ": depth values differ";
  return {};
}

std::string check_pose(const daf_msgs::Pose2D& m, std::uint32_t n) {
  if (m.header().seq() != n) return "pose seq " + std::to_string(m.header().seq()) + ", expected " + std::to_string(n);
  const auto e = make_pose(n);
  if (m.x() != e.x() || m.y() != e.y() || m.yaw() != e.yaw()) return "pose " + std::to_string(n) + " differs";
  return {};
}

std::string check_audio(const daf_msgs::BinauralAudio& m, std::uint32_t n) {
  if (m.header().seq() != n) return "audio seq " + std::to_string(m.header().seq()) + ", expected " + std::to_string(n);
  const auto e = make_audio(n, static_cast<std::uint32_t>(m.samples().size() / 2));
  if (m.samples() != e.samples() || m.sample_rate() != e.sample_rate() || m.channels() != e.channels())
    return "audio " + std::to_string(n) + " differs";
  return {};
}

}  // namespace daf::probe
