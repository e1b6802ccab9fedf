#include "daf/model/clip_check.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace daf::model {

void check_clip(const audio::Audio& a, const ClipLimits& lim) {
  auto fail = [](const std::string& what) { throw ClipError("sound rejected: " + what); };
  if (a.channels != 2) fail("needs 2 channels (binaural), got " + std::to_string(a.channels));
  if (a.sample_rate != lim.sample_rate)
    fail("sample rate " + std::to_string(a.sample_rate) + " Hz, the model needs " + std::to_string(lim.sample_rate));
  if (a.samples.size() % 2) fail("sample count " + std::to_string(a.samples.size()) + " is not a whole number of frames");
  if (a.frames() < lim.min_frames)
    fail(std::to_string(a.frames()) + " frames, shorter than one STFT frame (" + std::to_string(lim.min_frames) + ")");
  double energy = 0, peak = 0;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const float s = a.samples[i];
    if (!std::isfinite(s)) {
      std::ostringstream os;
      os << "sample " << i / 2 << " of channel " << i % 2 << " is " << s;
      fail(os.str());
    }
    energy += static_cast<double>(s) * s;
    peak = std::max(peak, static_cast<double>(std::fabs(s)));
  }
  const double rms = std::sqrt(energy / static_cast<double>(a.samples.size()));
  if (rms < lim.silence_rms) {
    std::ostringstream os;
    os << "silence (RMS " << rms << ", below " << lim.silence_rms << ")";
    fail(os.str());
  }
  std::size_t clipped = 0;
  for (const float s : a.samples) clipped += std::fabs(s) >= peak * (1 - 1e-6);
  const double frac = static_cast<double>(clipped) / static_cast<double>(a.samples.size());
  if (peak >= lim.clip_level && clipped > 2 && frac > lim.max_clipped_fraction) {
    std::ostringstream os;
    os << "clipped: " << clipped << " samples (" << 100 * frac << " %) flat at the peak " << peak;
    fail(os.str());
  }
}

}  // namespace daf::model
