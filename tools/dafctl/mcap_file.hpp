#pragma once
// Recordings in MCAP (https://mcap.dev/spec), the format Foxglove and
// Lichtblick open and ROS 2 records by default. What dafctl record writes:
//   Header (profile "", library "daf_stack"), then per topic a Schema
//   (encoding "omgidl", name the type, data the IDL text) and a Channel
//   (message encoding "cdr", metadata {dds_type, qos_profile}); messages in
//   uncompressed Chunks of about 4 MB, each followed by its Message Indexes;
//   Data End with the data section's CRC; a Summary of the schemas, the
//   channels, the Statistics and the Chunk Indexes, its Summary Offsets, the
//   Footer. So streaming and indexed readers both read it.
// The reader takes any MCAP file with uncompressed chunks (or none) whose
// messages are CDR. No DDS here.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "recording.hpp"

namespace daf::bag {

class McapWriter final : public Writer {
 public:
  // Creates `path` (an existing file is an error). `schema_of(type)` is the IDL text of a type's schema.
  McapWriter(const std::string& path, std::function<std::string(const std::string& type)> schema_of,
             std::size_t chunk_bytes = std::size_t{4} << 20);
  ~McapWriter() override;
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  std::int64_t add_topic(const std::string& name, const std::string& type, const std::string& qos_profile) override;
  void write(std::int64_t topic_id, std::int64_t timestamp_ns, const std::uint8_t* data, std::size_t size) override;
  void close() override;

 private:
  void put(const std::string& bytes);  // to the file; counted into the data section's CRC until Data End
  void flush_chunk();
  std::string path_;
  std::function<std::string(const std::string&)> schema_of_;
  std::size_t chunk_bytes_;
  std::FILE* file_ = nullptr;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::mutex mutex_;
  std::map<std::string, std::uint16_t> schema_ids_;  // type -> schema id
  std::string schema_records_, channel_records_;     // copies for the summary
  std::map<std::uint16_t, std::uint32_t> sequence_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  // The open chunk: its records, message times and per-channel index.
  std::string chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::string chunk_indexes_;  // Chunk Index records, for the summary
  std::uint64_t messages_ = 0, start_ = 0, end_ = 0;
  std::uint32_t chunks_ = 0;
  bool closed_ = false;
};

class McapReader final : public Reader {
 public:
  // Reads the data section once (an index of every message); a file that is
  // not MCAP, is cut short, or holds compressed chunks is a BagError naming what.
  explicit McapReader(const std::string& path);
  ~McapReader() override;
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  const std::vector<TopicRecord>& topics() const override { return topics_; }
  void for_each(const std::vector<std::int64_t>& topic_ids, const std::function<bool(const MessageRecord&)>& f) const override;
  // A channel's schema: its name, encoding and text, by topic id.
  struct Schema {
    std::string name, encoding, data;
  };
  const Schema& schema_of(std::int64_t topic_id) const { return schemas_.at(channel_schema_.at(topic_id)); }

 private:
  struct Entry {
    std::uint64_t log_time;
    std::uint32_t sequence;
    std::uint16_t channel;
    std::uint64_t offset, size;  // of the message's data in the file
  };
  void scan(std::uint64_t at, std::uint64_t end, bool in_chunk);
  std::string path_;
  std::FILE* file_ = nullptr;
  std::uint64_t size_ = 0;
  std::vector<TopicRecord> topics_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::int64_t, std::uint16_t> channel_schema_;
  std::vector<Entry> entries_;
};

// True when the file starts with MCAP's magic bytes.
bool is_mcap(const std::string& path);

}  // namespace daf::bag
