// dafctl foxglove: the stack's topics over the Foxglove WebSocket protocol
// (foxglove_server.hpp), every topic as it is (CDR with its OMG IDL schema)
// and the views Foxglove's panels draw (foxglove_views.hpp), plus the web
// view (tools/web/) over HTTP on the same port. Topics are bridged as their
// writers appear; a message no view can convert is dropped and counted.
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <sys/resource.h>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "arg_lists.hpp"
#include "cdr_bytes.hpp"
#include "command_family.hpp"
#include "daf/idl_text.hpp"
#include "daf/io/atomic_file.hpp"
#include "daf/runtime/errors.hpp"
#include "daf/runtime/message_json.hpp"
#include "daf/runtime/message_types.hpp"
#include "dds_flags.hpp"
#include "foxglove_server.hpp"
#include "foxglove_views.hpp"
#include "topic_discovery.hpp"

namespace daf::web {
const std::map<std::string, std::string>& files();  // tools/web/, embedded at build time
}

namespace daf::dafctl {
namespace {

using namespace std::chrono;
using nlohmann::json;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::uint64_t wall_ns() { return static_cast<std::uint64_t>(duration_cast<nanoseconds>(system_clock::now().time_since_epoch()).count()); }

struct FoxgloveOptions {
  std::string bind = "127.0.0.1";
  double max_rate_hz = 30;          // per channel; 0: every message
  int nice = 10;                    // the bridge is an observer: the stack has the cores first
  int port = 8765;
  std::vector<std::string> topics;  // names or prefixes (ending in '/'); empty: every topic
  double duration_s = 0;            // 0: until SIGINT/SIGTERM
  std::size_t queue = 2;
  std::string stats;                // a JSON file of the counts at the end
};

// One view of a topic: a channel of its own and the conversion.
template <class T>
struct View {
  std::uint32_t channel;
  std::function<std::string(const T&)> convert;
};

// At most `rate` messages a second on a topic, in bursts of up to five: a
// token bucket, so a steady stream at the rate passes whole despite its
// jitter (with bursts of two, 4 of 597 frames of a 30 Hz camera were held
// back on a loaded machine). A viewer draws no faster, and a lockstep stack
// can step faster than that.
class Throttle {
 public:
  explicit Throttle(double rate) : rate_(rate) {}
  bool pass() {
    if (rate_ <= 0) return true;
    std::lock_guard<std::mutex> lock(m_);
    const auto now = steady_clock::now();
    tokens_ = std::min(kBurst, tokens_ + duration<double>(now - last_).count() * rate_);
    last_ = now;
    if (tokens_ < 1) return false;
    tokens_ -= 1;
    return true;
  }

 private:
  static constexpr double kBurst = 5;
  double rate_, tokens_ = kBurst;
  steady_clock::time_point last_ = steady_clock::now();
  std::mutex m_;
};

// A topic's channels, and its DDS reader while it is wanted: a latched
// topic always, any other only while a client is subscribed to one of its
// channels and for a few seconds after. A message is converted only for the
// channels someone is subscribed to; of a latched topic the last message is
// kept as it came, and converted for a channel when its first client
// subscribes. So a bridge with no one watching costs the stack next to nothing.
struct AnyBridge {
  virtual ~AnyBridge() = default;
  virtual void update() = 0;
};

template <class T>
class Bridge : public AnyBridge {
 public:
  static constexpr double kLinger = 5.0;  // seconds a reader outlives its last subscriber

  Bridge(foxglove::Server& server, std::vector<View<T>> views, bool latched, double max_rate_hz, std::atomic<std::uint64_t>& bad,
         std::atomic<std::uint64_t>& throttled, std::string topic)
      : server_(server), views_(std::move(views)), latched_(latched), throttle_(latched ? 0.0 : max_rate_hz), bad_(bad),
        throttled_(throttled), topic_(std::move(topic)) {}

  std::function<std::unique_ptr<runtime::Subscriber<T>>(std::function<void(const T&)>)> make;

