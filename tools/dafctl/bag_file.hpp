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
#include <string>
#include <vector>

#include "recording.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace daf::bag {

class BagWriter final : public Writer {
 public:
  // Creates `path`; an existing file is an error (nothing is overwritten).
  explicit BagWriter(const std::string& path);
  ~BagWriter() override;
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  std::int64_t add_topic(const std::string& name, const std::string& type, const std::string& qos_profile) override;
  // Thread-safe. Commits in batches; close() (or the destructor) commits the rest.
  void write(std::int64_t topic_id, std::int64_t timestamp_ns, const std::uint8_t* data, std::size_t size) override;
  void close() override;

 private:
  void exec(const char* sql);
  std::string path_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  int pending_ = 0;
  struct Lock;
  std::unique_ptr<Lock> lock_;
};

class BagReader final : public Reader {
 public:
  // Opens read-only; a file that is not such a bag is a BagError naming it.
  explicit BagReader(const std::string& path);
  ~BagReader() override;
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  const std::vector<TopicRecord>& topics() const override { return topics_; }
  void for_each(const std::vector<std::int64_t>& topic_ids, const std::function<bool(const MessageRecord&)>& f) const override;

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
  std::vector<TopicRecord> topics_;
};

}  // namespace daf::bag
