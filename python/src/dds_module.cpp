// daf.dds: the stack's messages (idl/) as Python objects, and a participant
// of the project's own runtime (components/runtime) that publishes and
// subscribes them, so a Python agent or simulator joins the DDS bus with
// the same QoS profiles, transports, domains and validation as the C++.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <memory>
#include <optional>
#include <type_traits>

#include "arrays.hpp"
#include "daf/config/config_error.hpp"
#include "daf/runtime/message_json.hpp"
#include "daf/runtime/message_types.hpp"
#include "daf/runtime/message_validation.hpp"
#include "daf/runtime/node.hpp"
#include "daf/runtime/publisher.hpp"
#include "daf/runtime/subscriber.hpp"

namespace daf::python {
namespace {

template <class V>
struct is_vector : std::false_type {};
template <class E, class A>
struct is_vector<std::vector<E, A>> : std::true_type {};
template <class V>
struct is_array : std::false_type {};
template <class E, std::size_t N>
struct is_array<std::array<E, N>> : std::true_type {};

// Numbers in a sequence or array cross as numpy arrays.
template <class V>
constexpr bool numeric_elements() {
  if constexpr (is_vector<V>::value || is_array<V>::value) return std::is_arithmetic_v<typename V::value_type>;
  return false;
}

// One field of a generated type (fastddsgen: T& name() and name(const T&)).
// Numeric sequences and arrays read as numpy views of the message's own
// memory (no copy; they live as long as the message) and are assigned from
// numpy arrays of the same dtype; nested structs read by reference; the
// rest (numbers, strings, enums, sequences of structs) by value.
template <class C, class Get>
void field(py::class_<C>& cls, const char* name, Get get) {
  using V = std::remove_reference_t<decltype(get(std::declval<C&>()))>;
  if constexpr (numeric_elements<V>()) {
    using E = typename V::value_type;
    cls.def_property(
        name,
        [get](py::object self) {
          auto& v = get(self.cast<C&>());
          return view_array<E>(v.data(), {static_cast<py::ssize_t>(v.size())}, self);
        },
        [get, name](C& c, const py::array& a) {
          const auto arr = checked_array<E>(a, std::string(name));
          auto& v = get(c);
          if constexpr (is_array<V>::value) {
            if (static_cast<std::size_t>(arr.size()) != v.size())
              throw py::value_error(std::string(name) + " holds " + std::to_string(v.size()) + " values, got " +
                                    std::to_string(arr.size()));
            std::copy(arr.data(), arr.data() + arr.size(), v.begin());
          } else {
            v.assign(arr.data(), arr.data() + arr.size());
          }
        });
  } else if constexpr (std::is_class_v<V> && !std::is_same_v<V, std::string> && !is_vector<V>::value) {
    cls.def_property(
        name, [get](C& c) -> V& { return get(c); }, [get](C& c, const V& v) { get(c) = v; });
  } else {
    cls.def_property(
        name, [get](C& c) { return get(c); }, [get](C& c, const V& v) { get(c) = v; });
  }
}

#define DAF_FIELD(cls, C, f) field<C>(cls, #f, [](C& c) -> auto& { return c.f(); })

template <class C>
py::class_<C> message(py::module_& m, const char* name) {
  py::class_<C> cls(m, name);
  cls.def(py::init<>());
  cls.def(py::init<const C&>(), "A copy.");
  cls.def("__eq__", [](const C& a, const C& b) { return a == b; });
  return cls;
}

// The top-level messages: their JSON (as `dafctl topic echo --full`) and their validation.
template <class C>
void top_level(py::class_<C>& cls) {
  cls.def("to_json", [](const C& c, bool full) { return runtime::to_json(c, {full}).dump(); }, py::arg("full") = true);
  cls.def("__repr__", [](const C& c) { return runtime::to_json(c).dump(); });
  cls.def("validate", [](const C& c) { return runtime::validate_message(c); },
          "'' when the message is valid, else why not (what every subscriber checks).");
  cls.attr("TYPE_NAME") = std::string(runtime::MessageTraits<C>::type_name);
}

void bind_messages(py::module_& m) {
  using namespace daf_msgs;
  auto header = message<MessageHeader>(m, "MessageHeader");
  DAF_FIELD(header, MessageHeader, stamp_ns);
  DAF_FIELD(header, MessageHeader, frame_id);
  DAF_FIELD(header, MessageHeader, episode_id);
  DAF_FIELD(header, MessageHeader, seq);
  auto grid = message<GridInfo>(m, "GridInfo");
  DAF_FIELD(grid, GridInfo, resolution);
  DAF_FIELD(grid, GridInfo, origin_x);
  DAF_FIELD(grid, GridInfo, origin_y);
  DAF_FIELD(grid, GridInfo, origin_yaw);
  DAF_FIELD(grid, GridInfo, width);
  DAF_FIELD(grid, GridInfo, height);
  auto pose3 = message<Pose3D>(m, "Pose3D");
  DAF_FIELD(pose3, Pose3D, x);
  DAF_FIELD(pose3, Pose3D, y);
  DAF_FIELD(pose3, Pose3D, z);
  DAF_FIELD(pose3, Pose3D, qw);
  DAF_FIELD(pose3, Pose3D, qx);
  DAF_FIELD(pose3, Pose3D, qy);
  DAF_FIELD(pose3, Pose3D, qz);

  auto pose = message<Pose2D>(m, "Pose2D");
  DAF_FIELD(pose, Pose2D, header);
  DAF_FIELD(pose, Pose2D, x);
  DAF_FIELD(pose, Pose2D, y);
  DAF_FIELD(pose, Pose2D, yaw);
  top_level(pose);

  py::enum_<ActionType>(m, "ActionType")
      .value("MOVE_FORWARD", MOVE_FORWARD)
      .value("TURN_LEFT", TURN_LEFT)
      .value("TURN_RIGHT", TURN_RIGHT)
      .value("FOUND", FOUND)
      .value("TORSO_UP", TORSO_UP)
      .value("TORSO_DOWN", TORSO_DOWN);
  auto action = message<AgentAction>(m, "AgentAction");
  DAF_FIELD(action, AgentAction, header);
  DAF_FIELD(action, AgentAction, action);
  DAF_FIELD(action, AgentAction, step);
  top_level(action);

  auto audio = message<BinauralAudio>(m, "BinauralAudio");
  DAF_FIELD(audio, BinauralAudio, header);
  DAF_FIELD(audio, BinauralAudio, sample_rate);
  DAF_FIELD(audio, BinauralAudio, channels);
  DAF_FIELD(audio, BinauralAudio, samples);
  DAF_FIELD(audio, BinauralAudio, listener_valid);
  DAF_FIELD(audio, BinauralAudio, listener_x);
  DAF_FIELD(audio, BinauralAudio, listener_y);
  DAF_FIELD(audio, BinauralAudio, listener_yaw);
  top_level(audio);

  auto intr = message<CameraIntrinsics>(m, "CameraIntrinsics");
  DAF_FIELD(intr, CameraIntrinsics, fx);
  DAF_FIELD(intr, CameraIntrinsics, fy);
  DAF_FIELD(intr, CameraIntrinsics, cx);
  DAF_FIELD(intr, CameraIntrinsics, cy);
  auto rgbd = message<RgbdFrame>(m, "RgbdFrame");
  DAF_FIELD(rgbd, RgbdFrame, header);
  DAF_FIELD(rgbd, RgbdFrame, width);
  DAF_FIELD(rgbd, RgbdFrame, height);
  DAF_FIELD(rgbd, RgbdFrame, intrinsics);
  DAF_FIELD(rgbd, RgbdFrame, camera_pose);
  DAF_FIELD(rgbd, RgbdFrame, rgb);
  DAF_FIELD(rgbd, RgbdFrame, depth);
  DAF_FIELD(rgbd, RgbdFrame, category);
  DAF_FIELD(rgbd, RgbdFrame, instance);
  top_level(rgbd);

  auto occ = message<OccupancyGrid>(m, "OccupancyGrid");
  DAF_FIELD(occ, OccupancyGrid, header);
  DAF_FIELD(occ, OccupancyGrid, info);
  DAF_FIELD(occ, OccupancyGrid, cells);
  DAF_FIELD(occ, OccupancyGrid, confidence);
  top_level(occ);
  auto sem = message<SemanticGrid>(m, "SemanticGrid");
  DAF_FIELD(sem, SemanticGrid, header);
  DAF_FIELD(sem, SemanticGrid, info);
  DAF_FIELD(sem, SemanticGrid, num_categories);
  DAF_FIELD(sem, SemanticGrid, category);
  DAF_FIELD(sem, SemanticGrid, confidence);
  top_level(sem);
  auto cand = message<ObjectCandidate>(m, "ObjectCandidate");
  DAF_FIELD(cand, ObjectCandidate, x);
  DAF_FIELD(cand, ObjectCandidate, y);
  DAF_FIELD(cand, ObjectCandidate, category);
  DAF_FIELD(cand, ObjectCandidate, category_prob);
  DAF_FIELD(cand, ObjectCandidate, score);
  DAF_FIELD(cand, ObjectCandidate, cells);
  auto cands = message<ObjectCandidates>(m, "ObjectCandidates");
  DAF_FIELD(cands, ObjectCandidates, header);
  DAF_FIELD(cands, ObjectCandidates, candidates);
  top_level(cands);
  auto minimum = message<LossMinimum>(m, "LossMinimum");
  DAF_FIELD(minimum, LossMinimum, x);
  DAF_FIELD(minimum, LossMinimum, y);
  DAF_FIELD(minimum, LossMinimum, value);
  auto loss = message<LossMap>(m, "LossMap");
  DAF_FIELD(loss, LossMap, header);
  DAF_FIELD(loss, LossMap, info);
  DAF_FIELD(loss, LossMap, values);
  DAF_FIELD(loss, LossMap, minima);
  DAF_FIELD(loss, LossMap, probability);
  DAF_FIELD(loss, LossMap, belief_x);
  DAF_FIELD(loss, LossMap, belief_y);
  top_level(loss);

  auto inf = message<SoundInference>(m, "SoundInference");
  DAF_FIELD(inf, SoundInference, header);
  DAF_FIELD(inf, SoundInference, method);
  DAF_FIELD(inf, SoundInference, category_prob);
  DAF_FIELD(inf, SoundInference, material_prob);
  DAF_FIELD(inf, SoundInference, ego_x);
  DAF_FIELD(inf, SoundInference, ego_y);
  DAF_FIELD(inf, SoundInference, global_x);
  DAF_FIELD(inf, SoundInference, global_y);
  DAF_FIELD(inf, SoundInference, latent_mean);
  DAF_FIELD(inf, SoundInference, latent_std);
  top_level(inf);

  auto start = message<EpisodeStart>(m, "EpisodeStart");
  DAF_FIELD(start, EpisodeStart, header);
  DAF_FIELD(start, EpisodeStart, scene_id);
  DAF_FIELD(start, EpisodeStart, room_family);
  DAF_FIELD(start, EpisodeStart, seed);
  DAF_FIELD(start, EpisodeStart, max_steps);
  DAF_FIELD(start, EpisodeStart, max_found_claims);
  top_level(start);
  auto metrics = message<EpisodeMetrics>(m, "EpisodeMetrics");
  DAF_FIELD(metrics, EpisodeMetrics, spl);
  DAF_FIELD(metrics, EpisodeMetrics, sna);
  DAF_FIELD(metrics, EpisodeMetrics, spl_toolkit);
  DAF_FIELD(metrics, EpisodeMetrics, sna_toolkit);
  DAF_FIELD(metrics, EpisodeMetrics, path_length);
  DAF_FIELD(metrics, EpisodeMetrics, shortest_path);
  DAF_FIELD(metrics, EpisodeMetrics, actions);
  DAF_FIELD(metrics, EpisodeMetrics, min_actions);
  DAF_FIELD(metrics, EpisodeMetrics, collisions);
  DAF_FIELD(metrics, EpisodeMetrics, found_claims);
  DAF_FIELD(metrics, EpisodeMetrics, final_distance);
  auto status = message<EpisodeStatus>(m, "EpisodeStatus");
  DAF_FIELD(status, EpisodeStatus, header);
  DAF_FIELD(status, EpisodeStatus, scene_id);
  DAF_FIELD(status, EpisodeStatus, room_family);
  DAF_FIELD(status, EpisodeStatus, seed);
  DAF_FIELD(status, EpisodeStatus, steps);
  DAF_FIELD(status, EpisodeStatus, done);
  DAF_FIELD(status, EpisodeStatus, success);
  DAF_FIELD(status, EpisodeStatus, reason);
  DAF_FIELD(status, EpisodeStatus, metrics);
  top_level(status);

  py::enum_<HealthState>(m, "HealthState")
      .value("STARTING", STARTING)
      .value("OK", OK)
      .value("DEGRADED", DEGRADED)
      .value("ERROR", ERROR)
      .value("STOPPING", STOPPING);
  auto health = message<ComponentHealth>(m, "ComponentHealth");
  DAF_FIELD(health, ComponentHealth, header);
  DAF_FIELD(health, ComponentHealth, name);
  DAF_FIELD(health, ComponentHealth, state);
  DAF_FIELD(health, ComponentHealth, last_error);
  DAF_FIELD(health, ComponentHealth, errors);
  DAF_FIELD(health, ComponentHealth, dropped_messages);
  DAF_FIELD(health, ComponentHealth, pid);
  top_level(health);

  auto blob = message<Blob>(m, "Blob");
  DAF_FIELD(blob, Blob, header);
  DAF_FIELD(blob, Blob, data);
  top_level(blob);
  auto plain = message<PlainBlob>(m, "PlainBlob");
  DAF_FIELD(plain, PlainBlob, stamp_ns);
  DAF_FIELD(plain, PlainBlob, seq);
  DAF_FIELD(plain, PlainBlob, size);
  DAF_FIELD(plain, PlainBlob, data);
  top_level(plain);
}

std::chrono::milliseconds ms(double seconds) {
  if (!(seconds >= 0)) throw py::value_error("a timeout is seconds >= 0, got " + std::to_string(seconds));
  return std::chrono::milliseconds(static_cast<long long>(seconds * 1000));
}

template <class T>
void bind_endpoints(py::module_& m, const std::string& type) {
  using Pub = runtime::Publisher<T>;
  using Sub = runtime::Subscriber<T>;
  py::class_<Pub>(m, (type + "Publisher").c_str())
      .def_property_readonly("topic", &Pub::topic_name)
      .def("publish", [](Pub& p, const T& msg) {
        if (const auto why = runtime::validate_message(msg); !why.empty())
          throw py::value_error("not published: " + why);
        py::gil_scoped_release unlocked;
        return p.publish(msg);
      }, py::arg("message"), "Writes a valid message; False when the writer's flow control timed out.")
      .def_property_readonly("matched", &Pub::matched)
      .def("wait_for_subscribers", [](const Pub& p, int n, double timeout) {
        const auto t = ms(timeout);
        py::gil_scoped_release unlocked;
        return p.wait_for_subscribers(n, t);
      }, py::arg("count") = 1, py::arg("timeout") = 10.0);
  py::class_<Sub>(m, (type + "Subscriber").c_str())
      .def_property_readonly("topic", &Sub::topic_name)
      .def("take", [](Sub& s, double timeout) -> std::optional<T> {
        const auto t = ms(timeout);
        py::gil_scoped_release unlocked;
        return s.take(t);
      }, py::arg("timeout") = 0.0, "The next valid message, or None after TIMEOUT seconds (invalid ones are reported and skipped).")
      .def_property_readonly("matched", &Sub::matched)
      .def_property_readonly("rejected", &Sub::rejected)
      .def("wait_for_publishers", [](const Sub& s, int n, double timeout) {
        const auto t = ms(timeout);
        py::gil_scoped_release unlocked;
        return s.wait_for_publishers(n, t);
      }, py::arg("count") = 1, py::arg("timeout") = 10.0);
}

// A participant: its options from DAF_DOMAIN_ID, DAF_TOPIC_PREFIX, ... as
// every process takes them, each overridden by an argument given.
class PyNode {
 public:
  PyNode(const std::string& name, std::optional<int> domain, std::optional<std::string> prefix,
         std::optional<std::string> transport) {
    auto o = runtime::NodeOptions::from_environment(name);
    if (domain) o.domain_id = *domain;
    if (prefix) o.topic_prefix = *prefix;
    if (transport) o.transport = *transport;
    o.validate();
    py::gil_scoped_release unlocked;
    node_ = std::make_unique<runtime::Node>(o);
  }
  runtime::Node& open() { return *node_; }

