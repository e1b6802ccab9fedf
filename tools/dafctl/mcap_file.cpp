#include "mcap_file.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <set>

namespace daf::bag {
namespace {

const char kMagic[] = "\x89MCAP0\r\n";  // 8 bytes
constexpr std::size_t kMagicSize = 8;

enum Op : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kStatistics = 0x0B, kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};

// Little-endian fields, as MCAP lays them out.
struct Bytes {
  std::string s;
  Bytes& u8(std::uint8_t v) { return raw(&v, 1); }
  Bytes& u16(std::uint16_t v) { return le(v, 2); }
  Bytes& u32(std::uint32_t v) { return le(v, 4); }
  Bytes& u64(std::uint64_t v) { return le(v, 8); }
  Bytes& str(const std::string& v) { return u32(static_cast<std::uint32_t>(v.size())).raw(v.data(), v.size()); }
  Bytes& raw(const void* p, std::size_t n) {
    s.append(static_cast<const char*>(p), n);
    return *this;
  }
  Bytes& le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
    return *this;
  }
};

std::string record(Op op, const std::string& content) { return Bytes{}.u8(op).u64(content.size()).raw(content.data(), content.size()).s; }

std::uint32_t crc(std::uint32_t c, const std::string& bytes) {
  return static_cast<std::uint32_t>(crc32(c, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

std::string string_map(const std::map<std::string, std::string>& m) {
  Bytes entries;
  for (const auto& [k, v] : m) entries.str(k).str(v);
  return Bytes{}.str(entries.s).s;
}

// Reads the fields of one record's content, never past its end.
class Fields {
 public:
  Fields(const std::string& path, const std::uint8_t* p, std::uint64_t n) : path_(path), p_(p), n_(n) {}
  std::uint64_t le(int bytes) {
    need(static_cast<std::uint64_t>(bytes));
    std::uint64_t v = 0;
    for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p_[at_ + static_cast<std::uint64_t>(i)];
    at_ += static_cast<std::uint64_t>(bytes);
    return v;
  }
  std::string str() {
    const auto n = le(4);
    need(n);
    std::string s(reinterpret_cast<const char*>(p_ + at_), n);
    at_ += n;
    return s;
  }
  std::map<std::string, std::string> string_map() {
    const auto end = at_ + le(4);
    std::map<std::string, std::string> m;
    while (at_ < end) {
      auto k = str();
      m[k] = str();
    }
    return m;
  }
  std::uint64_t at() const { return at_; }
  void need(std::uint64_t n) const {
    if (n > n_ - at_) throw BagError(path_ + ": an MCAP record's field runs past its record");
  }

 private:
  const std::string& path_;
  const std::uint8_t* p_;
  std::uint64_t n_, at_ = 0;
};

}  // namespace

bool is_mcap(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  char head[kMagicSize] = {};
  const bool yes = std::fread(head, 1, kMagicSize, f) == kMagicSize && std::memcmp(head, kMagic, kMagicSize) == 0;
  std::fclose(f);
  return yes;
}

// ---- writer

McapWriter::McapWriter(const std::string& path, std::function<std::string(const std::string&)> schema_of, std::size_t chunk_bytes)
    : path_(path), schema_of_(std::move(schema_of)), chunk_bytes_(chunk_bytes) {
  if (std::filesystem::exists(path)) throw BagError(path + ": exists already (a recording is never overwritten)");
  if (const auto parent = std::filesystem::path(path).parent_path(); !parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) throw BagError(path + ": cannot create its folder: " + ec.message());
  }
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw BagError(path + ": cannot create: " + std::strerror(errno));
  put(std::string(kMagic, kMagicSize));
  put(record(kHeader, Bytes{}.str("").str("daf_stack dafctl record").s));
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (const BagError&) {
  }
}

void McapWriter::put(const std::string& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) throw BagError(path_ + ": cannot write: " + std::strerror(errno));
  data_crc_ = crc(data_crc_, bytes);
  offset_ += bytes.size();
}

std::int64_t McapWriter::add_topic(const std::string& name, const std::string& type, const std::string& qos_profile) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (closed_) throw BagError(path_ + ": add_topic after close");
  auto [it, fresh] = schema_ids_.emplace(type, static_cast<std::uint16_t>(schema_ids_.size() + 1));  // schema id 0 means none
  if (fresh) {
    const auto r = record(kSchema, Bytes{}.u16(it->second).str(type).str("omgidl").str(schema_of_(type)).s);
    put(r);
    schema_records_ += r;
  }
  const auto id = static_cast<std::uint16_t>(sequence_.size() + 1);
  sequence_[id] = 0;
  channel_counts_[id] = 0;
  const auto r = record(kChannel, Bytes{}.u16(id).u16(it->second).str(name).str("cdr").s +
                                      string_map({{"dds_type", type}, {"qos_profile", qos_profile}}));
  put(r);
  channel_records_ += r;
  return id;
}