  void update() override {
    const auto now = steady_clock::now();
    bool any = false;
    for (const auto& v : views_) {
      const bool on = server_.subscribed(v.channel);
      any = any || on;
      if (latched_ && on && !was_subscribed_[v.channel]) {  // its first client: the kept message
        std::optional<T> last;
        {
          std::lock_guard<std::mutex> lock(m_);
          last = last_;
        }
        if (last) send(v, *last, wall_ns());
      }
      was_subscribed_[v.channel] = on;
    }
    if (latched_ || any) last_wanted_ = now;
    const bool wanted = duration<double>(now - last_wanted_).count() < kLinger;
    if (wanted && !sub_) sub_ = make([this](const T& m) { on_message(m); });
    else if (!wanted && sub_) sub_.reset();
  }

  ~Bridge() override { sub_.reset(); }  // no callback runs after this

 private:
  void on_message(const T& m) {
    const auto t = wall_ns();
    if (latched_) {
      std::lock_guard<std::mutex> lock(m_);
      last_ = m;
    }
    if (std::none_of(views_.begin(), views_.end(), [&](const View<T>& v) { return server_.subscribed(v.channel); })) return;
    if (!throttle_.pass()) {
      ++throttled_;
      return;
    }
    for (const auto& v : views_)
      if (server_.subscribed(v.channel)) send(v, m, t);
  }

  void send(const View<T>& v, const T& m, std::uint64_t t) {
    try {
      server_.publish(v.channel, t, std::make_shared<const std::string>(v.convert(m)));
    } catch (const std::exception& e) {
      if (bad_++ < 10) std::cerr << "foxglove: dropped a message of " << topic_ << ": " << e.what() << "\n";
    }
  }

  foxglove::Server& server_;
  const std::vector<View<T>> views_;  // the topic's CDR first, then its Foxglove views
  const bool latched_;
  Throttle throttle_;
  std::atomic<std::uint64_t>& bad_;
  std::atomic<std::uint64_t>& throttled_;
  const std::string topic_;
  std::mutex m_;
  std::optional<T> last_;
  std::map<std::uint32_t, bool> was_subscribed_;  // the update thread's own
  steady_clock::time_point last_wanted_ = steady_clock::now() - hours(1);  // not wanted until a client says so
  std::unique_ptr<runtime::Subscriber<T>> sub_;
};

class Bridges {
 public:
  Bridges(foxglove::Server& server, runtime::Node& node, double max_rate_hz) : server_(server), node_(node), max_rate_hz_(max_rate_hz) {}

  // Bridges `topic` of DDS type `type`; false for a type unknown to dafctl.
  bool add(const std::string& topic, const TopicInfo& info) {
    bool known = false;
    runtime::for_each_message_type([&](auto tag, int) {
      using T = typename decltype(tag)::type;
      if (info.type != runtime::MessageTraits<T>::type_name) return;
      known = true;
      add_typed<T>(topic, profiles_for(info).first, info.latched);
    });
    return known;
  }

  std::uint64_t bad_messages() const { return bad_; }
  std::uint64_t throttled() const { return throttled_; }
  // Readers made or let go as clients subscribe and leave.
  void update() {
    for (const auto& b : bridges_) b->update();
  }
  std::size_t size() const { return bridges_.size(); }

  // Nothing is delivered once this returns.
  void clear() { bridges_.clear(); }

 private:
  template <class T>
  void add_typed(const std::string& topic, const std::string& profile, bool latched) {
    const std::string type = runtime::MessageTraits<T>::type_name;
    std::vector<View<T>> views = {{server_.add_channel({topic, "cdr", type, idl::flattened(), "omgidl", latched}), [](const T& m) {
                                     const auto cdr = to_cdr(m);
                                     return std::string(cdr.begin(), cdr.end());
                                   }}};
    for (auto& v : views_of<T>(topic, latched)) views.push_back(std::move(v));
    auto b = std::make_unique<Bridge<T>>(server_, std::move(views), latched, max_rate_hz_, bad_, throttled_, topic);
    b->make = [this, topic, profile](std::function<void(const T&)> f) {
      auto sub = node_.make_subscriber<T>("/" + topic, profile);
      sub->on_message(std::move(f));
      return sub;
    };
    b->update();
    bridges_.push_back(std::move(b));
  }

