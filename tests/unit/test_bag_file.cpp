// The recording files: the SQLite one against rosbag2's sqlite3 layout,
// read back with plain SQL (sqlite3's own API, not our reader); the MCAP
// one against the spec's fixed bytes (magic, the Footer's place); our
// readers' order, filter and errors. (Foxglove's own MCAP reader checks
// our files in the integration test test_mcap_recording.)
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "bag_file.hpp"
#include "mcap_file.hpp"

namespace daf::bag {
namespace {

namespace fs = std::filesystem;

std::string temp_bag(const char* name) {
  const auto p = fs::temp_directory_path() / (std::string(name) + "_" + std::to_string(getpid()) + ".db3");
  fs::remove(p);
  return p.string();
}

// Column names of a table, by SQLite's own pragma.
std::vector<std::string> columns(sqlite3* db, const std::string& table) {
  std::vector<std::string> out;
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, ("PRAGMA table_info(" + table + ")").c_str(), -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW) out.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(s, 1)));
  sqlite3_finalize(s);
  return out;
}

// Both writers' tests write 452 messages: an action (topic 2) at 100 ns
// after a pose at 300 ns, then 450 more from 1000 ns on.
void expect_452_messages_in_time_order(const Reader& r) {
  std::vector<std::int64_t> stamps;
  r.for_each({}, [&](const MessageRecord& m) {
    stamps.push_back(m.timestamp_ns);
    return true;
  });
  ASSERT_EQ(stamps.size(), 452u);
  EXPECT_EQ(stamps[0], 100);  // the action, written second, is oldest
  EXPECT_EQ(stamps[1], 300);
  EXPECT_TRUE(std::is_sorted(stamps.begin(), stamps.end()));
  int actions = 0;
  r.for_each({r.topics()[1].id}, [&](const MessageRecord& m) {
    EXPECT_EQ(m.data, std::vector<std::uint8_t>{9});
    ++actions;
    return true;
  });
  EXPECT_EQ(actions, 1);
}

TEST(BagFile, LaidOutLikeRosbag2AndReadBackInTimeOrder) {
  const auto path = temp_bag("bag_layout");
  {
    BagWriter w(path);
    const auto a = w.add_topic("p/pose", "daf_msgs::Pose2D", "latched");
    const auto b = w.add_topic("p/action", "daf_msgs::AgentAction", "command");
    const std::uint8_t x[3] = {1, 2, 3}, y[1] = {9};
    w.write(a, 300, x, 3);
    w.write(b, 100, y, 1);
    for (int i = 0; i < 450; ++i) w.write(a, 1000 + i, x, 1 + i % 3);  // across several batches
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  EXPECT_EQ(columns(db, "topics"), (std::vector<std::string>{"id", "name", "type", "serialization_format", "offered_qos_profiles"}));
  EXPECT_EQ(columns(db, "messages"), (std::vector<std::string>{"id", "topic_id", "timestamp", "data"}));
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "SELECT COUNT(*), SUM(length(data)) FROM messages", -1, &s, nullptr);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(s, 0), 452);
  EXPECT_EQ(sqlite3_column_int(s, 1), 3 + 1 + 150 * (1 + 2 + 3));
  sqlite3_finalize(s);
  sqlite3_close(db);

  const BagReader r(path);
  ASSERT_EQ(r.topics().size(), 2u);
  EXPECT_EQ(r.topics()[0].name, "p/pose");
  EXPECT_EQ(r.topics()[0].type, "daf_msgs::Pose2D");
  EXPECT_EQ(r.topics()[0].serialization_format, "cdr");
  EXPECT_EQ(r.topics()[0].qos_profile, "latched");
  EXPECT_EQ(r.topics()[0].messages, 451);
  expect_452_messages_in_time_order(r);
  fs::remove(path);
}

TEST(BagFile, BadFilesAreNamedErrorsAndNothingIsOverwritten) {
  const auto path = temp_bag("bag_bad");
  std::ofstream(path) << "not a database";
  try {
    BagWriter w(path);
    ADD_FAILURE() << "an existing file was opened for writing";
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find("exists already"), std::string::npos) << e.what();
  }
  try {
    const BagReader r(path);
    ADD_FAILURE() << "a text file was read as a recording";
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  fs::remove(path);
  EXPECT_THROW(BagReader("/nonexistent/x.db3"), BagError);
}