void McapWriter::write(std::int64_t topic_id, std::int64_t timestamp_ns, const std::uint8_t* data, std::size_t size) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (closed_) throw BagError(path_ + ": write after close");
  const auto channel = static_cast<std::uint16_t>(topic_id);
  if (!sequence_.count(channel)) throw BagError(path_ + ": write to an unknown topic id " + std::to_string(topic_id));
  const auto t = static_cast<std::uint64_t>(timestamp_ns);
  if (chunk_.empty() || t < chunk_start_) chunk_start_ = t;
  if (chunk_.empty() || t > chunk_end_) chunk_end_ = t;
  if (messages_ == 0 || t < start_) start_ = t;
  if (messages_ == 0 || t > end_) end_ = t;
  chunk_index_[channel].emplace_back(t, chunk_.size());
  Bytes m;
  m.u16(channel).u32(sequence_[channel]++).u64(t).u64(t).raw(data, size);
  chunk_ += record(kMessage, m.s);
  ++messages_;
  ++channel_counts_[channel];
  if (chunk_.size() >= chunk_bytes_) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  const auto chunk_start = offset_;
  const auto r = record(kChunk, Bytes{}.u64(chunk_start_).u64(chunk_end_).u64(chunk_.size()).u32(crc(0, chunk_)).str("")
                                    .u64(chunk_.size()).raw(chunk_.data(), chunk_.size()).s);
  put(r);
  Bytes offsets;
  const auto index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    offsets.u16(channel).u64(offset_);
    Bytes e;
    for (const auto& [time, at] : entries) e.u64(time).u64(at);
    put(record(kMessageIndex, Bytes{}.u16(channel).str(e.s).s));
  }
  chunk_indexes_ += record(kChunkIndex, Bytes{}.u64(chunk_start_).u64(chunk_end_).u64(chunk_start).u64(r.size()).str(offsets.s)
                                            .u64(offset_ - index_start).str("").u64(chunk_.size()).u64(chunk_.size()).s);
  ++chunks_;
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (closed_ || !file_) return;
  closed_ = true;
  flush_chunk();
  put(record(kDataEnd, Bytes{}.u32(data_crc_).s));
  const auto summary_start = offset_;
  std::uint32_t summary_crc = 0;
  const auto summary = [&](const std::string& bytes) {
    put(bytes);
    summary_crc = crc(summary_crc, bytes);
  };
  Bytes counts;
  for (const auto& [channel, n] : channel_counts_) counts.u16(channel).u64(n);
  const auto stats = record(kStatistics, Bytes{}.u64(messages_).u16(static_cast<std::uint16_t>(schema_ids_.size()))
                                             .u32(static_cast<std::uint32_t>(sequence_.size())).u32(0).u32(0).u32(chunks_)
                                             .u64(start_).u64(end_).str(counts.s).s);
  // Groups of one opcode each, so the Summary Offsets can point at them.
  struct Group {
    Op op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  for (const auto& [op, bytes] : std::vector<std::pair<Op, const std::string*>>{
           {kSchema, &schema_records_}, {kChannel, &channel_records_}, {kStatistics, &stats}, {kChunkIndex, &chunk_indexes_}}) {
    if (bytes->empty()) continue;
    groups.push_back({op, offset_, bytes->size()});
    summary(*bytes);
  }
  const auto offsets_start = offset_;
  for (const auto& g : groups) summary(record(kSummaryOffset, Bytes{}.u8(g.op).u64(g.start).u64(g.length).s));
  // The footer's CRC covers the summary and the footer up to the CRC itself.
  const auto footer_head = Bytes{}.u8(kFooter).u64(20).u64(summary_start).u64(offsets_start).s;
  summary_crc = crc(summary_crc, footer_head);
  put(footer_head + Bytes{}.u32(summary_crc).s);
  put(std::string(kMagic, kMagicSize));
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok) throw BagError(path_ + ": cannot close: " + std::strerror(errno));
}

// ---- reader

McapReader::McapReader(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) throw BagError(path + ": cannot open: " + std::strerror(errno));
  std::error_code ec;
  size_ = std::filesystem::file_size(path, ec);
  try {
    if (ec || size_ < 2 * kMagicSize || !is_mcap(path)) throw BagError(path + ": not an MCAP file (no magic bytes)");
    scan(kMagicSize, size_, false);
  } catch (...) {
    std::fclose(file_);
    throw;
  }
  std::stable_sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) { return a.log_time < b.log_time; });
  for (auto& t : topics_)
    t.messages = std::count_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.channel == t.id; });
}

McapReader::~McapReader() {
  if (file_) std::fclose(file_);
}

