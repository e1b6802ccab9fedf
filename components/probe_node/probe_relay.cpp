// daf_probe_relay: forwards frames, poses and audio from its inputs to its
// outputs unchanged: a middle hop that proves messages survive a process in
// between, and measures what one costs.
#include "daf/runtime/component.hpp"

namespace {

using namespace daf::runtime;

class ProbeRelay : public Component {
 public:
  ProbeRelay(int argc, char** argv) : Component("probe_relay", argc, argv) {}

 private:
  template <class T>
  struct Hop {
    std::unique_ptr<Publisher<T>> out;
    std::unique_ptr<Subscriber<T>> in;
  };

  void on_start() override {
    allow_config_keys({"profile", "subscribers", "wait_timeout"});
    const auto profile = config().get_or<std::string>("profile", "stream");
    // Outputs first, and inputs only once downstream is there: a volatile
    // stream would otherwise be forwarded into the void.
    frames_.out = output<daf_msgs::RgbdFrame>("frames_out", profile);
    poses_.out = output<daf_msgs::Pose2D>("poses_out", profile);
    audio_.out = output<daf_msgs::BinauralAudio>("audio_out", profile);
    const int subs = config().get_or<int>("subscribers", 1);
    const auto timeout = std::chrono::milliseconds(static_cast<long>(1000 * config().get_or<double>("wait_timeout", 30)));
    for (bool ok : {frames_.out->wait_for_subscribers(subs, timeout), poses_.out->wait_for_subscribers(subs, timeout),
                    audio_.out->wait_for_subscribers(subs, timeout)})
      if (!ok) report_error("downstream subscribers missing after the wait timeout");
    connect(frames_, "frames_in", profile);
    connect(poses_, "poses_in", profile);
    connect(audio_, "audio_in", profile);
  }

  template <class T>
  void connect(Hop<T>& hop, const std::string& role, const std::string& profile) {
    hop.in = input<T>(role, profile);
    hop.in->on_message([this, &hop](const T& m) {
      if (!hop.out->publish(m)) report_error("could not forward on '" + hop.out->topic_name() + "'");
    });
  }

  void on_stop() override {
    frames_.in.reset();
    poses_.in.reset();
    audio_.in.reset();
  }

  Hop<daf_msgs::RgbdFrame> frames_;
  Hop<daf_msgs::Pose2D> poses_;
  Hop<daf_msgs::BinauralAudio> audio_;
};

}  // namespace

int main(int argc, char** argv) { return run_component<ProbeRelay>(argc, argv); }
