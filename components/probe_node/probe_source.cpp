// daf_probe_source: publishes numbered frames, poses and audio clips whose
// contents are a function of their number (probe_pattern), to prove and
// measure transport through the stack.
#include "daf/runtime/component.hpp"
#include "probe_pattern.hpp"

namespace {

using namespace daf::runtime;

class ProbeSource : public Component {
 public:
  ProbeSource(int argc, char** argv) : Component("probe_source", argc, argv) {}

 private:
  void on_start() override {
    allow_config_keys({"frames", "frame_width", "frame_height", "poses", "audio", "audio_frames", "rate_hz",
                           "subscribers", "wait_timeout", "start_delay", "profile"});
    const auto profile = config().get_or<std::string>("profile", "stream");
    frames_ = output<daf_msgs::RgbdFrame>("frames", profile);
    poses_ = output<daf_msgs::Pose2D>("poses", profile);
    audio_ = output<daf_msgs::BinauralAudio>("audio", profile);
    worker_ = std::thread([this] { publish_all(); });
  }

  void on_stop() override {
    if (worker_.joinable()) worker_.join();
  }

  template <class Pub>
  bool wait_ready(Pub& pub, int subscribers, int count) {
    if (count == 0) return true;
    const auto timeout = std::chrono::milliseconds(static_cast<long>(1000 * config().get_or<double>("wait_timeout", 30)));
    if (pub.wait_for_subscribers(subscribers, timeout)) return true;
    report_error("no subscriber on '" + pub.topic_name() + "' after the wait timeout");
    return false;
  }

  void publish_all() {
    const auto n_frames = config().get_or<unsigned>("frames", 10);
    const auto n_poses = config().get_or<unsigned>("poses", 100);
    const auto n_audio = config().get_or<unsigned>("audio", 1);
    const auto w = config().get_or<unsigned>("frame_width", 400);
    const auto h = config().get_or<unsigned>("frame_height", 400);
    const auto audio_frames = config().get_or<unsigned>("audio_frames", 88200);
    const double rate = config().get_or<double>("rate_hz", 0.0);
    const int subs = config().get_or<int>("subscribers", 1);
    if (!wait_ready(*frames_, subs, n_frames) || !wait_ready(*poses_, subs, n_poses) ||
        !wait_ready(*audio_, subs, n_audio)) {
      request_shutdown(1);
      return;
    }
    // A writer sees a reader before the reader sees the writer; a reader of
    // another vendor may ignore what arrives in between (Cyclone does), so
    // give discovery this long to settle on both sides.
    std::this_thread::sleep_for(std::chrono::duration<double>(config().get_or<double>("start_delay", 0.0)));
    const auto period = rate > 0 ? std::chrono::nanoseconds(static_cast<long>(1e9 / rate)) : std::chrono::nanoseconds(0);
    auto next = std::chrono::steady_clock::now();
    const unsigned total = std::max({n_frames, n_poses, n_audio});
    unsigned sent_frames = 0, sent_poses = 0, sent_audio = 0;
    // Spread every kind evenly over the run so all streams are in flight at
    // once and finish together; rate_hz paces the most numerous kind.
    for (unsigned i = 1; i <= total && !shutdown_requested(); ++i) {
      for (; sent_audio < std::uint64_t{n_audio} * i / total; ++sent_audio) send(*audio_, daf::probe::make_audio(sent_audio, audio_frames));
      for (; sent_frames < std::uint64_t{n_frames} * i / total; ++sent_frames) send(*frames_, daf::probe::make_frame(sent_frames, w, h));
      for (; sent_poses < std::uint64_t{n_poses} * i / total; ++sent_poses) send(*poses_, daf::probe::make_pose(sent_poses));
      if (period.count() > 0) {
        next += period;
        std::this_thread::sleep_until(next);
      }
    }
    frames_->wait_for_acknowledgments(std::chrono::seconds(30));
    poses_->wait_for_acknowledgments(std::chrono::seconds(30));
    audio_->wait_for_acknowledgments(std::chrono::seconds(30));
    spdlog::info("published {} frames ({}x{}), {} poses, {} audio clips", sent_frames, w, h, sent_poses, sent_audio);
  }

  template <class Pub, class Msg>
  void send(Pub& pub, Msg msg) {
    msg.header().stamp_ns(monotonic_ns());
    if (!pub.publish(msg)) report_error("could not publish on '" + pub.topic_name() + "' (history full)");
  }

  std::unique_ptr<Publisher<daf_msgs::RgbdFrame>> frames_;
  std::unique_ptr<Publisher<daf_msgs::Pose2D>> poses_;
  std::unique_ptr<Publisher<daf_msgs::BinauralAudio>> audio_;
  std::thread worker_;
};

}  // namespace

int main(int argc, char** argv) { return run_component<ProbeSource>(argc, argv); }