// The records in [at, end): the data section (until Data End or the Footer), or a chunk's records.
void McapReader::scan(std::uint64_t at, std::uint64_t end, bool in_chunk) {
  std::vector<std::uint8_t> content;
  while (at < end) {
    std::uint8_t head[9];
    if (end - at < 9 || std::fseek(file_, static_cast<long>(at), SEEK_SET) != 0 || std::fread(head, 1, 9, file_) != 9)
      throw BagError(path_ + ": cut short at byte " + std::to_string(at) + " (no Data End or Footer record)");
    std::uint64_t length = 0;
    for (int i = 8; i >= 1; --i) length = (length << 8) | head[i];
    const auto start = at + 9;
    if (length > end - start) throw BagError(path_ + ": cut short: the record at byte " + std::to_string(at) + " runs past the end");
    const auto op = head[0];
    at = start + length;
    if (op == kDataEnd || op == kFooter) {
      if (in_chunk) throw BagError(path_ + ": a chunk holds a Data End or Footer record");
      return;  // the summary repeats what the data section held
    }
    if (op != kSchema && op != kChannel && op != kMessage && op != kChunk) continue;  // indexes, attachments, metadata
    // A message's data is read when it is played: only its header now.
    content.resize(op == kMessage ? std::min<std::uint64_t>(length, 22) : length);
    if (std::fread(content.data(), 1, content.size(), file_) != content.size())
      throw BagError(path_ + ": cannot read the record at byte " + std::to_string(start - 9));
    Fields f(path_, content.data(), content.size());
    if (op == kSchema) {
      const auto id = static_cast<std::uint16_t>(f.le(2));
      Schema s;
      s.name = f.str();
      s.encoding = f.str();
      s.data = f.str();
      schemas_[id] = std::move(s);
    } else if (op == kChannel) {
      const auto id = static_cast<std::int64_t>(f.le(2));
      const auto schema = static_cast<std::uint16_t>(f.le(2));
      TopicRecord t;
      t.id = id;
      t.name = f.str();
      t.serialization_format = f.str();
      const auto meta = f.string_map();
      if (t.serialization_format != "cdr")
        throw BagError(path_ + ": channel '" + t.name + "' holds '" + t.serialization_format + "' messages, not CDR");
      if (!schemas_.count(schema)) throw BagError(path_ + ": channel '" + t.name + "' names schema " + std::to_string(schema) + ", not defined before it");
      t.type = meta.count("dds_type") ? meta.at("dds_type") : schemas_.at(schema).name;
      if (meta.count("qos_profile")) t.qos_profile = meta.at("qos_profile");
      if (std::none_of(topics_.begin(), topics_.end(), [&](const TopicRecord& x) { return x.id == id; })) topics_.push_back(t);
      channel_schema_[id] = schema;
    } else if (op == kMessage) {
      Entry e{};
      e.channel = static_cast<std::uint16_t>(f.le(2));
      e.sequence = static_cast<std::uint32_t>(f.le(4));
      e.log_time = f.le(8);
      f.le(8);  // publish time
      e.offset = start + 22;
      e.size = length - 22;
      if (!channel_schema_.count(e.channel))
        throw BagError(path_ + ": a message at byte " + std::to_string(start - 9) + " names channel " + std::to_string(e.channel) + ", not defined before it");
      entries_.push_back(e);
    } else {  // a chunk: its records lie in the file as they are when uncompressed
      if (in_chunk) throw BagError(path_ + ": a chunk inside a chunk");
      f.le(8), f.le(8), f.le(8), f.le(4);
      const auto compression = f.str();
      const auto records = f.le(8);
      if (!compression.empty()) throw BagError(path_ + ": a chunk compressed with '" + compression + "' (only uncompressed chunks are read)");
      f.need(records);
      scan(start + f.at(), start + f.at() + records, true);
    }
  }
  if (!in_chunk) throw BagError(path_ + ": cut short (no Data End or Footer record)");
}

void McapReader::for_each(const std::vector<std::int64_t>& topic_ids, const std::function<bool(const MessageRecord&)>& f) const {
  const std::set<std::int64_t> chosen(topic_ids.begin(), topic_ids.end());
  MessageRecord m;
  for (const auto& e : entries_) {
    if (!chosen.empty() && !chosen.count(e.channel)) continue;
    m.topic_id = e.channel;
    m.timestamp_ns = static_cast<std::int64_t>(e.log_time);
    m.data.resize(e.size);
    if (std::fseek(file_, static_cast<long>(e.offset), SEEK_SET) != 0 || std::fread(m.data.data(), 1, e.size, file_) != e.size)
      throw BagError(path_ + ": cannot read a message at byte " + std::to_string(e.offset));
    if (!f(m)) return;
  }
}

}  // namespace daf::bag
