// One-way latency and throughput between two processes for 1 KB, 64 KB and
// 1 MB messages: through our Publisher/Subscriber, and on raw Fast DDS with
// the same QoS profiles, in one run (./daf bench). The echo peer is this
// binary re-executed as a child; it stamps the one-way latency (CLOCK_MONOTONIC
// is system-wide) into its reply.
#include <benchmark/benchmark.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <thread>

#include "daf/runtime/component.hpp"
#include "daf/runtime/node.hpp"

namespace {

using namespace std::chrono_literals;
using namespace daf::runtime;
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr std::size_t kSizes[] = {1024, 64 * 1024, 1024 * 1024};

// ---- raw Fast DDS endpoints, same participant setup and XML profiles ----
// The participant comes from a Node (a DomainParticipant with one publisher and
// one subscriber, nothing else); the writer and reader are plain Fast DDS, so
// the difference measured is what Publisher<T> and Subscriber<T> add.
struct RawEnd {
  Node node;
  explicit RawEnd(const NodeOptions& o) : node(o) {}
  template <class T>
  dds::Topic* topic(const std::string& name) {
    return node.acquire_topic(node.resolve(name), dds::TypeSupport(new typename MessageTraits<T>::TypeSupport()));
  }
  dds::DataWriter* writer(dds::Topic* t) {
    dds::DataWriterQos q;
    if (node.dds_publisher().get_datawriter_qos_from_profile("stream_writer", q) != ReturnCode_t::RETCODE_OK) std::abort();
    return node.dds_publisher().create_datawriter(t, q);
  }
  dds::DataReader* reader(dds::Topic* t) {
    dds::DataReaderQos q;
    if (node.dds_subscriber().get_datareader_qos_from_profile("stream_reader", q) != ReturnCode_t::RETCODE_OK) std::abort();
    return node.dds_subscriber().create_datareader(t, q);
  }
};

// A volatile KEEP_ALL writer of Fast DDS 2.9 does not free acknowledged
// samples on its own: once max_samples (16) were written, write() blocks until
// max_blocking_time. Raw users need the same remedy the Publisher applies
// (wait for acknowledgments before the history is full), so raw does it too.
bool raw_write(dds::DataWriter* w, daf_msgs::Blob& m, int& written) {
  if (written >= 16) {
    w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0));
    written = 0;
  }
  ++written;
  return w->write(&m);
}

void stamp_pong(daf_msgs::Blob& pong, const daf_msgs::Blob& ping) {
  pong.header().seq(ping.header().seq());
  pong.header().stamp_ns(monotonic_ns() - ping.header().stamp_ns());  // one-way latency
}

// ---- the echo child ----
// Blocks SIGTERM before any DDS thread exists and returns once it arrives, so
// the child's entities are deleted and its shared memory is released.
sigset_t block_term() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  return set;
}
void wait_term(const sigset_t& set) {
  int sig = 0;
  sigwait(&set, &sig);
}

// The stack's frame hop: an RGB-D frame of about 1 MB published on the
// "frames" profile by a node whose frame_bytes bounds it (Fast DDS
// data-sharing), or on "latched" by a node without (the transport, as before
// data-sharing); the echo replies from its callback, as the vision mapper
// starts work on a frame.
constexpr int kFrameSide = 387;  // 387 x 387 RGB8 + float depth: 1 048 383 bytes of image
constexpr std::uint32_t kFrameBound = 1100000;
NodeOptions frame_options(const NodeOptions& o) {
  NodeOptions f = o;
  f.frame_bytes = kFrameBound;
  return f;
}

struct FrameEcho {
  Node shared_node, plain_node;
  std::unique_ptr<Publisher<daf_msgs::Blob>> pong;
  std::unique_ptr<Subscriber<daf_msgs::RgbdFrame>> shared, plain;
  explicit FrameEcho(const NodeOptions& o) : shared_node(frame_options(o)), plain_node(o) {
    pong = plain_node.make_publisher<daf_msgs::Blob>("pong_frame", "stream");
    shared = shared_node.make_subscriber<daf_msgs::RgbdFrame>("ping_frame_shared", "frames");
    plain = plain_node.make_subscriber<daf_msgs::RgbdFrame>("ping_frame_plain", "latched");
    auto reply = [this](const daf_msgs::RgbdFrame& m) {
      daf_msgs::Blob r;
      r.header().seq(m.header().seq());
      r.header().stamp_ns(monotonic_ns() - m.header().stamp_ns());
      (void)pong->publish(r);
    };
    shared->on_message(reply);
    plain->on_message(reply);
  }
  ~FrameEcho() {
    shared->on_message({});
    plain->on_message({});
  }
};

