#pragma once
// Recorded messages in an SQLite file laid out like rosbag2's sqlite3
// storage, so its tools and plain SQL can read it:
//   topics(id, name, type, serialization_format, offered_qos_profiles)
//   messages(id, topic_id, timestamp, data)   timestamp: ns, data: CDR
// plus rosbag2's schema(schema_version, ros_distro) table. Our
// offered_qos_profiles holds the runtime's QoS profile name (docs/reliability.md).
// No DDS here: dafctl record and play (bag_commands) feed it.
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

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

class BagWriter {
 public:
  // Creates `path`; an existing file is an error (nothing is overwritten).
  explicit BagWriter(const std::string& path);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  std::int64_t add_topic(const std::string& name, const std::string& type, const std::string& qos_profile);
  // Thread-safe. Commits in batches; close() (or the destructor) commits the rest.
  void write(std::int64_t topic_id, std::int64_t timestamp_ns, const std::uint8_t* data, std::size_t size);
  void close();

 private:
  void exec(const char* sql);
  std::string path_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  int pending_ = 0;
  struct Lock;
  std::unique_ptr<Lock> lock_;
};

class BagReader {
 public:
  // Opens read-only; a file that is not such a bag is a BagError naming it.
  explicit BagReader(const std::string& path);
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  const std::vector<TopicRecord>& topics() const { return topics_; }
  // Every message of the chosen topics (all when empty), oldest first.
  void for_each(const std::vector<std::int64_t>& topic_ids, const std::function<bool(const MessageRecord&)>& f) const;

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
  std::vector<TopicRecord> topics_;
};

}  // namespace daf::bag
