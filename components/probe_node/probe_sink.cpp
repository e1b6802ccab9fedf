// daf_probe_sink: receives frames, poses and audio, checks that each stream
// arrives complete, in order and byte for byte as published, measures
// one-way latency from the header stamps, and writes a JSON report.
// Exits 0 when everything expected arrived intact, 1 otherwise.
#include <nlohmann/json.hpp>

#include <algorithm>

#include "daf/io/atomic_file.hpp"
#include "daf/runtime/component.hpp"
#include "probe_pattern.hpp"

namespace {

using namespace daf::runtime;

struct StreamCheck {
  std::uint32_t expected = 0;
  std::uint32_t received = 0;
  std::uint64_t bytes = 0;
  std::string first_error;
  std::vector<double> latency_us;
  std::int64_t first_ns = 0, last_ns = 0;

  bool done() const { return received >= expected; }
  bool ok() const { return received == expected && first_error.empty(); }
  nlohmann::json report() const {
    std::vector<double> l = latency_us;
    std::sort(l.begin(), l.end());
    auto pct = [&](double q) { return l.empty() ? 0.0 : l[static_cast<std::size_t>(q * (l.size() - 1))]; };
    const double secs = (last_ns - first_ns) * 1e-9;
    return {{"expected", expected}, {"received", received}, {"in_order_and_intact", ok()},
            {"error", first_error}, {"bytes", bytes},
            {"latency_us", {{"median", pct(0.5)}, {"p90", pct(0.9)}, {"max", pct(1.0)}}},
            {"rate_hz", secs > 0 ? (received - 1) / secs : 0.0}};
  }
};

class ProbeSink : public Component {
 public:
  ProbeSink(int argc, char** argv) : Component("probe_sink", argc, argv) {}

 private:
  void on_start() override {
    allow_config_keys({"frames", "poses", "audio", "report", "timeout", "profile"});
    const auto profile = config().get_or<std::string>("profile", "stream");
    frames_.expected = config().get_or<unsigned>("frames", 10);
    poses_.expected = config().get_or<unsigned>("poses", 100);
    audio_.expected = config().get_or<unsigned>("audio", 1);
    deadline_ = std::chrono::steady_clock::now() +
                std::chrono::milliseconds(static_cast<long>(1000 * config().get_or<double>("timeout", 120)));
    frames_in_ = input<daf_msgs::RgbdFrame>("frames", profile);
    poses_in_ = input<daf_msgs::Pose2D>("poses", profile);
    audio_in_ = input<daf_msgs::BinauralAudio>("audio", profile);
    frames_in_->on_message([this](const daf_msgs::RgbdFrame& m) {
      record(frames_, m, daf::probe::check_frame(m, frames_.received), m.rgb().size() + 4 * m.depth().size());
    });
    poses_in_->on_message([this](const daf_msgs::Pose2D& m) {
      record(poses_, m, daf::probe::check_pose(m, poses_.received), sizeof(double) * 3);
    });
    audio_in_->on_message([this](const daf_msgs::BinauralAudio& m) {
      record(audio_, m, daf::probe::check_audio(m, audio_.received), 4 * m.samples().size());
    });
    set_tick_period(std::chrono::milliseconds(50));
  }

  template <class M>
  void record(StreamCheck& s, const M& m, const std::string& error, std::size_t bytes) {
    const auto now = monotonic_ns();
    std::lock_guard<std::mutex> lock(mutex_);
    if (s.received == 0) s.first_ns = now;
    s.last_ns = now;
    if (!error.empty() && s.first_error.empty()) s.first_error = error;
    s.latency_us.push_back((now - m.header().stamp_ns()) * 1e-3);
    s.bytes += bytes;
    ++s.received;
  }

  void on_tick() override {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool all = frames_.done() && poses_.done() && audio_.done();
    if (!all && std::chrono::steady_clock::now() < deadline_) return;
    const bool ok = frames_.ok() && poses_.ok() && audio_.ok();
    const nlohmann::json report = {{"ok", ok}, {"frames", frames_.report()}, {"poses", poses_.report()},
                                   {"audio", audio_.report()}, {"timed_out", !all}};
    const auto path = config().get_or<std::string>("report", "");
    spdlog::info("{}", report.dump());
    try {
      if (!path.empty()) daf::io::write_file_atomically(path, report.dump(2) + "\n");
    } catch (const daf::io::IoError& e) {
      spdlog::error("{}: {}", name(), e.what());  // the report is in the log above
      return request_shutdown(2);
    }
    request_shutdown(ok ? 0 : 1);
  }

  std::mutex mutex_;
  StreamCheck frames_, poses_, audio_;
  std::chrono::steady_clock::time_point deadline_;
  std::unique_ptr<Subscriber<daf_msgs::RgbdFrame>> frames_in_;
  std::unique_ptr<Subscriber<daf_msgs::Pose2D>> poses_in_;
  std::unique_ptr<Subscriber<daf_msgs::BinauralAudio>> audio_in_;
};

}  // namespace

int main(int argc, char** argv) { return run_component<ProbeSink>(argc, argv); }