int echo_layer(const NodeOptions& o) {
  const auto term = block_term();
  FrameEcho frames(o);
  Node node(o);
  auto pong = node.make_publisher<daf_msgs::Blob>("pong_layer", "stream");
  auto ping = node.make_subscriber<daf_msgs::Blob>("ping_layer", "stream");
  auto pong_plain = node.make_publisher<daf_msgs::Blob>("pong_plain", "stream");
  auto ping_plain = node.make_subscriber<daf_msgs::PlainBlob>("ping_plain", "stream");
  daf_msgs::Blob reply;
  ping->on_message([&](const daf_msgs::Blob& m) {
    stamp_pong(reply, m);
    (void)pong->publish(reply);
  });
  ping_plain->on_message([&](const daf_msgs::PlainBlob& m) {
    daf_msgs::Blob r;
    r.header().seq(m.seq());
    r.header().stamp_ns(monotonic_ns() - m.stamp_ns());
    (void)pong_plain->publish(r);
  });
  wait_term(term);
  ping->on_message({});  // stop the callbacks before the publishers they use go
  ping_plain->on_message({});
  return 0;
}

// Raw Fast DDS echo: a reader thread that waits, takes and replies.
int echo_raw(const NodeOptions& o) {
  const auto term = block_term();
  RawEnd end(o);
  auto* pong = end.writer(end.topic<daf_msgs::Blob>("pong_raw"));
  auto* ping = end.reader(end.topic<daf_msgs::Blob>("ping_raw"));
  std::atomic<bool> stop{false};
  std::thread loop([&] {
    daf_msgs::Blob sample, reply;
    dds::SampleInfo info;
    int written = 0;
    while (!stop) {
      if (ping->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        stamp_pong(reply, sample);
        raw_write(pong, reply, written);
        continue;
      }
      ping->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 100000000));
    }
  });
  wait_term(term);
  stop = true;
  loop.join();
  return 0;
}

// ---- the measuring side ----
NodeOptions g_options;

struct Stats {
  std::vector<double> one_way_us;
  void add(std::int64_t ns) { one_way_us.push_back(ns * 1e-3); }
  double quantile(double p) {
    std::sort(one_way_us.begin(), one_way_us.end());
    return one_way_us.empty() ? 0 : one_way_us[static_cast<std::size_t>(p * (one_way_us.size() - 1))];
  }
  void report(benchmark::State& state) {
    state.counters["median_us"] = quantile(0.5);
    state.counters["p90_us"] = quantile(0.9);
    state.counters["p99_us"] = quantile(0.99);
  }
};

// Runs `a` and `b` (one ping-pong each: its one-way ns, or -1 for no reply)
// once an iteration, alternating which goes first, so that both see the
// same machine state: the ratio of their medians is free of the drift
// between separate runs. False when a reply did not come.
template <class A, class B>
bool alternate(benchmark::State& state, A a, B b, Stats& sa, Stats& sb) {
  bool a_first = true;
  for (auto _ : state) {
    std::int64_t x = 0, y = 0;
    if (a_first) {
      x = a();
      y = b();
    } else {
      y = b();
      x = a();
    }
    a_first = !a_first;
    if (x < 0 || y < 0) {
      state.SkipWithError("no reply");
      return false;
    }
    sa.add(x);
    sb.add(y);
    state.SetIterationTime((x + y) * 1e-9);
  }
  return true;
}

// One side of a benchmark: send a ping of `size` bytes, receive the pong.
struct LayerSide {
  Node node{g_options};
  std::unique_ptr<Publisher<daf_msgs::Blob>> ping = node.make_publisher<daf_msgs::Blob>("ping_layer", "stream");
  std::unique_ptr<Subscriber<daf_msgs::Blob>> pong = node.make_subscriber<daf_msgs::Blob>("pong_layer", "stream");
  bool ready() { return ping->wait_for_subscribers(1, 20s) && pong->wait_for_publishers(1, 20s); }
  bool send(daf_msgs::Blob& m) { return ping->publish(m); }
  std::optional<daf_msgs::Blob> receive() { return pong->take(5s); }
};

