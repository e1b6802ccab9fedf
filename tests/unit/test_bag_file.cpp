// The recording file against rosbag2's sqlite3 layout, read back with plain
// SQL (sqlite3's own API, not our reader), and our reader's order, filter
// and errors.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "bag_file.hpp"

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

}  // namespace
}  // namespace daf::bag
