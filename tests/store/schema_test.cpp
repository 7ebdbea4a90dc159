// SPDX-License-Identifier: GPL-3.0-or-later
// Schema versioning by script number (docs/schema.md): scripts landing out of order, databases
// from before schema_migrations, newer schemas.
#include <gtest/gtest.h>
#include <unistd.h>

#include <SQLiteCpp/SQLiteCpp.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "schema.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/store/database.hpp"

namespace trackwave::store {
namespace {

namespace fs = std::filesystem;

// Script k creates table tK, so applying a script twice fails ("table tK already exists") and
// the tables present show exactly which scripts ran.
SchemaScript Script(int k) {
  char name[32];
  std::snprintf(name, sizeof name, "%03d_t%d.sql", k, k);
  return {name, "CREATE TABLE t" + std::to_string(k) + " (x INTEGER);"};
}
std::vector<SchemaScript> Scripts(std::initializer_list<int> numbers) {
  std::vector<SchemaScript> s;
  for (int k : numbers) s.push_back(Script(k));
  return s;
}

class Schema : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (fs::temp_directory_path() / ("trackwave_schema_" + std::to_string(getpid()) + "_" +
                                          ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".db"))
                .string();
    Remove();
  }
  void TearDown() override { Remove(); }
  void Remove() {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(path_ + suffix);
  }
  SQLite::Database Open() { return SQLite::Database(path_, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE); }
  std::set<int> Applied() {
    auto db = Open();
    return detail::AppliedScriptNumbers(db, "main");
  }
  std::set<int> Tables() {
    auto db = Open();
    std::set<int> t;
    SQLite::Statement q(db, "SELECT name FROM sqlite_master WHERE type = 'table' AND name GLOB 't[0-9]*'");
    while (q.executeStep()) t.insert(std::stoi(q.getColumn(0).getString().substr(1)));
    return t;
  }
  void Migrate(const std::vector<SchemaScript>& scripts) {
    auto db = Open();
    detail::MigrateSchema(db, path_, scripts);
  }
  int UserVersion() { return Open().execAndGet("PRAGMA user_version").getInt(); }
  std::string path_;
};

TEST_F(Schema, NewDatabaseGetsEveryScriptRecordedByNumber) {
  Migrate(Scripts({1, 2, 5}));
  EXPECT_EQ(Applied(), (std::set<int>{1, 2, 5}));
  EXPECT_EQ(Tables(), (std::set<int>{1, 2, 5}));
  EXPECT_EQ(UserVersion(), 5);
  auto db = Open();
  EXPECT_EQ(db.execAndGet("SELECT name FROM schema_migrations WHERE number = 5").getString(), "005_t5.sql");
  EXPECT_FALSE(db.execAndGet("SELECT applied_at FROM schema_migrations WHERE number = 5").isNull());
  Migrate(Scripts({1, 2, 5}));  // nothing to do: applying a script twice would throw
  EXPECT_EQ(Tables(), (std::set<int>{1, 2, 5}));
}

