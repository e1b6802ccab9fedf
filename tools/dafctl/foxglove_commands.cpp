// dafctl foxglove: the stack's topics over the Foxglove WebSocket protocol
// (foxglove_server.hpp), every topic as it is (CDR with its OMG IDL schema)
// and the views Foxglove's panels draw (foxglove_views.hpp), plus the web
// view (tools/web/) over HTTP on the same port. Topics are bridged as their
// writers appear; a message no view can convert is dropped and counted.
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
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

struct AnyBridge {
  virtual ~AnyBridge() = default;
};

template <class T>
struct Bridge : AnyBridge {
  std::unique_ptr<runtime::Subscriber<T>> sub;
};

class Bridges {
 public:
  Bridges(foxglove::Server& server, runtime::Node& node) : server_(server), node_(node) {}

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
  std::size_t size() const { return bridges_.size(); }

  // Nothing is delivered once this returns.
  void clear() { bridges_.clear(); }

 private:
  template <class T>
  void add_typed(const std::string& topic, const std::string& profile, bool latched) {
    const std::string type = runtime::MessageTraits<T>::type_name;
    latched_ = latched;
    const auto raw = server_.add_channel({topic, "cdr", type, idl::flattened(), "omgidl", latched});
    auto views = std::make_shared<std::vector<View<T>>>(views_of<T>(topic));
    auto b = std::make_unique<Bridge<T>>();
    b->sub = node_.make_subscriber<T>("/" + topic, profile);
    // A latched topic's messages are kept for later subscribers, so they are converted even for no one.
    b->sub->on_message([this, raw, views, topic, latched](const T& m) {
      const auto t = wall_ns();
      if (latched || server_.subscribed(raw)) {
        const auto cdr = to_cdr(m);
        server_.publish(raw, t, std::make_shared<const std::string>(cdr.begin(), cdr.end()));
      }
      for (const auto& v : *views) {
        if (!latched && !server_.subscribed(v.channel)) continue;
        try {
          server_.publish(v.channel, t, std::make_shared<const std::string>(v.convert(m)));
        } catch (const std::exception& e) {
          if (bad_++ < 10) std::cerr << "foxglove: dropped a message of " << topic << ": " << e.what() << "\n";
        }
      }
    });
    bridges_.push_back(std::move(b));
  }

  std::uint32_t channel(const std::string& topic, const std::string& schema) {
    return server_.add_channel({topic, "json", schema, foxglove::json_schema(schema), "jsonschema", latched_});
  }

  // The Foxglove views of a topic of type T, each on "<topic>/<view>".
  template <class T>
  std::vector<View<T>> views_of(const std::string& topic) {
    std::vector<View<T>> v;
    if constexpr (std::is_same_v<T, daf_msgs::RgbdFrame>) {
      v.push_back({channel(topic + "/image", "foxglove.RawImage"), [](const T& m) { return foxglove::raw_image(m); }});
      v.push_back({channel(topic + "/tf", "foxglove.FrameTransform"), [](const T& m) { return foxglove::camera_transform(m); }});
    } else if constexpr (std::is_same_v<T, daf_msgs::OccupancyGrid> || std::is_same_v<T, daf_msgs::SemanticGrid> ||
                         std::is_same_v<T, daf_msgs::LossMap>) {
      v.push_back({channel(topic + "/grid", "foxglove.Grid"), [](const T& m) { return foxglove::grid(m); }});
    } else if constexpr (std::is_same_v<T, daf_msgs::Pose2D>) {
      v.push_back({channel(topic + "/tf", "foxglove.FrameTransform"), [](const T& m) { return foxglove::frame_transform(m); }});
      auto path = std::make_shared<foxglove::PathView>();
      v.push_back({channel(topic + "/path", "foxglove.SceneUpdate"), [path](const T& m) { return path->add(m); }});
    } else if constexpr (std::is_same_v<T, daf_msgs::ObjectCandidates> || std::is_same_v<T, daf_msgs::SoundInference>) {
      v.push_back({channel(topic + "/scene", "foxglove.SceneUpdate"), [](const T& m) { return foxglove::scene(m); }});
    }
    // The small messages also as plain JSON, as topic echo shows them (the web view reads the episode's from these).
    if constexpr (std::is_same_v<T, daf_msgs::EpisodeStart> || std::is_same_v<T, daf_msgs::EpisodeStatus> ||
                  std::is_same_v<T, daf_msgs::AgentAction> || std::is_same_v<T, daf_msgs::SoundInference> ||
                  std::is_same_v<T, daf_msgs::ComponentHealth> || std::is_same_v<T, daf_msgs::Pose2D> ||
                  std::is_same_v<T, daf_msgs::ObjectCandidates>) {
      const std::string type = runtime::MessageTraits<T>::type_name;
      const auto schema = json{{"title", type}, {"type", "object"}, {"$comment", "as dafctl topic echo shows it"}}.dump();
      const auto id = server_.add_channel({topic + "/json", "json", type, schema, "jsonschema", latched_});
      v.push_back({id, [](const T& m) { return runtime::to_json(m, {true}).dump(); }});
    }
    return v;
  }

  foxglove::Server& server_;
  runtime::Node& node_;
  std::vector<std::unique_ptr<AnyBridge>> bridges_;
  std::atomic<std::uint64_t> bad_{0};
  bool latched_ = false;  // of the topic whose channels are being added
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
  Bridges bridges(server, node);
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
    std::this_thread::sleep_for(milliseconds(100));
  }
  const auto bridged = bridges.size();
  bridges.clear();
  const auto s = server.stats();
  const json stats = {{"topics", bridged}, {"connections", s.connections}, {"sent", s.sent}, {"dropped", s.dropped},
                      {"protocol_errors", s.protocol_errors}, {"http_requests", s.http_requests}, {"bad_messages", bridges.bad_messages()}};
  out << "foxglove: " << s.connections << " connections, " << s.sent << " messages sent, " << s.dropped << " dropped for slow clients, "
      << s.protocol_errors << " protocol errors, " << bridges.bad_messages() << " messages no view could convert\n";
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
