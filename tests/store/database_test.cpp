// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>
#include <unistd.h>

#include <SQLiteCpp/SQLiteCpp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>
#include <fstream>
#include <functional>

#include "trackwave/core/error.hpp"
#include "trackwave/store/database.hpp"

namespace trackwave::store {
namespace {

TrackRecord SmallRecord() {
  TrackRecord r;
  r.metadata = {{"line", "L1"}, {"track", "up"}};
  r.travel_direction = TravelDirection::kDecreasing;
  r.source_rows = 7;
  for (int k = 0; k < 2; ++k) {
    Segment s;
    s.start_chainage_m = 100.0 + 50.0 * k;
    s.spacing_m = 0.25;
    s.channels[Channel::kLlLeft] = {0.001, std::nan(""), -0.002};
    s.channels[Channel::kSpeed] = {80.0, 80.0, 80.0};
    r.segments.push_back(s);
  }
  r.repairs.push_back({"gap_split", 1, "gap"});
  return r;
}

TEST(Database, RunRoundTripKeepsSamplesMasksAndProvenance) {
  Database db(":memory:");
  EXPECT_EQ(db.SchemaVersion(), Database::CurrentSchemaVersion());
  const long long id = db.InsertRun({"f.csv", "abc", 10, "trackwave-csv", "{}", 0.5, 100}, SmallRecord());
  EXPECT_EQ(db.FindRunByHash("abc"), id);
  EXPECT_FALSE(db.FindRunByHash("def").has_value());
  const auto rec = db.LoadRecord(id);
  ASSERT_EQ(rec.segments.size(), 2u);
  EXPECT_DOUBLE_EQ(rec.segments[1].start_chainage_m, 150.0);
  EXPECT_DOUBLE_EQ(rec.segments[0].channels.at(Channel::kLlLeft)[2], -0.002);
  EXPECT_TRUE(std::isnan(rec.segments[0].channels.at(Channel::kLlLeft)[1]));
  EXPECT_EQ(rec.travel_direction, TravelDirection::kDecreasing);
  EXPECT_EQ(rec.metadata.at("line"), "L1");
  ASSERT_EQ(rec.repairs.size(), 1u);
  const auto summary = db.GetRun(id);
  ASSERT_TRUE(summary.has_value());
  EXPECT_EQ(summary->line, "L1");
  EXPECT_EQ(summary->segment_count, 2);
  EXPECT_EQ(summary->channels, "ll_left,speed");
  // The same content hash cannot be stored twice.
  EXPECT_THROW(db.InsertRun({"g.csv", "abc", 10, "trackwave-csv", "{}", 0.5, 100}, SmallRecord()), StorageError);
  EXPECT_EQ(db.ListRuns().size(), 1u);
}

TEST(Database, StoredLinesAndTracksListsEachOnceAndSkipsRunsWithoutALine) {
  Database db(":memory:");
  auto with = [](const char* line, const char* track) {
    auto rec = SmallRecord();
    rec.metadata.erase("line");
    rec.metadata.erase("track");
    if (line) rec.metadata["line"] = line;
    if (track) rec.metadata["track"] = track;
    return rec;
  };
  db.InsertRun({"a.csv", "a", 10, "p", "{}", 0.5, 100}, with("L1", "1"));
  db.InsertRun({"b.csv", "b", 10, "p", "{}", 0.5, 100}, with("L1", "1"));  // the same track again
  db.InsertRun({"c.csv", "c", 10, "p", "{}", 0.5, 100}, with("L1", "2"));
  db.InsertRun({"d.csv", "d", 10, "p", "{}", 0.5, 100}, with("L2", nullptr));
  db.InsertRun({"e.csv", "e", 10, "p", "{}", 0.5, 100}, with(nullptr, "1"));  // no line: no reference
  auto got = db.StoredLinesAndTracks();
  std::sort(got.begin(), got.end());
  const std::vector<std::pair<std::string, std::string>> want{{"L1", "1"}, {"L1", "2"}, {"L2", ""}};
  EXPECT_EQ(got, want);
}

TEST(Database, AnalysisReplacesPreviousAndFindingsQuery) {
  Database db(":memory:");
  const long long id = db.InsertRun({"f.csv", "abc", 10, "p", "{}", 0.5, 100}, SmallRecord());
  scoring::ThresholdTable t{"t3", "paper", scoring::ThresholdDirection::kVertical, {{97.2, 110, 0.004}}, {}, ""};
  const long long tid = db.StoreThresholdTable(t, "{}");
  auto loaded = db.LoadThresholdTable("t3");
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->first, tid);
  EXPECT_NEAR(loaded->second.rows[0].management_amplitude_m, 0.004, 1e-15);
  EXPECT_EQ(db.LoadThresholdTable("")->first, tid);
  EXPECT_FALSE(db.LoadThresholdTable("other").has_value());