 private:
  std::unique_ptr<runtime::Node> node_;
};

// The endpoint of the message class `type`: the one C++ type whose binding it is.
template <bool kWriter>
py::object make_endpoint(PyNode& n, const py::type& type, const std::string& topic, const std::string& profile) {
  py::object made;
  runtime::for_each_message_type([&](auto tag, int) {
    using T = typename decltype(tag)::type;
    if (made || !type.is(py::type::of<T>())) return;
    auto& node = n.open();
    py::gil_scoped_release unlocked;
    if constexpr (kWriter) {
      auto p = node.make_publisher<T>(topic, profile);
      py::gil_scoped_acquire locked;
      made = py::cast(std::move(p));
    } else {
      auto s = node.make_subscriber<T>(topic, profile);
      py::gil_scoped_acquire locked;
      made = py::cast(std::move(s));
    }
  });
  if (!made)
    throw py::type_error("not a message type of the stack: " + py::str(py::object(type)).cast<std::string>() +
                         " (use daf.dds.Pose2D, daf.dds.RgbdFrame, ...)");
  return made;
}

}  // namespace
}  // namespace daf::python

PYBIND11_MODULE(_dds, m) {
  using namespace daf::python;
  m.doc() = "The stack's messages and a DDS participant of its runtime (docs/python.md).";
  errors_as_value_error<daf::config::ConfigError>();
  bind_messages(m);
  daf::runtime::for_each_message_type([&](auto tag, int) {
    using T = typename decltype(tag)::type;
    const std::string full = daf::runtime::MessageTraits<T>::type_name;  // daf_msgs::Pose2D
    bind_endpoints<T>(m, full.substr(full.rfind(':') + 1));
  });
  py::class_<PyNode>(m, "Node", "A participant of the stack's runtime (components/runtime/node.hpp).")
      .def(py::init<const std::string&, std::optional<int>, std::optional<std::string>, std::optional<std::string>>(),
           py::arg("name"), py::arg("domain") = py::none(), py::arg("prefix") = py::none(), py::arg("transport") = py::none(),
           "NAME's participant; DOMAIN, PREFIX and TRANSPORT default to DAF_DOMAIN_ID, DAF_TOPIC_PREFIX and "
           "DAF_TRANSPORT, else 0, '' and loopback.")
      .def("publisher", &make_endpoint<true>, py::arg("type"), py::arg("topic"), py::arg("profile"),
           py::keep_alive<0, 1>(), "A writer of TYPE on TOPIC (under the prefix) with the QoS PROFILE (latched, command, ...).")
      .def("subscriber", &make_endpoint<false>, py::arg("type"), py::arg("topic"), py::arg("profile"),
           py::keep_alive<0, 1>(), "A reader of TYPE on TOPIC with the QoS PROFILE.")
      .def("resolve", [](PyNode& n, const std::string& t) { return n.open().resolve(t); }, py::arg("topic"))
      .def_property_readonly("domain", [](PyNode& n) { return n.open().options().domain_id; });
}
