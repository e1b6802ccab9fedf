#include "bag_commands.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <map>
#include <memory>
#include <ostream>
#include <thread>

#include "bag_file.hpp"
#include "daf/runtime/errors.hpp"
#include "message_types.hpp"
#include "topic_discovery.hpp"

namespace daf::dafctl {
namespace {

using namespace std::chrono;
using eprosima::fastrtps::rtps::SerializedPayload_t;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::int64_t wall_ns() { return duration_cast<nanoseconds>(system_clock::now().time_since_epoch()).count(); }

// A message's CDR bytes, exactly as the type support puts them on the wire.
template <class T>
std::vector<std::uint8_t> to_cdr(const T& m) {
  typename runtime::MessageTraits<T>::TypeSupport type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<T*>(&m))());
  if (!type.serialize(const_cast<T*>(&m), &payload)) throw runtime::ConfigError("cannot serialize a message");
  return {payload.data, payload.data + payload.length};
}

template <class T>
bool from_cdr(const std::vector<std::uint8_t>& bytes, T& m) {
  typename runtime::MessageTraits<T>::TypeSupport type;
  SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(bytes.size());
  return type.deserialize(&payload, &m);
}

struct AnyEndpoint {
  virtual ~AnyEndpoint() = default;
  virtual bool publish(const std::vector<std::uint8_t>&) { return false; }
  virtual int matched() const { return 0; }
};

template <class T>
struct RecordingReader : AnyEndpoint {
  std::unique_ptr<runtime::Subscriber<T>> sub;
};

template <class T>
struct PlayingWriter : AnyEndpoint {
  std::unique_ptr<runtime::Publisher<T>> pub;
  bool publish(const std::vector<std::uint8_t>& bytes) override {
    T m;
    return from_cdr(bytes, m) && pub->publish(m);
  }
  int matched() const override { return pub->matched(); }
};

using Sink = std::function<void(std::vector<std::uint8_t>)>;

// A reader of `topic` of the named type, handing on every message's CDR; nullptr for an unknown type.
std::unique_ptr<AnyEndpoint> make_reader(runtime::Node& node, const std::string& type, const std::string& topic,
                                         const std::string& profile, Sink sink) {
  std::unique_ptr<AnyEndpoint> out;
  for_each_message_type([&](auto tag, int) {
    using T = typename decltype(tag)::type;
    if (type != runtime::MessageTraits<T>::type_name) return;
    auto r = std::make_unique<RecordingReader<T>>();
    r->sub = node.make_subscriber<T>("/" + topic, profile);
    r->sub->on_message([sink](const T& m) { sink(to_cdr(m)); });
    out = std::move(r);
  });
  return out;
}

std::unique_ptr<AnyEndpoint> make_writer(runtime::Node& node, const std::string& type, const std::string& topic,
                                         const std::string& profile) {
  std::unique_ptr<AnyEndpoint> out;
  for_each_message_type([&](auto tag, int) {
    using T = typename decltype(tag)::type;
    if (type != runtime::MessageTraits<T>::type_name) return;
    auto w = std::make_unique<PlayingWriter<T>>();
    w->pub = node.make_publisher<T>("/" + topic, profile);
    out = std::move(w);
  });
  return out;
}

// The profile a recorder reads a writer with, and the one a player offers
// again: latched writers keep their last sample for late readers (read with
// history, reliably); best-effort writers are sensors; the rest are streams.
std::pair<std::string, std::string> profiles_for(const TopicInfo& t) {
  if (t.latched) return {"record", "latched"};
  if (!t.reliable) return {"sensor", "sensor"};
  return {"stream", "stream"};
}

runtime::NodeOptions named(runtime::NodeOptions o, const char* name) {
  o.name = name;
  return o;
}

}  // namespace