  scoring::AnalysisResult res;
  res.section_count = 1;
  res.findings.push_back({"long_wave", Channel::kLlLeft, "S110", 0, 200, 105, 0.006, 0.004, 1.5, 3, 97.2, 110, "x"});
  res.findings.push_back({"long_wave", Channel::kLlLeft, "S110", 200, 400, 305, 0.0035, 0.004, 0.875, 1, 97.2, 110, "y"});
  db.StoreAnalysis(id, res, tid, "t3", "{}");
  db.StoreAnalysis(id, res, tid, "t3", "{}");  // replaces, does not duplicate
  EXPECT_EQ(db.QueryFindings(id, std::nullopt, 1).size(), 2u);
  const auto urgent = db.QueryFindings(std::nullopt, std::string("L1"), 3);
  ASSERT_EQ(urgent.size(), 1u);
  EXPECT_NEAR(urgent[0].finding.value_m, 0.006, 1e-12);
  EXPECT_TRUE(db.QueryFindings(std::nullopt, std::string("L2"), 1).empty());
}

TEST(Database, NewerSchemaIsRefusedAndOlderMigrated) {
  const auto path = (std::filesystem::temp_directory_path() / ("trackwave_schema_test_" + std::to_string(getpid()) + ".db")).string();
  std::filesystem::remove(path);
  {
    SQLite::Database raw(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    raw.exec("PRAGMA user_version = 0");
  }
  { Database db(path); EXPECT_EQ(db.SchemaVersion(), Database::CurrentSchemaVersion()); }
  {
    SQLite::Database raw(path, SQLite::OPEN_READWRITE);
    raw.exec("PRAGMA user_version = 99");
  }
  try {
    Database db(path);
    FAIL();
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 99 is newer"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  std::filesystem::remove(path + "-wal");
  std::filesystem::remove(path + "-shm");
}

// Issue 10: every SQLite read error is a StorageError naming the database.
TEST(Database, ReadErrorsAreStorageErrorsNamingTheDatabase) {
  const auto path = std::filesystem::path(TRACKWAVE_BINARY_DIR) / "read_error_test.db";
  std::filesystem::remove(path);
  {
    Database db(path.string());
    db.InsertRun({"f.csv", "abc", 10, "trackwave-csv", "{}", 0.5, 100}, SmallRecord());
  }
  {
    SQLite::Database raw(path.string(), SQLite::OPEN_READWRITE);
    raw.exec("PRAGMA foreign_keys = OFF; DROP TABLE findings; DROP TABLE runs");
  }
  Database db(path.string());
  auto expect_storage_error = [&](const char* what, auto&& f) {
    try {
      f();
      ADD_FAILURE() << what << ": no error";
    } catch (const StorageError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
      EXPECT_NE(msg.find("no such table"), std::string::npos) << msg;
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << ": not a StorageError: " << e.what();
    }
  };
  expect_storage_error("ListRuns", [&] { db.ListRuns(); });
  expect_storage_error("GetRun", [&] { db.GetRun(1); });
  expect_storage_error("FindRunByHash", [&] { db.FindRunByHash("abc"); });
  expect_storage_error("LoadRecord", [&] { db.LoadRecord(1); });
  expect_storage_error("QueryFindings", [&] { db.QueryFindings(std::nullopt, std::nullopt, 1); });
  std::filesystem::remove(path);
}

TEST(Database, ReadOnlyOpenNeverCreatesAFile) {
  const auto path = std::filesystem::path(TRACKWAVE_BINARY_DIR) / "never_created.db";
  std::filesystem::remove(path);
  try {
    Database db(path.string(), OpenMode::kReadOnly);
    ADD_FAILURE() << "opened";
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("no such database"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  // Issue 10: nor does an open for commands that update stored runs (analyze, align).
  try {
    Database db(path.string(), OpenMode::kExisting);
    ADD_FAILURE() << "opened";
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("no such database " + path.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  { Database created(path.string()); }
  { Database existing(path.string(), OpenMode::kExisting); }  // an existing one opens, read-write
  std::filesystem::remove(path);
  std::filesystem::remove(path.string() + "-wal");
  std::filesystem::remove(path.string() + "-shm");
}

TEST(Database, NotADatabaseIsAStorageErrorNamingTheFile) {
  const auto path = std::filesystem::path(TRACKWAVE_BINARY_DIR) / "not_a_db.db";
  {
    std::ofstream f(path);
    f << "chainage_m,ll_left_mm\n0,1\n" << std::string(5000, 'x');
  }
  for (auto mode : {OpenMode::kReadWrite, OpenMode::kReadOnly}) {
    try {
      Database db(path.string(), mode);
      ADD_FAILURE() << "opened";
    } catch (const StorageError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string() + ": not a trackwave database: it is not an SQLite file"),
                std::string::npos) << e.what();
    }
  }
  std::filesystem::remove(path);
}

TEST(Database, AWriterLockedOutPastTheTimeoutGetsDatabaseBusy) {
  const auto path = std::filesystem::path(TRACKWAVE_BINARY_DIR) / "busy_test.db";
  std::filesystem::remove(path);
  Database db(path.string());
  SQLite::Database other(path.string(), SQLite::OPEN_READWRITE);
  other.exec("BEGIN IMMEDIATE");  // holds the write lock
  setenv("TRACKWAVE_BUSY_TIMEOUT_MS", "50", 1);
  Database second(path.string());  // opening needs no write lock: the schema is current
  EXPECT_THROW(second.InsertRun({"f.csv", "abc", 10, "trackwave-csv", "{}", 0.5, 100}, SmallRecord()),
               DatabaseBusyError);
  unsetenv("TRACKWAVE_BUSY_TIMEOUT_MS");
  other.exec("ROLLBACK");
  EXPECT_TRUE(db.ListRuns().empty());  // nothing half-written
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace trackwave::store

namespace trackwave::store {
namespace {

// Issue 10: a damaged JSON column is a StorageError naming the database, table, row and column,
// not a raw nlohmann::json parse error.
TEST(Database, DamagedJsonColumnsNameTheirRow) {
  const auto path = (std::filesystem::path(TRACKWAVE_BINARY_DIR) / "damaged_json.db").string();
  for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(path + s);
  long long run = 0;
  {
    Database db(path);
    run = db.InsertRun({"f.csv", "abc", 10, "p", "{}", 0.5, 100}, SmallRecord());
    scoring::AnalysisResult res;
    res.section_count = 1;
    res.warnings = {"one"};
    db.StoreAnalysis(run, res, std::nullopt, "none", "{}");
    ASSERT_EQ(db.LoadAnalysis(run)->warnings, std::vector<std::string>{"one"});
  }
  auto damage = [&](const std::string& sql) { SQLite::Database(path, SQLite::OPEN_READWRITE).exec(sql); };
  auto expect = [&](const std::function<void()>& f, const std::string& fragment) {
    try {
      f();
      ADD_FAILURE() << "no error for " << fragment;
    } catch (const StorageError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ": table " + fragment), std::string::npos) << e.what();
    }
  };
  Database db(path, OpenMode::kReadOnly);
  const long long analysis = db.LoadAnalysis(run)->id;
  const std::string row = " row id " + std::to_string(analysis);
  damage("UPDATE analyses SET warnings_json = '[\"unterminated'");
  expect([&] { db.LoadAnalysis(run); }, "analyses," + row + ": column warnings_json is damaged (not valid JSON");
  damage("UPDATE analyses SET warnings_json = '[1, 2]'");
  expect([&] { db.LoadAnalysis(run); }, "analyses," + row + ": column warnings_json is damaged (expected a JSON list");
  damage("UPDATE analyses SET warnings_json = '[]', config_json = 'nul'");
  expect([&] { db.LoadAnalysis(run); }, "analyses," + row + ": column config_json is damaged");
  damage("UPDATE runs SET metadata_json = '{\"line\": 7}'");
  expect([&] { db.LoadRecord(run); }, "runs, row id " + std::to_string(run) + ": column metadata_json is damaged");
  damage("UPDATE runs SET metadata_json = '{'");
  expect([&] { db.LoadRecord(run); }, "runs, row id " + std::to_string(run) + ": column metadata_json is damaged");
}

}  // namespace
}  // namespace trackwave::store
