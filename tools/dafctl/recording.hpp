#pragma once
// A recording of topics: what dafctl record writes and dafctl play reads,
// in either of two formats (no DDS here):
//   sqlite  rosbag2's sqlite3 layout (bag_file.hpp), readable with plain SQL;
//   mcap    MCAP (mcap_file.hpp), ROS 2's default bag format, which Foxglove
//           and Lichtblick open, with each channel's OMG IDL schema inside.
// Messages are CDR bytes exactly as they were on the wire.
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace daf::bag {

class BagError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TopicRecord {
  std::int64_t id = 0;
  std::string name, type, serialization_format = "cdr", qos_profile;
  std::int64_t messages = 0;
};

struct MessageRecord {
  std::int64_t topic_id = 0;
  std::int64_t timestamp_ns = 0;
  std::vector<std::uint8_t> data;
};

class Writer {
 public:
  virtual ~Writer() = default;
  // A topic of DDS type `type` (its IDL name, "daf_msgs::RgbdFrame") offered with the runtime's QoS profile.
  virtual std::int64_t add_topic(const std::string& name, const std::string& type, const std::string& qos_profile) = 0;
  // Thread-safe.
  virtual void write(std::int64_t topic_id, std::int64_t timestamp_ns, const std::uint8_t* data, std::size_t size) = 0;
  // Makes the file complete; the destructor does it too.
  virtual void close() = 0;
};

class Reader {
 public:
  virtual ~Reader() = default;
  virtual const std::vector<TopicRecord>& topics() const = 0;
  // Every message of the chosen topics (all when empty), oldest first; f returns false to stop.
  virtual void for_each(const std::vector<std::int64_t>& topic_ids, const std::function<bool(const MessageRecord&)>& f) const = 0;
};

enum class Format { sqlite, mcap };

// "sqlite" or "mcap"; anything else is a BagError naming it.
Format format_named(const std::string& name);

// Creates `path` in `format`; an existing file is an error (nothing is overwritten).
// `schema_of(type)` gives an MCAP channel's OMG IDL schema text.
std::unique_ptr<Writer> create_recording(const std::string& path, Format format,
                                         std::function<std::string(const std::string& type)> schema_of);

// Opens a recording of either format, told apart by its first bytes.
std::unique_ptr<Reader> open_recording(const std::string& path);

}  // namespace daf::bag