int record(const runtime::NodeOptions& options, const RecordOptions& r, std::ostream& out) {
  if (r.topics.empty()) throw runtime::ConfigError("record: name at least one topic (--topics)");
  g_stop = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  bag::BagWriter bag(r.out);
  TopicDiscovery discovery;
  runtime::Node node(named(options, "dafctl_record"), &discovery);
  // From here on nothing a writer publishes is missed: scripts and tests wait for this line.
  out << "record: subscribing to " << r.topics.size() << " topics as their writers appear" << std::endl;
  std::map<std::string, std::unique_ptr<AnyEndpoint>> readers;
  std::map<std::string, std::shared_ptr<std::atomic<long>>> counts;
  const auto t0 = steady_clock::now();
  const auto elapsed = [&] { return duration<double>(steady_clock::now() - t0).count(); };
  // Topics are subscribed as their writers appear, so recording can start before the stack.
  while (!g_stop && (r.duration_s <= 0 || elapsed() < r.duration_s)) {
    for (const auto& name : r.topics) {
      if (readers.count(name)) continue;
      TopicInfo info;
      if (!discovery.wait_for_writer(name, info, 0.001, [] { return false; })) {
        if (elapsed() > r.wait_s) throw runtime::ConfigError("record: no writer of '" + name + "' within " + std::to_string(r.wait_s) + " s");
        continue;
      }
      const auto [read_profile, offered] = profiles_for(info);
      const auto id = bag.add_topic(name, info.type, offered);
      auto count = std::make_shared<std::atomic<long>>(0);
      counts[name] = count;
      auto reader = make_reader(node, info.type, name, read_profile, [&bag, id, count](std::vector<std::uint8_t> cdr) {
        bag.write(id, wall_ns(), cdr.data(), cdr.size());
        ++*count;
      });
      if (!reader) throw runtime::ConfigError("record: '" + name + "' has type " + info.type + ", unknown to dafctl");
      readers[name] = std::move(reader);
    }
    std::this_thread::sleep_for(milliseconds(20));
  }
  readers.clear();  // no callback runs after this
  bag.close();
  for (const auto& name : r.topics) out << name << ": " << (counts.count(name) ? counts[name]->load() : 0) << " messages\n";
  out << "recorded to " << r.out << "\n";
  return 0;
}

int play(const runtime::NodeOptions& options, const PlayOptions& p, std::ostream& out) {
  if (!(p.rate > 0)) throw runtime::ConfigError("play: --rate must be > 0");
  g_stop = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const bag::BagReader bag(p.file);
  runtime::Node node(named(options, "dafctl_play"));
  std::map<std::int64_t, std::unique_ptr<AnyEndpoint>> writers;
  std::vector<std::int64_t> ids;
  for (const auto& t : bag.topics()) {
    if (!p.topics.empty() && std::find(p.topics.begin(), p.topics.end(), t.name) == p.topics.end()) continue;
    auto w = make_writer(node, t.type, t.name, t.qos_profile.empty() ? "stream" : t.qos_profile);
    if (!w) throw runtime::ConfigError(p.file + ": topic '" + t.name + "' has type " + t.type + ", unknown to dafctl");
    writers[t.id] = std::move(w);
    ids.push_back(t.id);
  }
  for (const auto& name : p.topics)
    if (std::none_of(bag.topics().begin(), bag.topics().end(), [&](const bag::TopicRecord& t) { return t.name == name; }))
      throw runtime::ConfigError(p.file + ": no topic '" + name + "' was recorded");
  // Readers first: a volatile reader that matches late misses what came before.
  const auto deadline = steady_clock::now() + duration<double>(p.wait_s);
  while (!g_stop && steady_clock::now() < deadline &&
         std::any_of(writers.begin(), writers.end(), [](const auto& w) { return w.second->matched() == 0; }))
    std::this_thread::sleep_for(milliseconds(10));
  long sent = 0, failed = 0;
  std::int64_t first = -1;
  const auto start = steady_clock::now();
  bag.for_each(ids, [&](const bag::MessageRecord& m) {
    if (first < 0) first = m.timestamp_ns;
    std::this_thread::sleep_until(start + nanoseconds(static_cast<std::int64_t>(static_cast<double>(m.timestamp_ns - first) / p.rate)));
    if (writers[m.topic_id]->publish(m.data)) ++sent;
    else ++failed;
    return !g_stop.load();
  });
  std::this_thread::sleep_for(milliseconds(200));  // let reliable writers deliver the last samples
  out << "played " << sent << " messages from " << p.file << " at rate " << p.rate;
  if (failed) out << "; " << failed << " could not be published";
  out << "\n";
  return failed ? 1 : 0;
}

}  // namespace daf::dafctl
