#include "daf/runtime/node.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>

#include "daf/runtime/errors.hpp"
#include "daf/runtime/security.hpp"

// Debian's libfastrtps 2.9.1 deletes a StatefulReader through the wrong
// type, inside the library (ASan's new-delete-type-mismatch). Every process
// that makes a Node loads it, so the check is off in those alone; tests and
// fuzz targets without DDS keep it.
// (GCC says ASan by __SANITIZE_ADDRESS__, clang by __has_feature.)
#if defined(__SANITIZE_ADDRESS__)
#define DAF_WITH_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DAF_WITH_ASAN 1
#endif
#endif
#ifdef DAF_WITH_ASAN
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
#endif

namespace daf::runtime {

using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastdds::dds::DomainParticipantQos;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return (v && *v) ? v : nullptr;
}

int parse_domain(const std::string& text, const std::string& where) {
  std::size_t used = 0;
  int value = -1;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || value < 0 || value > kMaxDomainId)
    throw ConfigError(where + ": domain id '" + text + "' is not an integer in 0.." + std::to_string(kMaxDomainId));
  return value;
}

std::uint32_t parse_frame_bytes(const std::string& text, const std::string& where) {
  std::size_t used = 0;
  long long value = -1;
  try {
    value = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size()) throw ConfigError(where + ": '" + text + "' is not an integer number of bytes");
  if (const auto why = frame_bytes_problem(value); !why.empty()) throw ConfigError(where + ": " + why);
  return static_cast<std::uint32_t>(value);
}

// Participant ids held by this process's Nodes: Fast DDS refuses a second
// participant of one process on an id it holds, whatever the domain.
std::mutex ids_mutex;
std::set<int> ids_in_use;
constexpr int kProbedIds = 40;  // the QoS file's maxInitialPeersRange: the ids peers probe

// The first participant id from `from` on that this process does not hold
// and whose shared-memory port files (Fast DDS names them by the RTPS
// unicast ports, 7410 + 250 * domain + 2 * id and one more) do not exist; -1
// when every id the peers probe is taken. The ports a killed process left
// can be broken for whoever opens them next (docs/reliability.md).
int participant_id_without_port_files(int domain, int from) {
  namespace fs = std::filesystem;
  for (int id = from; id < kProbedIds; ++id) {
    const int port = 7410 + 250 * domain + 2 * id;
    if (!ids_in_use.count(id) && !fs::exists("/dev/shm/fastrtps_port" + std::to_string(port)) &&
        !fs::exists("/dev/shm/fastrtps_port" + std::to_string(port + 1)))
      return id;
  }
  return -1;
}

// Fast DDS refuses an id this process already holds outside ids_in_use (a
// udp Node's, which Fast DDS chose itself): the next free id is tried. Another
// process on the same id is not refused (its ports move on, see Node::Node).
eprosima::fastdds::dds::DomainParticipant* create_on_a_fresh_id(int domain, DomainParticipantQos qos,
                                                                eprosima::fastdds::dds::DomainParticipantListener* listener) {
  std::lock_guard<std::mutex> lock(ids_mutex);
  for (int id = participant_id_without_port_files(domain, 0); id >= 0;
       id = participant_id_without_port_files(domain, id + 1)) {
    qos.wire_protocol().participant_id = id;
    if (auto* p = DomainParticipantFactory::get_instance()->create_participant(
            static_cast<eprosima::fastdds::dds::DomainId_t>(domain), qos, listener, eprosima::fastdds::dds::StatusMask::none())) {
      ids_in_use.insert(id);
      return p;
    }
  }
  return nullptr;
}

}  // namespace

NodeOptions NodeOptions::from_environment(const std::string& name) {
  NodeOptions o;
  o.name = name;
  if (const char* d = env("DAF_DOMAIN_ID")) o.domain_id = parse_domain(d, "DAF_DOMAIN_ID");
  if (const char* p = env("DAF_TOPIC_PREFIX")) o.topic_prefix = p;
  if (const char* t = env("DAF_TRANSPORT")) o.transport = t;
  if (const char* q = env("DAF_QOS_FILE")) o.qos_file = q;
  if (const char* d = env("DAF_SECURITY_DIR")) o.security_dir = d;
  if (const char* i = env("DAF_SECURITY_IDENTITY")) o.security_identity = i;
  if (const char* f = env("DAF_FRAME_BYTES")) o.frame_bytes = parse_frame_bytes(f, "DAF_FRAME_BYTES");
  o.validate();
  return o;
}