struct RawSide {
  RawEnd end{g_options};
  dds::DataWriter* ping = end.writer(end.topic<daf_msgs::Blob>("ping_raw"));
  dds::DataReader* pong = end.reader(end.topic<daf_msgs::Blob>("pong_raw"));
  int written = 0;
  bool ready() {
    return wait_until([&] {
      dds::PublicationMatchedStatus a;
      dds::SubscriptionMatchedStatus b;
      ping->get_publication_matched_status(a);
      pong->get_subscription_matched_status(b);
      return a.current_count > 0 && b.current_count > 0;
    }, 20s);
  }
  bool send(daf_msgs::Blob& m) {
    return raw_write(ping, m, written);
  }
  std::optional<daf_msgs::Blob> receive() {
    daf_msgs::Blob m;
    dds::SampleInfo info;
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (std::chrono::steady_clock::now() < deadline) {
      if (pong->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK && info.valid_data) return m;
      pong->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 100000000));
    }
    return std::nullopt;
  }
};

// The sides live until main() ends them, before static destruction, so no
// DDS entity outlives what Fast DDS tears down at exit.
std::unique_ptr<LayerSide> g_layer;
std::unique_ptr<RawSide> g_raw;

template <class Side>
Side& make_side(std::unique_ptr<Side>& slot) {
  if (!slot) {
    slot = std::make_unique<Side>();
    if (!slot->ready()) std::abort();
  }
  return *slot;
}
template <class Side> Side& side();
template <> LayerSide& side<LayerSide>() { return make_side(g_layer); }
template <> RawSide& side<RawSide>() { return make_side(g_raw); }

daf_msgs::Blob payload(std::size_t size) {
  daf_msgs::Blob m;
  m.data().resize(size);
  for (std::size_t i = 0; i < size; ++i) m.data()[i] = static_cast<std::uint8_t>(i * 13);
  return m;
}

template <class Side>
void BM_Latency(benchmark::State& state) {
  auto& s = side<Side>();
  auto msg = payload(static_cast<std::size_t>(state.range(0)));
  Stats stats;
  std::uint32_t seq = 0;
  for (auto _ : state) {
    msg.header().seq(++seq);
    msg.header().stamp_ns(monotonic_ns());
    if (!s.send(msg)) state.SkipWithError("publish failed");
    auto pong = s.receive();
    while (pong && pong->header().seq() != seq) pong = s.receive();
    if (!pong) {
      state.SkipWithError("no reply");
      break;
    }
    stats.add(pong->header().stamp_ns());
    state.SetIterationTime(pong->header().stamp_ns() * 1e-9);
  }
  stats.report(state);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
}

// One ping-pong of `msg` through a side (the layer or raw Fast DDS): its one-way ns, or -1.
template <class Side>
std::int64_t ping_pong(Side& s, daf_msgs::Blob& msg, std::uint32_t seq) {
  msg.header().seq(seq);
  msg.header().stamp_ns(monotonic_ns());
  if (!s.send(msg)) return -1;
  auto pong = s.receive();
  while (pong && pong->header().seq() != seq) pong = s.receive();
  return pong ? pong->header().stamp_ns() : -1;
}

// The layer against raw Fast DDS, alternating: the ratio of their medians is the layer's cost.
void BM_LatencyPaired(benchmark::State& state) {
  auto& layer = side<LayerSide>();
  auto& raw = side<RawSide>();
  auto msg = payload(static_cast<std::size_t>(state.range(0)));
  Stats l, r;
  static std::uint32_t seq = 1u << 30;  // apart from the other latency runs' numbers
  if (!alternate(state, [&] { return ping_pong(layer, msg, ++seq); }, [&] { return ping_pong(raw, msg, ++seq); }, l, r)) return;
  const double lm = l.quantile(0.5), rm = r.quantile(0.5);
  state.counters["layer_median_us"] = lm;
  state.counters["raw_median_us"] = rm;
  state.counters["layer_over_raw"] = lm / rm;
}