  std::uint32_t channel(const std::string& topic, const std::string& schema, bool latched) {
    return server_.add_channel({topic, "json", schema, foxglove::json_schema(schema), "jsonschema", latched});
  }
  std::uint32_t cdr_channel(const std::string& topic, const std::string& schema, bool latched) {
    return server_.add_channel({topic, "cdr", schema, foxglove::omgidl_schema(schema), "omgidl", latched});
  }

  // The Foxglove views of a topic of type T, each on "<topic>/<view>".
  template <class T>
  std::vector<View<T>> views_of(const std::string& topic, bool latched) {
    std::vector<View<T>> v;
    if constexpr (std::is_same_v<T, daf_msgs::RgbdFrame>) {
      v.push_back({cdr_channel(topic + "/image", "foxglove::RawImage", latched), [](const T& m) { return foxglove::raw_image(m); }});
      v.push_back({channel(topic + "/tf", "foxglove.FrameTransform", latched), [](const T& m) { return foxglove::camera_transform(m); }});
    } else if constexpr (std::is_same_v<T, daf_msgs::OccupancyGrid> || std::is_same_v<T, daf_msgs::SemanticGrid> ||
                         std::is_same_v<T, daf_msgs::LossMap>) {
      v.push_back({cdr_channel(topic + "/grid", "foxglove::Grid", latched), [](const T& m) { return foxglove::grid(m); }});
    } else if constexpr (std::is_same_v<T, daf_msgs::Pose2D>) {
      v.push_back({channel(topic + "/tf", "foxglove.FrameTransform", latched), [](const T& m) { return foxglove::frame_transform(m); }});
      auto path = std::make_shared<foxglove::PathView>();
      v.push_back({channel(topic + "/path", "foxglove.SceneUpdate", latched), [path](const T& m) { return path->add(m); }});
    } else if constexpr (std::is_same_v<T, daf_msgs::ObjectCandidates> || std::is_same_v<T, daf_msgs::SoundInference>) {
      v.push_back({channel(topic + "/scene", "foxglove.SceneUpdate", latched), [](const T& m) { return foxglove::scene(m); }});
    }
    // The small messages also as plain JSON, as topic echo shows them (the web view reads the episode's from these).
    if constexpr (std::is_same_v<T, daf_msgs::EpisodeStart> || std::is_same_v<T, daf_msgs::EpisodeStatus> ||
                  std::is_same_v<T, daf_msgs::AgentAction> || std::is_same_v<T, daf_msgs::SoundInference> ||
                  std::is_same_v<T, daf_msgs::ComponentHealth> || std::is_same_v<T, daf_msgs::Pose2D> ||
                  std::is_same_v<T, daf_msgs::ObjectCandidates>) {
      const std::string type = runtime::MessageTraits<T>::type_name;
      const auto schema = json{{"title", type}, {"type", "object"}, {"$comment", "as dafctl topic echo shows it"}}.dump();
      const auto id = server_.add_channel({topic + "/json", "json", type, schema, "jsonschema", latched});
      v.push_back({id, [](const T& m) { return runtime::to_json(m, {true}).dump(); }});
    }
    return v;
  }