void NodeOptions::validate() const {
  if (domain_id < 0 || domain_id > kMaxDomainId)
    throw ConfigError("domain id " + std::to_string(domain_id) + " is out of range 0.." +
                      std::to_string(kMaxDomainId));
  if (!is_transport(transport)) throw ConfigError("transport '" + transport + "' is not one of " + kTransports);
  if (const auto why = frame_bytes_problem(frame_bytes); !why.empty()) throw ConfigError("frame_bytes: " + why);
  if (const char c = bad_prefix_char(topic_prefix))
    throw ConfigError("topic prefix '" + topic_prefix + "' holds '" + std::string(1, c) +
                      "': DDS topic names take only letters, digits, '_' and '/'");
}

std::string default_qos_file() {
  if (const char* q = env("DAF_QOS_FILE")) return q;
  return DAF_DEFAULT_QOS_FILE;
}

void load_qos_file(const std::string& file) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(file)) return;
  if (DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK)
    throw ConfigError(file + ": cannot load the QoS profile file (missing or not valid Fast DDS XML)");
  loaded.insert(file);
}

Node::Node(NodeOptions options, eprosima::fastdds::dds::DomainParticipantListener* listener)
    : options_(std::move(options)) {
  options_.validate();
  load_qos_file(options_.qos_file.empty() ? default_qos_file() : options_.qos_file);
  auto* factory = DomainParticipantFactory::get_instance();
  const std::string profile = "daf_" + options_.transport;
  DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw ConfigError("QoS file has no participant profile '" + profile + "'");
  qos.name(options_.name);
  // Take a participant id whose shared-memory port files do not exist, not
  // Fast DDS's lowest free one, which may be a killed process's: a
  // participant on such ports can stay deaf (docs/reliability.md), after a
  // supervisor's restart as after a new launch. Two processes that pick the
  // same id at once are kept apart by Fast DDS, which moves the second to the
  // next id's ports. DAF_PARTICIPANT_ID=fastdds is the ablation.
  const char* choice = env("DAF_PARTICIPANT_ID");
  const bool choose = !(choice && std::string(choice) == "fastdds") && options_.transport != "udp" && options_.transport != "lan_udp";
  if (!options_.security_dir.empty())
    enable_security(qos, security_files(options_.security_dir,
                                        options_.security_identity.empty() ? options_.name : options_.security_identity));
  participant_ = choose ? create_on_a_fresh_id(options_.domain_id, qos, listener) : factory->create_participant(
                                                                    static_cast<eprosima::fastdds::dds::DomainId_t>(options_.domain_id),
                                                                    qos, listener, eprosima::fastdds::dds::StatusMask::none());
  if (!participant_)
    throw DdsError("cannot create a DomainParticipant on domain " + std::to_string(options_.domain_id));
  publisher_ = participant_->create_publisher(eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) {
    factory->delete_participant(participant_);
    throw DdsError("cannot create a DDS publisher or subscriber");
  }
}

Node::~Node() {
  {
    std::lock_guard<std::mutex> lock(ids_mutex);
    ids_in_use.erase(participant_->get_qos().wire_protocol().participant_id);
  }
  // Endpoints must be gone by now; delete_contained_entities catches stragglers.
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

std::string Node::resolve(const std::string& topic) const {
  if (topic.empty()) throw ConfigError("empty topic name");
  return resolved_topic(topic, options_.topic_prefix);
}

eprosima::fastdds::dds::Topic* Node::acquire_topic(const std::string& resolved_name,
                                                   eprosima::fastdds::dds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  auto it = topics_.find(resolved_name);
  if (it != topics_.end()) {
    if (it->second.first->get_type_name() != type.get_type_name())
      throw DdsError("topic '" + resolved_name + "' already has type " + it->second.first->get_type_name() +
                     ", not " + type.get_type_name());
    ++it->second.second;
    return it->second.first;
  }
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK && !participant_->find_type(type.get_type_name()))
    throw DdsError("cannot register type " + type.get_type_name());
  auto* topic = participant_->create_topic(resolved_name, type.get_type_name(), eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
  if (!topic) throw DdsError("cannot create topic '" + resolved_name + "' of type " + type.get_type_name());
  topics_[resolved_name] = {topic, 1};
  return topic;
}

void Node::release_topic(eprosima::fastdds::dds::Topic* topic) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  for (auto it = topics_.begin(); it != topics_.end(); ++it) {
    if (it->second.first != topic) continue;
    if (--it->second.second == 0) {
      participant_->delete_topic(topic);
      topics_.erase(it);
    }
    return;
  }
}

}  // namespace daf::runtime
