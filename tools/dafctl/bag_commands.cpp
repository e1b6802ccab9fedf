#include "bag_commands.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
#include <set>
#include <thread>

#include "arg_lists.hpp"
#include "cdr_bytes.hpp"
#include "recording.hpp"
#include "command_family.hpp"
#include "daf/idl_text.hpp"
#include "daf/io/atomic_file.hpp"
#include "daf/runtime/errors.hpp"
#include "dds_flags.hpp"
#include "daf/runtime/message_types.hpp"
#include "topic_discovery.hpp"

namespace daf::dafctl {
namespace {

using namespace std::chrono;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::int64_t wall_ns() { return duration_cast<nanoseconds>(system_clock::now().time_since_epoch()).count(); }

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
  runtime::for_each_message_type([&](auto tag, int) {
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
  runtime::for_each_message_type([&](auto tag, int) {
    using T = typename decltype(tag)::type;
    if (type != runtime::MessageTraits<T>::type_name) return;
    auto w = std::make_unique<PlayingWriter<T>>();
    w->pub = node.make_publisher<T>("/" + topic, profile);
    out = std::move(w);
  });
  return out;
}

runtime::NodeOptions named(runtime::NodeOptions o, const char* name) {
  o.name = name;
  return o;
}

}  // namespace

int record(const runtime::NodeOptions& options, const RecordOptions& r, std::ostream& out) {
  if (r.topics.empty()) throw config::ConfigError("record: name at least one topic (--topics)");
  g_stop = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // A type's schema is the IDL of every type; its name picks the type out.
  const auto bag_ptr = bag::create_recording(r.out, bag::format_named(r.format), [](const std::string&) { return idl::flattened(); });
  auto& bag = *bag_ptr;
  TopicDiscovery discovery;
  runtime::Node node(named(options, "dafctl_record"), &discovery);
  // From here on nothing a writer publishes is missed: scripts and tests wait for this line.
  out << "record: subscribing to " << r.topics.size() << " topics as their writers appear" << std::endl;
  std::map<std::string, std::unique_ptr<AnyEndpoint>> readers;
  std::map<std::string, std::shared_ptr<std::atomic<long>>> counts;
  std::map<std::string, double> subscribed_at;
  const auto t0 = steady_clock::now();
  const auto elapsed = [&] { return duration<double>(steady_clock::now() - t0).count(); };
  // Topics are subscribed as their writers appear, so recording can start before the stack.
  while (!g_stop && (r.duration_s <= 0 || elapsed() < r.duration_s)) {
    for (const auto& name : r.topics) {
      if (readers.count(name)) continue;
      TopicInfo info;
      if (!discovery.wait_for_writer(name, info, 0.001, [] { return false; })) {
        if (elapsed() > r.wait_s) throw config::ConfigError("record: no writer of '" + name + "' within " + std::to_string(r.wait_s) + " s");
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
      if (!reader) throw config::ConfigError("record: '" + name + "' has type " + info.type + ", unknown to dafctl");
      readers[name] = std::move(reader);
      subscribed_at[name] = elapsed();
    }
    std::this_thread::sleep_for(milliseconds(20));
  }
  readers.clear();  // no callback runs after this
  bag.close();
  for (const auto& name : r.topics) {
    out << name << ": " << (counts.count(name) ? counts[name]->load() : 0) << " messages";
    if (subscribed_at.count(name)) out << " (subscribed " << std::fixed << std::setprecision(2) << subscribed_at[name] << " s after the start)";
    else out << " (no writer seen)";
    out << "\n";
  }
  out << "recorded to " << r.out << "\n";
  return 0;
}

// episode_id and seq of a stack message from its CDR bytes: every type
// starts with MessageHeader {int64 stamp_ns, string frame_id, uint64
// episode_id, uint32 seq} (little-endian, as Fast DDS writes on x86).
std::pair<std::uint64_t, std::uint32_t> header_of(const std::vector<std::uint8_t>& cdr) {
  const auto le = [&](std::size_t at, int bytes) {
    std::uint64_t v = 0;
    for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | cdr.at(4 + at + static_cast<std::size_t>(i));
    return v;
  };
  std::size_t at = 8 + 4 + static_cast<std::size_t>(le(8, 4));  // past stamp_ns and frame_id
  at = (at + 7) / 8 * 8;
  return {le(at, 8), static_cast<std::uint32_t>(le(at + 8, 4))};
}

// The contract's per-step types: their header.seq is the step they belong
// to (docs/simulator-contract.md), so step k's go out once step k - 1 is answered.
bool is_per_step(const std::string& type) {
  using runtime::MessageTraits;
  for (const std::string name : {MessageTraits<daf_msgs::Pose2D>::type_name, MessageTraits<daf_msgs::RgbdFrame>::type_name,
                                 MessageTraits<daf_msgs::OccupancyGrid>::type_name, MessageTraits<daf_msgs::SemanticGrid>::type_name,
                                 MessageTraits<daf_msgs::ObjectCandidates>::type_name})
    if (type == name) return true;
  return false;
}

// The steps the agent under test has answered, with its first action for
// each (lockstep play).
class AnsweredSteps {
 public:
  void answer(std::uint64_t episode, std::uint32_t step, int action) {
    {
      std::lock_guard<std::mutex> lock(m_);
      answered_.emplace(std::make_pair(episode, step), action);
    }
    cv_.notify_all();
  }
  bool wait(std::uint64_t episode, std::uint32_t step, duration<double> limit) {
    std::unique_lock<std::mutex> lock(m_);
    return cv_.wait_for(lock, limit, [&] { return answered_.count({episode, step}) > 0 || g_stop.load(); }) && !g_stop.load();
  }
  // {"episode", "step", "action"} lines, in step order.
  std::string json_lines() {
    std::lock_guard<std::mutex> lock(m_);
    std::string out;
    for (const auto& [step, action] : answered_)
      out += nlohmann::json{{"episode", step.first}, {"step", step.second}, {"action", action}}.dump() + "\n";
    return out;
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::map<std::pair<std::uint64_t, std::uint32_t>, int> answered_;
};

int play(const runtime::NodeOptions& options, const PlayOptions& p, std::ostream& out) {
  if (!(p.rate > 0)) throw config::ConfigError("play: --rate must be > 0");
  if (!(p.lockstep_timeout_s > 0)) throw config::ConfigError("play: --lockstep-timeout must be > 0");
  g_stop = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const auto bag_ptr = bag::open_recording(p.file);
  const auto& bag = *bag_ptr;
  runtime::Node node(named(options, "dafctl_play"));
  std::map<std::int64_t, std::unique_ptr<AnyEndpoint>> writers;
  std::vector<std::int64_t> ids;
  std::int64_t lockstep_id = -1;
  for (const auto& t : bag.topics()) {
    if (!p.lockstep.empty() && t.name == p.lockstep) {
      if (t.type != runtime::MessageTraits<daf_msgs::AgentAction>::type_name)
        throw config::ConfigError(p.file + ": --lockstep topic '" + t.name + "' holds " + t.type + ", not daf_msgs::AgentAction");
      lockstep_id = t.id;
      ids.push_back(t.id);
      continue;
    }
    if (!p.topics.empty() && std::find(p.topics.begin(), p.topics.end(), t.name) == p.topics.end()) continue;
    auto w = make_writer(node, t.type, t.name, t.qos_profile.empty() ? "stream" : t.qos_profile);
    if (!w) throw config::ConfigError(p.file + ": topic '" + t.name + "' has type " + t.type + ", unknown to dafctl");
    writers[t.id] = std::move(w);
    ids.push_back(t.id);
  }
  for (const auto& name : p.topics)
    if (std::none_of(bag.topics().begin(), bag.topics().end(), [&](const bag::TopicRecord& t) { return t.name == name; }))
      throw config::ConfigError(p.file + ": no topic '" + name + "' was recorded");
  if (!p.lockstep.empty() && lockstep_id < 0) throw config::ConfigError(p.file + ": no topic '" + p.lockstep + "' was recorded (--lockstep)");
  if (!p.answers.empty() && p.lockstep.empty()) throw config::ConfigError("play: --answers needs --lockstep (the agent's actions it waits for)");
  AnsweredSteps answered;
  std::unique_ptr<runtime::Subscriber<daf_msgs::AgentAction>> actions;
  if (lockstep_id >= 0) {
    actions = node.make_subscriber<daf_msgs::AgentAction>("/" + p.lockstep, "command");
    actions->on_message([&answered](const daf_msgs::AgentAction& a) {
      answered.answer(a.header().episode_id(), a.step(), static_cast<int>(a.action()));
    });
  }
  // Readers first: a volatile reader that matches late misses what came before.
  const auto deadline = steady_clock::now() + duration<double>(p.wait_s);
  // In lockstep, the agent's action writer too: an action sent before it
  // matched would be lost.
  while (!g_stop && steady_clock::now() < deadline &&
         (std::any_of(writers.begin(), writers.end(), [](const auto& w) { return w.second->matched() == 0; }) ||
          (actions && actions->matched() == 0)))
    std::this_thread::sleep_for(milliseconds(10));
  long sent = 0, failed = 0, unanswered = 0;
  // Lockstep. The recorder's stamps do not order causes before effects (its
  // callbacks run on several threads, and a 0.4 MB map arrives later than a
  // small action: seen, step k's maps recorded after step k's action), so
  // the recorded actions are not barriers. Instead a message of episode E
  // waits for the last recorded step of the episode before E to be answered,
  // and a per-step message of step k for the answer to k - 1.
  std::set<std::pair<std::uint64_t, std::uint32_t>> recorded_steps, unanswered_steps;
  std::map<std::uint64_t, std::pair<std::uint64_t, std::uint32_t>> after;  // episode -> the previous one's last step
  std::map<std::int64_t, bool> per_step;
  for (const auto& t : bag.topics()) per_step[t.id] = is_per_step(t.type);
  std::pair<std::uint64_t, std::uint32_t> last{0, 0};
  bool any = false;
  if (lockstep_id >= 0)
    bag.for_each({lockstep_id}, [&](const bag::MessageRecord& m) {
      daf_msgs::AgentAction a;
      if (!from_cdr(m.data, a)) throw config::ConfigError(p.file + ": an AgentAction on '" + p.lockstep + "' does not deserialize");
      const std::pair<std::uint64_t, std::uint32_t> step{a.header().episode_id(), a.step()};
      if (any && step.first != last.first && !after.count(step.first)) after[step.first] = last;
      recorded_steps.insert(step);
      last = step;
      any = true;
      return true;
    });
  const auto await = [&](std::pair<std::uint64_t, std::uint32_t> step) {
    if (!recorded_steps.count(step) || unanswered_steps.count(step)) return;
    if (answered.wait(step.first, step.second, duration<double>(p.lockstep_timeout_s)) || g_stop) return;
    unanswered_steps.insert(step);
    ++unanswered;
    out << "play: no action for episode " << step.first << " step " << step.second << " within " << p.lockstep_timeout_s << " s\n";
  };
  std::int64_t first = -1;
  const auto start = steady_clock::now();
  bag.for_each(ids, [&](const bag::MessageRecord& m) {
    if (m.topic_id == lockstep_id) return true;  // the agent under test answers instead
    if (lockstep_id >= 0) {
      const auto [episode, step] = header_of(m.data);
      if (const auto it = after.find(episode); it != after.end()) await(it->second);
      if (per_step[m.topic_id] && step > 0) await({episode, step - 1});
    }
    if (first < 0) first = m.timestamp_ns;
    if (lockstep_id < 0)
      std::this_thread::sleep_until(start + nanoseconds(static_cast<std::int64_t>(static_cast<double>(m.timestamp_ns - first) / p.rate)));
    if (writers[m.topic_id]->publish(m.data)) ++sent;
    else ++failed;
    return !g_stop.load();
  });
  if (any && !g_stop) await(last);  // the agent's answer to the last step
  std::this_thread::sleep_for(milliseconds(200));  // let reliable writers deliver the last samples
  if (!p.answers.empty()) io::write_file_atomically(p.answers, answered.json_lines());
  out << "played " << sent << " messages from " << p.file;
  if (lockstep_id >= 0) out << " in lockstep with " << p.lockstep;
  else out << " at rate " << p.rate;
  if (failed) out << "; " << failed << " could not be published";
  if (unanswered) out << "; " << unanswered << " steps were not answered";
  out << "\n";
  return failed || unanswered ? 1 : 0;
}

namespace {

struct BagCommands final : CommandFamily {
  dafctl::RecordOptions r;
  bool format_given = false;
  std::string record_topics;
  dafctl::PlayOptions p;
  std::string play_topics;
  void add(CLI::App& app, std::function<int()>& action) override {
    auto* rec = app.add_subcommand("record", "Record topics (CDR) to an SQLite file laid out like rosbag2's, or to MCAP");
    rec->add_option("--out", r.out, "the recording (.db3 or .mcap; must not exist)")->required();
    rec->add_option("--format", r.format, "sqlite or mcap (default: mcap for a .mcap file, else sqlite)")
        ->check(CLI::IsMember({"sqlite", "mcap"}))
        ->each([this](const std::string&) { format_given = true; });
    rec->add_option("--topics", record_topics, "comma-separated full topic names (as topic list shows them)")->required();
    rec->add_option("--duration", r.duration_s, "seconds to record (default: until SIGINT/SIGTERM)");
    rec->add_option("--wait", r.wait_s, "seconds to wait for each topic's first writer")->capture_default_str();
    rec->callback([this, &action] {
      action = [this] {
        r.topics = dafctl::comma_list(record_topics);
        if (!format_given) r.format = r.out.size() >= 5 && r.out.compare(r.out.size() - 5, 5, ".mcap") == 0 ? "mcap" : "sqlite";
        return dafctl::record(dafctl_node_options(), r, std::cout);
      };
    });
    auto* play = app.add_subcommand("play", "Publish a recording again with its original timing");
    play->add_option("file", p.file, "a recording of dafctl record (SQLite or MCAP, told apart by its first bytes)")->required();
    play->add_option("--rate", p.rate, "speed factor (2: twice as fast)")->capture_default_str();
    play->add_option("--topics", play_topics, "comma-separated topics to play (default: all)");
    play->add_option("--wait", p.wait_s, "seconds to wait for readers of every topic first")->capture_default_str();
    play->add_option("--lockstep", p.lockstep,
                     "an AgentAction topic of the recording: instead of playing it, wait for the agent under test to answer each "
                     "recorded step before playing on (a closed-loop replay, paced by the agent)");
    play->add_option("--lockstep-timeout", p.lockstep_timeout_s, "seconds to wait for each step's action")->capture_default_str();
    play->add_option("--answers", p.answers, "with --lockstep: write the agent's actions, one JSON line per step {episode, step, action}");
    play->callback([this, &action] {
      action = [this] {
        p.topics = dafctl::comma_list(play_topics);
        return dafctl::play(dafctl_node_options(), p, std::cout);
      };
    });
  }
};

}  // namespace

DAFCTL_COMMAND_FAMILY(BagCommands, 30)

}  // namespace daf::dafctl
