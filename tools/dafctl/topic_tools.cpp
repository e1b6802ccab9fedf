#include "topic_tools.hpp"

#include "daf/runtime/message_types.hpp"
#include "topic_discovery.hpp"

#include <atomic>
#include <cmath>
#include <csignal>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "daf/runtime/errors.hpp"
#include "daf/runtime/message_json.hpp"

namespace daf::dafctl {
namespace {

using namespace std::chrono;
using eprosima::fastdds::dds::DomainParticipant;
using eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;

std::atomic<bool> g_interrupted{false};
void on_sigint(int) { g_interrupted = true; }

// A live subscription of any known type, handing each message on as JSON.
struct AnySubscription {
  virtual ~AnySubscription() = default;
};

template <class T>
struct TypedSubscription : AnySubscription {
  std::unique_ptr<runtime::Subscriber<T>> sub;
};

using JsonSink = std::function<void(const nlohmann::json&)>;
using Factory = std::function<std::unique_ptr<AnySubscription>(runtime::Node&, const std::string&, const std::string&,
                                                               const runtime::JsonOptions&, JsonSink)>;

template <class T>
Factory factory() {
  return [](runtime::Node& node, const std::string& topic, const std::string& profile, const runtime::JsonOptions& o,
            JsonSink sink) {
    auto s = std::make_unique<TypedSubscription<T>>();
    s->sub = node.make_subscriber<T>("/" + topic, profile);
    s->sub->on_message([o, sink](const T& m) { sink(runtime::to_json(m, o)); });
    return std::unique_ptr<AnySubscription>(std::move(s));
  };
}

const std::map<std::string, Factory>& known_types() {
  static const std::map<std::string, Factory> types = [] {
    std::map<std::string, Factory> m;
    runtime::for_each_message_type([&](auto tag, int) {
      using T = typename decltype(tag)::type;
      m[runtime::MessageTraits<T>::type_name] = factory<T>();
    });
    return m;
  }();
  return types;
}

runtime::NodeOptions tool_options(runtime::NodeOptions o) {
  o.name = "dafctl";
  return o;
}

// Subscribes to `topic` once a writer shows its type. An observer must not
// slow the stack down: best effort, except for latched topics whose last
// sample only a reliable transient-local reader gets.
std::unique_ptr<AnySubscription> subscribe_any(runtime::Node& node, TopicDiscovery& discovery, const std::string& topic,
                                               double timeout_s, const runtime::JsonOptions& o, JsonSink sink) {
  TopicInfo info;
  if (!discovery.wait_for_writer(topic, info, timeout_s, [] { return g_interrupted.load(); }))
    throw config::ConfigError("topic '" + topic + "': no writer found (is the stack running on domain " +
                               std::to_string(node.options().domain_id) + "?)");
  const auto it = known_types().find(info.type);
  if (it == known_types().end()) throw config::ConfigError("topic '" + topic + "': type " + info.type + " is not known to dafctl");
  return it->second(node, topic, info.latched ? "latched" : "sensor", o, std::move(sink));
}

bool wait_interrupted_or(const std::function<bool()>& done, double timeout_s) {
  const auto deadline = steady_clock::now() + duration<double>(timeout_s > 0 ? timeout_s : 1e9);
  while (!g_interrupted && !done() && steady_clock::now() < deadline) std::this_thread::sleep_for(milliseconds(10));
  return done();
}

}  // namespace

int topic_list(const runtime::NodeOptions& options, double wait_s, std::ostream& out) {
  TopicDiscovery discovery;
  runtime::Node node(tool_options(options), &discovery);
  std::this_thread::sleep_for(duration<double>(wait_s));
  for (const auto& [name, t] : discovery.topics()) {
    if (t.writers <= 0 && t.readers <= 0) continue;
    out << name << "  " << t.type << "  (" << t.writers << " writer" << (t.writers == 1 ? "" : "s") << ", "
        << t.readers << " reader" << (t.readers == 1 ? "" : "s") << ")\n";
  }
  return 0;
}

int topic_echo(const runtime::NodeOptions& options, const std::string& topic, const EchoOptions& echo,
               std::ostream& out) {
  std::signal(SIGINT, on_sigint);
  TopicDiscovery discovery;
  runtime::Node node(tool_options(options), &discovery);
  std::mutex mutex;
  long printed = 0;
  auto sub = subscribe_any(node, discovery, topic, echo.timeout_s, {echo.full, 8}, [&](const nlohmann::json& j) {
    std::lock_guard<std::mutex> lock(mutex);
    if (echo.count > 0 && printed >= echo.count) return;
    if (echo.json)
      out << j.dump() << "\n";
    else
      out << runtime::to_yaml(j) << "\n---\n";
    out.flush();
    ++printed;
  });
  wait_interrupted_or([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return echo.count > 0 && printed >= echo.count;
  }, echo.timeout_s);
  sub.reset();
  std::lock_guard<std::mutex> lock(mutex);
  return (echo.count > 0 && printed < echo.count) ? 1 : 0;
}

int topic_hz(const runtime::NodeOptions& options, const std::string& topic, double window_s, double timeout_s,
             std::ostream& out) {
  std::signal(SIGINT, on_sigint);
  TopicDiscovery discovery;
  runtime::Node node(tool_options(options), &discovery);
  std::mutex mutex;
  std::vector<double> arrivals;
  auto sub = subscribe_any(node, discovery, topic, timeout_s, {false, 0}, [&](const nlohmann::json&) {
    std::lock_guard<std::mutex> lock(mutex);
    arrivals.push_back(duration<double>(steady_clock::now().time_since_epoch()).count());
  });
  const auto start = steady_clock::now();
  long total = 0;
  while (!g_interrupted && (timeout_s <= 0 || steady_clock::now() - start < duration<double>(timeout_s))) {
    std::this_thread::sleep_for(duration<double>(window_s));
    std::vector<double> a;
    {
      std::lock_guard<std::mutex> lock(mutex);
      a.swap(arrivals);
    }
    total += static_cast<long>(a.size());
    if (a.size() < 2) {
      out << topic << ": " << a.size() << " message" << (a.size() == 1 ? "" : "s") << " in " << window_s << " s\n";
      continue;
    }
    double mean = 0, sq = 0, lo = 1e9, hi = 0;
    for (std::size_t i = 1; i < a.size(); ++i) {
      const double d = a[i] - a[i - 1];
      mean += d;
      sq += d * d;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    const double n = static_cast<double>(a.size() - 1);
    mean /= n;
    const double sd = std::sqrt(std::max(0.0, sq / n - mean * mean));
    out << topic << ": rate " << 1.0 / mean << " Hz  min " << lo * 1e3 << " ms  max " << hi * 1e3 << " ms  std dev "
        << sd * 1e3 << " ms  window " << a.size() << "\n";
    out.flush();
  }
  sub.reset();
  return total > 0 ? 0 : 1;
}

}  // namespace daf::dafctl