// The gap of the brief: a build with 005 migrated the database; one with 005 and 006 adds 006.
TEST_F(Schema, LaterScriptIsApplied) {
  Migrate(Scripts({1, 2, 3, 4, 5}));
  Migrate(Scripts({1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(Applied(), (std::set<int>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(Tables(), (std::set<int>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(UserVersion(), 6);
}

// Scripts landing out of order: 006 reached the database before 005. Counting scripts would
// have taken user_version 5 for "five scripts applied" and skipped 005.
TEST_F(Schema, ScriptLandingOutOfOrderIsStillApplied) {
  Migrate(Scripts({1, 2, 3, 4, 6}));
  EXPECT_EQ(Applied(), (std::set<int>{1, 2, 3, 4, 6}));
  Migrate(Scripts({1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(Applied(), (std::set<int>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(Tables(), (std::set<int>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(UserVersion(), 6);
}

// A database from before schema_migrations: user_version N means 001..N were applied.
TEST_F(Schema, UserVersionOfAnOlderDatabaseIsRecordedAsItsScripts) {
  {
    auto db = Open();
    for (int k = 1; k <= 4; ++k) db.exec(Script(k).sql);
    db.exec("PRAGMA user_version = 4");
  }
  EXPECT_EQ(Applied(), (std::set<int>{1, 2, 3, 4}));
  Migrate(Scripts({1, 2, 3, 4, 5, 6}));  // would throw re-creating t1..t4
  EXPECT_EQ(Tables(), (std::set<int>{1, 2, 3, 4, 5, 6}));
  auto db = Open();
  EXPECT_EQ(db.execAndGet("SELECT count(*) FROM schema_migrations").getInt(), 6);
  EXPECT_EQ(db.execAndGet("SELECT name FROM schema_migrations WHERE number = 3").getString(), "003_t3.sql");
  EXPECT_TRUE(db.execAndGet("SELECT applied_at FROM schema_migrations WHERE number = 3").isNull());
}

TEST_F(Schema, DatabaseWithAScriptThisBuildLacksIsRefusedUnchanged) {
  Migrate(Scripts({1, 2, 3, 4, 6}));
  // A build that has 005 but not yet 006 (006 landed first elsewhere): newer, refused.
  try {
    Migrate(Scripts({1, 2, 3, 4, 5}));
    FAIL() << "a database with script 006 was accepted by a build without it";
  } catch (const StorageError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path_ + ": database schema version 6 is newer than this trackwave"), std::string::npos) << m;
    EXPECT_NE(m.find("it has schema script 006 that this build lacks"), std::string::npos) << m;
  }
  EXPECT_EQ(Tables(), (std::set<int>{1, 2, 3, 4, 6}));  // 005 not applied
  EXPECT_EQ(Applied(), (std::set<int>{1, 2, 3, 4, 6}));
  {
    auto db = Open();
    EXPECT_THROW(detail::RequireSchema(db, path_, Scripts({1, 2, 3, 4, 5})), StorageError);
  }
  // The newest known number is not enough either: 007 unknown to a build that knows 001-006.
  {
    auto db = Open();
    db.exec("INSERT INTO schema_migrations (number, name) VALUES (7, '007_later.sql')");
  }
  EXPECT_THROW(Migrate(Scripts({1, 2, 3, 4, 5, 6})), StorageError);
}

TEST_F(Schema, DatabaseFromBeforeTheTableWithAHigherUserVersionIsRefused) {
  {  // from before schema_migrations, by a build with more scripts than this one
    auto db = Open();
    db.exec("PRAGMA user_version = 9");
  }
  try {
    Migrate(Scripts({1, 2}));
    FAIL();
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 9 is newer"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(Tables().empty());
}

TEST_F(Schema, ReadersNeedEveryScript) {
  Migrate(Scripts({1, 2, 4}));
  auto db = Open();
  try {
    detail::RequireSchema(db, path_, Scripts({1, 2, 3, 4}));
    FAIL();
  } catch (const StorageError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("older than this trackwave's (it lacks schema script 003"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(detail::RequireSchema(db, path_, Scripts({1, 2, 4})));
}

// A new database is created from the build-time snapshot in one step; it must be the very schema
// the scripts build one by one (every table, index, view and trigger with its SQL, every script
// recorded, the same user_version), and a failing script must leave nothing.
TEST_F(Schema, SnapshotOfANewDatabaseIsTheScriptsSchema) {
  const std::string by_scripts = path_ + ".scripts.db";
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(by_scripts + suffix);
  {
    SQLite::Database raw(by_scripts, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    detail::MigrateSchema(raw, by_scripts, SchemaScripts());  // no snapshot: script by script
  }
  { Database db(path_); }
  auto dump = [](const std::string& path) {
    SQLite::Database db(path, SQLite::OPEN_READONLY);
    std::vector<std::string> rows;
    SQLite::Statement q(db, "SELECT type || ' ' || name || ' ' || tbl_name || ': ' || coalesce(sql, '') FROM "
                            "sqlite_master ORDER BY type, name");
    while (q.executeStep()) rows.push_back(q.getColumn(0).getString());
    SQLite::Statement m(db, "SELECT number || ' ' || name FROM schema_migrations ORDER BY number");
    while (m.executeStep()) rows.push_back("script " + m.getColumn(0).getString());
    rows.push_back("user_version " + db.execAndGet("PRAGMA user_version").getString());
    return rows;
  };
  const auto expected = dump(by_scripts), got = dump(path_);
  EXPECT_GT(expected.size(), 30u);
  EXPECT_EQ(got, expected);
  EXPECT_EQ(Applied(), detail::KnownScriptNumbers());
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(by_scripts + suffix);

  // A snapshot that fails half-way leaves the new database empty, with no script recorded.
  Remove();
  {
    auto raw = Open();
    const std::string broken = "CREATE TABLE a (x);\nCREATE TABLE b (;";
    EXPECT_THROW(detail::MigrateSchema(raw, path_, Scripts({1, 2}), &broken), StorageError);
  }
  EXPECT_TRUE(Applied().empty());
  EXPECT_EQ(Open().execAndGet("SELECT count(*) FROM sqlite_master").getInt(), 0);
}

TEST_F(Schema, NumberUsedTwiceIsALogicError) {
  auto scripts = Scripts({1, 2});
  scripts.push_back({"002_other.sql", "CREATE TABLE other (x);"});
  EXPECT_THROW(detail::ScriptNumbers(scripts), std::logic_error);
}

// The real scripts: a database of the previous release (user_version = 4, no schema_migrations)
// opens without re-running 001-004 and reads as current.
TEST_F(Schema, RealDatabaseFromBeforeTheTableIsAdopted) {
  {
    // A database as the builds before schema_migrations left it: scripts 001-004, user_version 4.
    auto raw = Open();
    std::vector<SchemaScript> before;
    for (const auto& s : SchemaScripts())
      if (detail::ScriptNumber(s.name) <= 4) before.push_back(s);
    detail::MigrateSchema(raw, path_, before);
    raw.exec("DROP TABLE schema_migrations");
    raw.exec("PRAGMA user_version = 4");
  }
  {
    Database db(path_);  // would fail re-creating runs if 001 ran again
    EXPECT_EQ(db.SchemaVersion(), Database::CurrentSchemaVersion());
  }
  EXPECT_NO_THROW(Database(path_, OpenMode::kReadOnly));
  EXPECT_EQ(Applied(), detail::KnownScriptNumbers());
}

}  // namespace
}  // namespace trackwave::store
