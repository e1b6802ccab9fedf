#include "bag_file.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <mutex>

namespace daf::bag {
namespace {

constexpr int kBatch = 200;  // messages per transaction: one fsync per batch, not per message

[[noreturn]] void fail(const std::string& path, sqlite3* db, const std::string& what) {
  throw BagError(path + ": " + what + (db ? std::string(": ") + sqlite3_errmsg(db) : std::string()));
}

}  // namespace

struct BagWriter::Lock {
  std::mutex m;
};

BagWriter::BagWriter(const std::string& path) : path_(path), lock_(std::make_unique<Lock>()) {
  if (std::filesystem::exists(path)) throw BagError(path + ": exists already (a recording is never overwritten)");
  if (const auto parent = std::filesystem::path(path).parent_path(); !parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);  // a recording's folder need not exist yet
    if (ec) throw BagError(path + ": cannot create its folder: " + ec.message());
  }
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagError(path + ": cannot create: " + why);
  }
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA synchronous=NORMAL");
  exec("CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL)");
  exec("INSERT INTO schema VALUES (3, 'none: daf_stack')");
  exec("CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
       "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL)");
  exec("CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL, data BLOB NOT NULL)");
  exec("CREATE INDEX timestamp_idx ON messages (timestamp ASC)");
  if (sqlite3_prepare_v2(db_, "INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)", -1, &insert_, nullptr) != SQLITE_OK)
    fail(path_, db_, "cannot prepare the insert");
  exec("BEGIN");
}

BagWriter::~BagWriter() {
  try {
    close();
  } catch (const BagError&) {
  }
}

void BagWriter::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err ? err : "unknown error";
    sqlite3_free(err);
    throw BagError(path_ + ": " + sql + ": " + why);
  }
}

std::int64_t BagWriter::add_topic(const std::string& name, const std::string& type, const std::string& qos_profile) {
  std::lock_guard<std::mutex> g(lock_->m);
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db_, "INSERT INTO topics (name, type, serialization_format, offered_qos_profiles) VALUES (?, ?, 'cdr', ?)", -1,
                         &s, nullptr) != SQLITE_OK)
    fail(path_, db_, "cannot add topic " + name);
  sqlite3_bind_text(s, 1, name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s, 2, type.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s, 3, qos_profile.c_str(), -1, SQLITE_TRANSIENT);
  const int rc = sqlite3_step(s);
  sqlite3_finalize(s);
  if (rc != SQLITE_DONE) fail(path_, db_, "cannot add topic " + name);
  return sqlite3_last_insert_rowid(db_);
}

void BagWriter::write(std::int64_t topic_id, std::int64_t timestamp_ns, const std::uint8_t* data, std::size_t size) {
  std::lock_guard<std::mutex> g(lock_->m);
  if (!db_) throw BagError(path_ + ": written after close");
  sqlite3_bind_int64(insert_, 1, topic_id);
  sqlite3_bind_int64(insert_, 2, timestamp_ns);
  sqlite3_bind_blob64(insert_, 3, data, size, SQLITE_TRANSIENT);
  const int rc = sqlite3_step(insert_);
  sqlite3_reset(insert_);
  if (rc != SQLITE_DONE) fail(path_, db_, "cannot write a message");
  if (++pending_ >= kBatch) {
    exec("COMMIT");
    exec("BEGIN");
    pending_ = 0;
  }
}

void BagWriter::close() {
  std::lock_guard<std::mutex> g(lock_->m);
  if (!db_) return;
  sqlite3_finalize(insert_);
  insert_ = nullptr;
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, "COMMIT; PRAGMA wal_checkpoint(TRUNCATE);", nullptr, nullptr, &err);
  const std::string why = err ? err : "";
  sqlite3_free(err);
  sqlite3_close(db_);
  db_ = nullptr;
  if (rc != SQLITE_OK) throw BagError(path_ + ": cannot commit the last messages: " + why);
}

BagReader::BagReader(const std::string& path) : path_(path) {
  if (!std::filesystem::is_regular_file(path)) throw BagError(path + ": no such file");
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagError(path + ": cannot open: " + why);
  }
  sqlite3_stmt* s = nullptr;
  const char* sql =
      "SELECT t.id, t.name, t.type, t.serialization_format, t.offered_qos_profiles, "
      "(SELECT COUNT(*) FROM messages m WHERE m.topic_id = t.id) FROM topics t ORDER BY t.id";
  if (sqlite3_prepare_v2(db_, sql, -1, &s, nullptr) != SQLITE_OK) {
    const std::string why = sqlite3_errmsg(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagError(path + ": not a recording (no topics and messages tables): " + why);
  }
  const auto text = [&](int col) {
    const auto* t = sqlite3_column_text(s, col);
    return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
  };
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW)
    topics_.push_back({sqlite3_column_int64(s, 0), text(1), text(2), text(3), text(4), sqlite3_column_int64(s, 5)});
  sqlite3_finalize(s);
  if (rc != SQLITE_DONE) {
    const std::string why = sqlite3_errmsg(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagError(path + ": cannot read the topics: " + why);
  }
}

BagReader::~BagReader() { sqlite3_close(db_); }

void BagReader::for_each(const std::vector<std::int64_t>& topic_ids, const std::function<bool(const MessageRecord&)>& f) const {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db_, "SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id", -1, &s, nullptr) != SQLITE_OK)
    fail(path_, db_, "cannot read the messages");
  MessageRecord m;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    m.topic_id = sqlite3_column_int64(s, 0);
    if (!topic_ids.empty() && std::find(topic_ids.begin(), topic_ids.end(), m.topic_id) == topic_ids.end()) continue;
    m.timestamp_ns = sqlite3_column_int64(s, 1);
    const auto* blob = static_cast<const std::uint8_t*>(sqlite3_column_blob(s, 2));
    m.data.assign(blob, blob + sqlite3_column_bytes(s, 2));
    if (!f(m)) break;
  }
  sqlite3_finalize(s);
  if (rc != SQLITE_DONE && rc != SQLITE_ROW) fail(path_, db_, "cannot read the messages");
}

}  // namespace daf::bag