std::string temp_mcap(const char* name) {
  const auto p = fs::temp_directory_path() / (std::string(name) + "_" + std::to_string(getpid()) + ".mcap");
  fs::remove(p);
  return p.string();
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::uint64_t le64(const std::string& b, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b.at(at + static_cast<std::size_t>(i)));
  return v;
}

// A small chunk size, so the messages span several chunks.
void write_three_topics(const std::string& path) {
  McapWriter w(path, [](const std::string& type) { return "// schema of " + type; }, 1000);
  const auto a = w.add_topic("p/pose", "daf_msgs::Pose2D", "latched");
  const auto b = w.add_topic("p/action", "daf_msgs::AgentAction", "command");
  const auto c = w.add_topic("p/pose2", "daf_msgs::Pose2D", "stream");  // a second channel of one schema
  const std::uint8_t x[3] = {1, 2, 3}, y[1] = {9};
  w.write(a, 300, x, 3);
  w.write(b, 100, y, 1);
  for (int i = 0; i < 450; ++i) w.write(i % 2 ? a : c, 1000 + i, x, 1 + i % 3);
}

TEST(McapFile, SpecBytesAndReadBackInTimeOrder) {
  const auto path = temp_mcap("mcap_layout");
  write_three_topics(path);
  const auto b = bytes_of(path);
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(b.size(), 45u);
  EXPECT_EQ(b.substr(0, 8), magic);
  EXPECT_EQ(b.substr(b.size() - 8), magic);
  // The Footer: opcode 0x02, length 20, then summary_start inside the file, before the footer.
  const auto footer = b.size() - 8 - 29;
  EXPECT_EQ(static_cast<unsigned char>(b[footer]), 0x02);
  EXPECT_EQ(le64(b, footer + 1), 20u);
  const auto summary_start = le64(b, footer + 9), offsets_start = le64(b, footer + 17);
  EXPECT_LT(summary_start, offsets_start);
  EXPECT_LT(offsets_start, footer);
  EXPECT_EQ(static_cast<unsigned char>(b[summary_start]), 0x03);  // the summary starts with the schemas
  // Data End (0x0F, length 4) right before the summary.
  EXPECT_EQ(static_cast<unsigned char>(b[summary_start - 13]), 0x0F);

  const McapReader r(path);
  ASSERT_EQ(r.topics().size(), 3u);
  EXPECT_EQ(r.topics()[0].name, "p/pose");
  EXPECT_EQ(r.topics()[0].type, "daf_msgs::Pose2D");
  EXPECT_EQ(r.topics()[0].serialization_format, "cdr");
  EXPECT_EQ(r.topics()[0].qos_profile, "latched");
  EXPECT_EQ(r.topics()[0].messages, 226);
  EXPECT_EQ(r.topics()[2].messages, 225);
  EXPECT_EQ(r.schema_of(r.topics()[2].id).data, "// schema of daf_msgs::Pose2D");
  EXPECT_EQ(r.schema_of(r.topics()[1].id).encoding, "omgidl");
  expect_452_messages_in_time_order(r);
  // open_recording tells the formats apart by their first bytes.
  EXPECT_EQ(open_recording(path)->topics().size(), 3u);
  fs::remove(path);
}

TEST(McapFile, BadFilesAreNamedErrorsAndNothingIsOverwritten) {
  const auto path = temp_mcap("mcap_bad");
  write_three_topics(path);
  EXPECT_THROW(McapWriter(path, [](const std::string&) { return std::string(); }), BagError);
  const auto whole = bytes_of(path);
  const auto expect_error = [&](const std::string& bytes, const std::string& says) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    try {
      const McapReader r(path);
      ADD_FAILURE() << "read a file that should fail with '" << says << "'";
    } catch (const BagError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  expect_error(whole.substr(0, whole.size() / 2), "cut short");
  expect_error("not an MCAP file at all", "not an MCAP file");
  // The first chunk's compression, a string after its 28 bytes of times, size and CRC, says zstd.
  auto compressed = whole;
  std::size_t chunk = 8;  // walk the records (opcode, length) to the first chunk
  while (chunk < compressed.size() && compressed[chunk] != 0x06) chunk += 9 + le64(compressed, chunk + 1);
  ASSERT_LT(chunk, compressed.size());
  const auto name_at = chunk + 9 + 28;
  ASSERT_EQ(compressed.substr(name_at, 4), std::string(4, '\0'));  // "" today
  compressed.replace(name_at, 4, std::string("\x04\0\0\0zstd", 8));
  expect_error(compressed, "compressed with 'zstd'");
  fs::remove(path);
}

}  // namespace
}  // namespace daf::bag