  foxglove::Server& server_;
  runtime::Node& node_;
  std::vector<std::unique_ptr<AnyBridge>> bridges_;
  double max_rate_hz_;
  std::atomic<std::uint64_t> bad_{0}, throttled_{0};
};

bool wanted(const std::string& topic, const std::vector<std::string>& filters) {
  if (filters.empty()) return true;
  for (const auto& f : filters)
    if (topic == f || (!f.empty() && f.back() == '/' && topic.rfind(f, 0) == 0)) return true;
  return false;
}

bool is_loopback(const std::string& address) { return address == "127.0.0.1" || address == "::1" || address == "localhost"; }

int run_foxglove(const runtime::NodeOptions& options, FoxgloveOptions o, std::ostream& out) {
  g_stop = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (o.bind == "localhost") o.bind = "127.0.0.1";
  if (o.nice != 0 && setpriority(PRIO_PROCESS, 0, o.nice) != 0) out << "foxglove: cannot set the nice value " << o.nice << ": " << std::strerror(errno) << "\n";
  foxglove::ServerOptions so;
  so.bind = o.bind;
  so.port = o.port;
  so.queue_per_channel = o.queue;
  for (const auto& [name, content] : web::files()) so.http_files["/" + name] = content;
  foxglove::Server server(so);
  if (!is_loopback(o.bind))
    out << "foxglove: WARNING: listening on " << o.bind << ", not loopback: anyone who can reach this machine on port " << server.port()
        << " sees the stack's topics, camera included\n";
  TopicDiscovery discovery;
  runtime::NodeOptions node_options = options;
  node_options.name = "dafctl_foxglove";
  runtime::Node node(node_options, &discovery);
  Bridges bridges(server, node, o.max_rate_hz);
  // Scripts and tests wait for this line.
  out << "foxglove: serving ws://" << o.bind << ":" << server.port() << " (Foxglove WebSocket protocol) and the live view at http://"
      << o.bind << ":" << server.port() << "/" << std::endl;
  std::map<std::string, bool> seen;  // topic -> bridged (false: a type dafctl does not know)
  const auto t0 = steady_clock::now();
  while (!g_stop && (o.duration_s <= 0 || duration<double>(steady_clock::now() - t0).count() < o.duration_s)) {
    for (const auto& [topic, info] : discovery.topics()) {
      if (info.writers <= 0 || seen.count(topic) || !wanted(topic, o.topics)) continue;
      seen[topic] = bridges.add(topic, info);
      if (!seen[topic]) out << "foxglove: " << topic << " has type " << info.type << ", unknown to dafctl: not bridged\n";
    }
    bridges.update();
    std::this_thread::sleep_for(milliseconds(100));
  }
  const auto bridged = bridges.size();
  bridges.clear();
  const auto s = server.stats();
  const json stats = {{"topics", bridged}, {"connections", s.connections}, {"sent", s.sent}, {"dropped", s.dropped},
                      {"protocol_errors", s.protocol_errors}, {"http_requests", s.http_requests}, {"bad_messages", bridges.bad_messages()},
                      {"throttled", bridges.throttled()}, {"max_rate_hz", o.max_rate_hz}, {"nice", o.nice}};
  out << "foxglove: " << s.connections << " connections, " << s.sent << " messages sent, " << s.dropped << " dropped for slow clients, "
      << s.protocol_errors << " protocol errors, " << bridges.bad_messages() << " messages no view could convert, " << bridges.throttled()
      << " held back by --max-rate\n";
  if (!o.stats.empty()) io::write_file_atomically(o.stats, stats.dump(2) + "\n");
  return 0;
}

struct FoxgloveCommands final : CommandFamily {
  FoxgloveOptions o;
  std::string topics;
  void add(CLI::App& app, std::function<int()>& action) override {
    auto* c = app.add_subcommand("foxglove",
                                 "Serve the stack's topics to Foxglove or Lichtblick (Foxglove WebSocket protocol) and a live web view, on one port");
    c->add_option("--port", o.port, "TCP port (0: any free one; the line printed at start says which)")->capture_default_str();
    c->add_option("--bind", o.bind, "address to listen on; anything but loopback is said loudly")->capture_default_str();
    c->add_option("--topics", topics, "comma-separated topics, or prefixes ending in '/' (default: every topic)");
    c->add_option("--duration", o.duration_s, "seconds to serve (default: until SIGINT/SIGTERM)");
    c->add_option("--queue", o.queue, "messages queued per client and channel before the oldest is dropped")->capture_default_str()
        ->check(CLI::Range(1, 1000));
    c->add_option("--max-rate", o.max_rate_hz, "messages a second per topic at most (0: all; latched topics always pass)")
        ->capture_default_str()->check(CLI::NonNegativeNumber);
    c->add_option("--nice", o.nice, "the bridge's nice value: it yields the cores to the stack (0: as the shell's)")
        ->capture_default_str()->check(CLI::Range(-20, 19));
    c->add_option("--stats", o.stats, "write the counts (sent, dropped, protocol errors) to this JSON file at the end");
    c->callback([this, &action] {
      action = [this] {
        o.topics = dafctl::comma_list(topics);
        return run_foxglove(dafctl_node_options(), o, std::cout);
      };
    });
  }
};

}  // namespace

DAFCTL_COMMAND_FAMILY(FoxgloveCommands, 35)

}  // namespace daf::dafctl