// Back-to-back messages with at most kInFlight unanswered, identical for both sides.
constexpr std::uint32_t kInFlight = 32;
template <class Side>
void BM_Throughput(benchmark::State& state) {
  auto& s = side<Side>();
  auto msg = payload(static_cast<std::size_t>(state.range(0)));
  const std::uint32_t batch = state.range(0) >= 1 << 20 ? 100 : 1000;
  std::uint32_t seq = 0;
  for (auto _ : state) {
    std::uint32_t answered = seq;
    const std::uint32_t end = seq + batch;
    while (answered < end) {
      while (seq < end && seq - answered < kInFlight) {
        msg.header().seq(++seq);
        msg.header().stamp_ns(monotonic_ns());
        if (!s.send(msg)) state.SkipWithError("publish failed");
      }
      auto pong = s.receive();
      if (!pong) {
        state.SkipWithError("no reply");
        return;
      }
      answered = pong->header().seq();
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * batch);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * batch * state.range(0));
}

// A fixed-size (plain) 1 MB type: Fast DDS data-sharing applies.
struct PlainSide {
  Node node{g_options};
  std::unique_ptr<Publisher<daf_msgs::PlainBlob>> ping = node.make_publisher<daf_msgs::PlainBlob>("ping_plain", "stream");
  std::unique_ptr<Subscriber<daf_msgs::Blob>> pong = node.make_subscriber<daf_msgs::Blob>("pong_plain", "stream");
};
std::unique_ptr<PlainSide> g_plain;

void BM_LatencyPlainDataSharing(benchmark::State& state) {
  if (!g_plain) g_plain = std::make_unique<PlainSide>();
  auto& ping = g_plain->ping;
  auto& pong = g_plain->pong;
  if (!ping->wait_for_subscribers(1, 20s) || !pong->wait_for_publishers(1, 20s)) std::abort();
  auto msg = std::make_unique<daf_msgs::PlainBlob>();
  msg->size(1 << 20);
  for (std::size_t i = 0; i < msg->data().size(); ++i) msg->data()[i] = static_cast<std::uint8_t>(i * 13);
  Stats stats;
  std::uint32_t seq = 0;
  for (auto _ : state) {
    msg->seq(++seq);
    msg->stamp_ns(monotonic_ns());
    if (!ping->publish(*msg)) state.SkipWithError("publish failed");
    auto r = pong->take(5s);
    while (r && r->header().seq() != seq) r = pong->take(5s);
    if (!r) {
      state.SkipWithError("no reply");
      break;
    }
    stats.add(r->header().stamp_ns());
    state.SetIterationTime(r->header().stamp_ns() * 1e-9);
  }
  stats.report(state);
}

struct FrameSide {
  Node shared_node{frame_options(g_options)}, plain_node{g_options};
  std::unique_ptr<Publisher<daf_msgs::RgbdFrame>> shared = shared_node.make_publisher<daf_msgs::RgbdFrame>("ping_frame_shared", "frames");
  std::unique_ptr<Publisher<daf_msgs::RgbdFrame>> plain = plain_node.make_publisher<daf_msgs::RgbdFrame>("ping_frame_plain", "latched");
  std::unique_ptr<Subscriber<daf_msgs::Blob>> pong = plain_node.make_subscriber<daf_msgs::Blob>("pong_frame", "stream");
  daf_msgs::RgbdFrame frame;
  std::uint32_t seq = 1u << 20;
  FrameSide() {
    frame.header().frame_id("head_camera");
    frame.width(kFrameSide);
    frame.height(kFrameSide);
    frame.intrinsics().fx(kFrameSide / 2.0);
    frame.intrinsics().fy(kFrameSide / 2.0);
    frame.intrinsics().cx(kFrameSide / 2.0);
    frame.intrinsics().cy(kFrameSide / 2.0);
    frame.camera_pose().qw(1.0);
    frame.rgb().resize(3 * kFrameSide * kFrameSide);
    frame.depth().resize(kFrameSide * kFrameSide);
    for (std::size_t i = 0; i < frame.rgb().size(); ++i) frame.rgb()[i] = static_cast<std::uint8_t>(i * 13);
    for (std::size_t i = 0; i < frame.depth().size(); ++i) frame.depth()[i] = 0.5f + 1e-5f * static_cast<float>(i % 100000);
  }
  // One-way ns of a frame through `out`, or -1 when no reply came. The first
  // frames after matching may go unanswered (the reader may not have matched
  // the writer yet), so this retries up to `tries` times.
  std::int64_t hop(Publisher<daf_msgs::RgbdFrame>& out, int tries = 1) {
    for (int t = 0; t < tries; ++t) {
      frame.header().seq(++seq);
      frame.header().stamp_ns(monotonic_ns());
      if (!out.publish(frame)) return -1;
      const auto deadline = std::chrono::steady_clock::now() + (tries > 1 ? 1s : 5s);
      while (std::chrono::steady_clock::now() < deadline) {
        auto r = pong->take(100ms);
        if (r && r->header().seq() == seq) return r->header().stamp_ns();
      }
    }
    return -1;
  }
  bool ready() {
    return shared->wait_for_subscribers(1, 20s) && plain->wait_for_subscribers(1, 20s) && pong->wait_for_publishers(1, 20s) &&
           hop(*shared, 10) >= 0 && hop(*plain, 10) >= 0;
  }
};
std::unique_ptr<FrameSide> g_frames;

