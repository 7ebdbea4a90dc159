// SPDX-License-Identifier: GPL-3.0-or-later
// The exit-status rules (docs/commands.md): 0 ok, 1 processing error, 2 usage error (checked
// before any file is opened: nothing read, nothing written), 3 database locked; messages name
// what to fix.
#include <gtest/gtest.h>

#include <SQLiteCpp/SQLiteCpp.h>

#include <unistd.h>

#include <filesystem>

#include "../app/test_support.hpp"
#include "run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using trackwave::testing::RunTrackwave;

class ExitStatus : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = trackwave::testing::FreshTestDir("trackwave_exit");
  }
  void TearDown() override { fs::remove_all(dir_); }
  trackwave::testing::CliResult Run(const std::string& args, const std::string& env = "") {
    return RunTrackwave(args, dir_, env);
  }
  // Files in the scratch folder (outputs, temporaries, databases).
  std::size_t Entries() const {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++n;
    return n;
  }
  fs::path dir_;
};

TEST_F(ExitStatus, UnknownBuiltInProfileIsAUsageErrorInEveryCommand) {
  // simulate exited 1 and psd 2 for the same mistake.
  const std::string v = " --vehicle sample_data/vehicles/crh380.toml";
  auto r = Run("simulate" + v + " --speed 350 --input sample_data/line_a_up.csv --profile nope");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--profile nope"), std::string::npos) << r.err;
  r = Run("psd sample_data/line_a_up.csv --channel ll_left --profile nope");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--profile nope"), std::string::npos) << r.err;
  r = Run("ingest sample_data/line_a_up.csv --db " + (dir_ / "t.db").string() + " --profile nope");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Entries(), 0u);  // no database created
}

TEST_F(ExitStatus, UsageErrorsLeaveNoOutputFile) {
  const auto out = (dir_ / "out.csv").string();
  const std::string v = " --vehicle sample_data/vehicles/crh380.toml";
  for (const std::string& args :
       {"filter sample_data/line_a_up.csv --channel ll_left --band D3 --order 0 --out " + out,
        "filter sample_data/line_a_up.csv --channel ll_left --band 200:70 --out " + out,
        "simulate" + v + " --speed 350 --sine 110:2 --out " + out,
        "simulate" + v + " --speed 0 --sine 110:2:10 --out " + out,
        "simulate" + v + " --speed 350 --sine 110:2:10 --direction up --out " + out,
        "simulate" + v + " --speed 350 --input sample_data/line_a_up.csv --travel up --out " + out,
        "simulate" + v + " --speed 350 --input sample_data/line_a_up.csv --response-band 200:70 --out " + out,
        "generate --model nope --length-m 100 --seed 1 --out " + out,
        "generate --model cn-ballastless-level --length-m -5 --seed 1 --out " + out}) {
    const auto r = Run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_EQ(Entries(), 0u) << args;
  }
}

TEST_F(ExitStatus, PsdSegmentLongerThanTheRecordNamesTheOption) {
  auto r = Run("psd sample_data/line_a_up.csv --channel ll_left --segment-m 900000");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--segment-m 900000 is longer than the longest segment"), std::string::npos) << r.err;
  r = Run("psd sample_data/line_a_up.csv --channel ll_left --segment-m -400");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--segment-m -400"), std::string::npos) << r.err;
}

TEST_F(ExitStatus, ReadersNeverCreateADatabase) {
  const auto db = (dir_ / "absent.db").string();
  // Issue 10: commands that need stored runs (analyze, align) do not create one either.
  for (const std::string& args :
       {"runs --db " + db, "findings --db " + db, "psd --run 1 --db " + db + " --channel ll_left",
        "analyze --db " + db + " --run 1 --thresholds sample_data/thresholds_paper_table3.csv --line-speed-kmh 350",
        "sections --db " + db + " --run 1", "trend --db " + db + " --line L1", "align --db " + db + " --run 2",
        "report --db " + db + " --run 1 --out " + (dir_ / "r.html").string()}) {
    const auto r = Run(args);
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_NE(r.err.find("no such database " + db), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(db)) << args;
  }
}

TEST_F(ExitStatus, DatabaseErrorsNameTheDatabase) {
  // A database whose tables were removed: "no such table: runs" must come with the file name.
  const auto db = (dir_ / "t.db").string();
  ASSERT_EQ(Run("ingest sample_data/line_a_up.csv --db " + db).status, 0);
  {
    SQLite::Database raw(db, SQLite::OPEN_READWRITE);
    raw.exec("PRAGMA foreign_keys = OFF; DROP TABLE findings; DROP TABLE runs");
  }
  const auto r = Run("runs --db " + db);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("database error: " + db + ": listing runs: no such table: runs"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
}

TEST_F(ExitStatus, LockedDatabaseExitsThreeAndChangesNothing) {
  const auto db = (dir_ / "t.db").string();
  ASSERT_EQ(Run("ingest sample_data/line_a_up.csv --db " + db).status, 0);
  SQLite::Database holder(db, SQLite::OPEN_READWRITE);
  holder.exec("BEGIN IMMEDIATE");
  auto r = Run("ingest sample_data/line_a_down_cn_gbk.csv --profile cn-inspection-gbk --db " + db,
               "TRACKWAVE_BUSY_TIMEOUT_MS=200 ");
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find(db), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("locked"), std::string::npos) << r.err;
  holder.exec("ROLLBACK");
  EXPECT_EQ(holder.execAndGet("SELECT count(*) FROM runs").getInt(), 1);
}

}  // namespace