// The frame hop by data-sharing and through the transport, alternating: the
// figure of record for issue 22's 250 us.
void BM_FramePaired(benchmark::State& state) {
  if (!g_frames) {
    g_frames = std::make_unique<FrameSide>();
    if (!g_frames->ready()) std::abort();
  }
  auto& f = *g_frames;
  Stats shared, plain;
  if (!alternate(state, [&] { return f.hop(*f.shared); }, [&] { return f.hop(*f.plain); }, shared, plain)) return;
  const double sm = shared.quantile(0.5), pm = plain.quantile(0.5);
  state.counters["datasharing_median_us"] = sm;
  state.counters["datasharing_p90_us"] = shared.quantile(0.9);
  state.counters["transport_median_us"] = pm;
  state.counters["transport_over_datasharing"] = pm / sm;
  state.counters["frame_bytes"] = static_cast<double>(serialized_bytes(f.frame));
}

pid_t spawn_echo(const char* self, const char* mode) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl(self, self, mode, static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

}  // namespace

BENCHMARK_TEMPLATE(BM_Latency, LayerSide)->Name("latency/layer")->Arg(kSizes[0])->Arg(kSizes[1])->Arg(kSizes[2])->UseManualTime()->Iterations(2000)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK_TEMPLATE(BM_Latency, RawSide)->Name("latency/raw_fastdds")->Arg(kSizes[0])->Arg(kSizes[1])->Arg(kSizes[2])->UseManualTime()->Iterations(2000)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_LatencyPaired)->Name("latency/paired")->Arg(kSizes[0])->Arg(kSizes[1])->Arg(kSizes[2])->UseManualTime()->Iterations(3000)->Repetitions(3)->ReportAggregatesOnly(true);
BENCHMARK(BM_LatencyPlainDataSharing)->Name("latency/layer_plain_datasharing/1048576")->UseManualTime()->Iterations(1000)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_FramePaired)->Name("latency/frame_paired/1048576")->UseManualTime()->Iterations(1000)->Repetitions(3)->ReportAggregatesOnly(true);
BENCHMARK_TEMPLATE(BM_Throughput, LayerSide)->Name("throughput/layer")->Arg(kSizes[0])->Arg(kSizes[1])->Arg(kSizes[2])->Unit(benchmark::kMillisecond)->MinTime(1.0)->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK_TEMPLATE(BM_Throughput, RawSide)->Name("throughput/raw_fastdds")->Arg(kSizes[0])->Arg(kSizes[1])->Arg(kSizes[2])->Unit(benchmark::kMillisecond)->MinTime(1.0)->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);

int main(int argc, char** argv) {
  if (!std::getenv("DAF_DOMAIN_ID")) setenv("DAF_DOMAIN_ID", std::to_string(200 + getpid() % 30).c_str(), 1);
  if (!std::getenv("DAF_TOPIC_PREFIX")) setenv("DAF_TOPIC_PREFIX", ("bench" + std::to_string(getpid()) + "/").c_str(), 1);
  g_options = NodeOptions::from_environment("bench");
  if (argc > 1 && std::strcmp(argv[1], "--echo-layer") == 0) return echo_layer(g_options);
  if (argc > 1 && std::strcmp(argv[1], "--echo-raw") == 0) return echo_raw(g_options);
  const pid_t a = spawn_echo(argv[0], "--echo-layer");
  const pid_t b = spawn_echo(argv[0], "--echo-raw");
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  g_layer.reset();
  g_raw.reset();
  g_plain.reset();
  g_frames.reset();
  for (const pid_t p : {a, b}) {
    kill(p, SIGTERM);
    waitpid(p, nullptr, 0);
  }
  return 0;
}
