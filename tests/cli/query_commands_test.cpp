// SPDX-License-Identifier: GPL-3.0-or-later
// The query commands (runs, findings) and how every command opens a database:
// each finding in its own unit, unknown runs and lines refused, a foreign SQLite database
// refused untouched, read-only databases readable, the busy timeout validated. End to end
// through the binary.
#include <gtest/gtest.h>

#include <SQLiteCpp/SQLiteCpp.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../app/test_support.hpp"
#include "run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using trackwave::testing::CliResult;

std::vector<std::string> SplitCsv(const std::string& row) {
  std::vector<std::string> f(1);
  for (char c : row) {
    if (c == ',') f.emplace_back();
    else f.back() += c;
  }
  return f;
}

class QueryCommands : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = trackwave::testing::FreshTestDir("trackwave_query"); }
  void TearDown() override { fs::remove_all(dir_); }
  CliResult Run(const std::string& args, const std::string& env = "") {
    return trackwave::testing::RunTrackwave(args, dir_, env);
  }
  std::string Db(const std::string& name = "t.db") const { return (dir_ / name).string(); }
  fs::path dir_;
};

// Before e964728 a response finding (a carbody acceleration, 1.30 m/s^2)
// read 1299.396 in value_mm. Now geometry findings fill value_mm/limit_mm, response findings
// value_ms2/limit_ms2 (new columns at the end), the other pair empty.
TEST_F(QueryCommands, FindingsCsvCarriesEachFindingInItsOwnUnit) {
  ASSERT_EQ(Run("ingest sample_data/line_a_up.csv --db " + Db()).status, 0);
  const auto a = Run("analyze --db " + Db() + " --run 1 --thresholds sample_data/thresholds_paper_table3.csv "
                     "--vehicle sample_data/vehicles/crh380.toml --line-speeds sample_data/line_speeds.csv");
  ASSERT_EQ(a.status, 0) << a.err;
  const auto r = Run("findings --db " + Db() + " --format csv");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::string header, row;
  std::getline(lines, header);
  EXPECT_EQ(header, "id,run_id,line,kind,channel,band,section_start_m,section_end_m,chainage_m,value_mm,limit_mm,ratio,"
                    "severity,severity_name,speed_kmh,sensitive_wavelength_m,value_ms2,limit_ms2,wavelength_m,structure,"
                    "start_margin_m,end_margin_m,planned_from_run");
  int geometry = 0, response = 0;
  while (std::getline(lines, row)) {
    const auto f = SplitCsv(row);
    ASSERT_EQ(f.size(), 23u) << row;
    EXPECT_EQ(f[22], "") << row;  // a measured run
    const double ratio = std::stod(f[11]);
    if (f[3] == "response") {
      ++response;
      EXPECT_EQ(f[9], "") << row;
      EXPECT_EQ(f[10], "") << row;
      const double value = std::stod(f[16]), limit = std::stod(f[17]);
      EXPECT_DOUBLE_EQ(limit, 1.0) << row;  // analyze's default allowable vertical acceleration
      // A carbody acceleration of a ratio's size in m/s^2 (0.5-5), not 1000x it; the printed
      // ratio is rounded to 0.001, the value to 0.0001.
      EXPECT_NEAR(std::abs(value) / limit, ratio, 1e-3) << row;
      EXPECT_LT(std::abs(value), 10.0) << row;
    } else {
      ++geometry;
      EXPECT_EQ(f[16], "") << row;
      EXPECT_EQ(f[17], "") << row;
      EXPECT_NEAR(std::abs(std::stod(f[9])) / std::stod(f[10]), ratio, 2e-3) << row;
    }
  }
  EXPECT_GT(geometry, 0);
  EXPECT_GT(response, 0);
  // The table gives a response finding in m/s2 too.
  const auto t = Run("findings --db " + Db());
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find(" m/s2  allowable 1.00 m/s2"), std::string::npos) << t.out;
}

// Repro 6: another program's SQLite database is refused by every command that opens a
// database, naming the file and what it holds, with exit 1 and the file byte for byte as it was
// (analyze added trackwave's 18 tables, ingest of a missing file too, merge into its SOURCE).
TEST_F(QueryCommands, AnotherProgramsDatabaseIsRefusedAndLeftAsItWas) {
  const std::string other = Db("other.db");
  {
    SQLite::Database d(other, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    d.exec("CREATE TABLE users (id INTEGER PRIMARY KEY, name TEXT); INSERT INTO users (name) VALUES ('ann')");
  }
  const std::string before = trackwave::testing::SlurpFile(other);
  ASSERT_EQ(Run("ingest sample_data/line_a_up.csv --db " + Db("good.db")).status, 0);
  fs::create_directories(dir_ / "inbox");
  fs::copy_file(fs::path(TRACKWAVE_SOURCE_DIR) / "sample_data" / "line_a_up.csv", dir_ / "inbox" / "a.csv");
  const std::string scoring = " --thresholds sample_data/thresholds_paper_table3.csv --line-speed-kmh 350";
  const std::vector<std::string> commands = {
      "ingest sample_data/line_a_up.csv --db " + other,
      "ingest /nonexistent.csv --db " + other,
      "analyze --db " + other + " --all --line-speed-kmh 350",
      "runs --db " + other,
      "findings --db " + other,
      "sections --db " + other + " --run 1",
      "trend --db " + other + " --line HSR-A",
      "report --db " + other + " --run 1 --out " + Db("r.html"),
      "psd --run 1 --db " + other + " --channel ll_left",
      "align --db " + other + " --run 1",
      "merge --into " + Db("n.db") + " " + other,
      "merge --into " + other + " " + Db("good.db"),
      "thresholds --vehicle sample_data/vehicles/crh380.toml --speeds 350 --wavelengths 100:120:10 --db " + other,
      "batch --inbox " + (dir_ / "inbox").string() + " --db " + other + " --done " + (dir_ / "done").string() +
          " --quarantine " + (dir_ / "q").string() + scoring,
  };
  for (const auto& c : commands) {
    const auto r = Run(c, "TRACKWAVE_TRACE=1 ");
    EXPECT_EQ(r.status, 1) << c << "\n" << r.out << r.err;
    // thresholds names the database before its sweep, which can take minutes, not after it.
    EXPECT_EQ(r.err.find("thresholds: sweep begun"), std::string::npos) << c << "\n" << r.err;
    EXPECT_NE(r.err.find(other + ": not a trackwave database: it is another program's SQLite database (1 table: "
                                 "users)"),
              std::string::npos)
        << c << "\n" << r.err;
    EXPECT_EQ(trackwave::testing::SlurpFile(other), before) << c;
    EXPECT_FALSE(fs::exists(other + "-wal")) << c;
    EXPECT_FALSE(fs::exists(Db("n.db"))) << c;  // merge checks its sources before creating its target
  }
  EXPECT_TRUE(fs::exists(dir_ / "inbox" / "a.csv"));  // the batch moved nothing
}

// An empty file is a new database for the commands that create one, and refused by the others.
TEST_F(QueryCommands, AnEmptyFileIsANewDatabaseOnlyForTheCommandsThatCreateOne) {
  const std::string db = Db("empty.db");
  { std::ofstream touch(db); }
  for (const std::string& c : {"analyze --db " + db + " --all --line-speed-kmh 350", "runs --db " + db,
                              "findings --db " + db}) {
    const auto r = Run(c);
    EXPECT_EQ(r.status, 1) << c;
    EXPECT_NE(r.err.find(db + ": not a trackwave database: it is an empty SQLite database"), std::string::npos) << r.err;
    EXPECT_EQ(fs::file_size(db), 0u) << c;
  }
  ASSERT_EQ(Run("ingest sample_data/line_a_up.csv --db " + db).status, 0);
  EXPECT_EQ(Run("runs --db " + db).status, 0);
}

// A file with bytes that are not SQLite's header is refused by every command and left as it was:
// SQLite alone opens a file shorter than its header (one letter) as an empty database, which a
// creating command would overwrite.
TEST_F(QueryCommands, AFileThatIsNotSqliteIsRefusedAndLeftAsItWas) {
  fs::create_directories(dir_ / "inbox");
  fs::copy_file(fs::path(TRACKWAVE_SOURCE_DIR) / "sample_data" / "line_a_up.csv", dir_ / "inbox" / "a.csv");
  ASSERT_EQ(Run("ingest sample_data/line_a_up.csv --db " + Db("good.db")).status, 0);
  for (const std::string content : {"x", "notes\n", "SQLite format 2\n"}) {
    const std::string db = Db("text.db");
    { std::ofstream(db, std::ios::binary) << content; }
    const std::vector<std::string> commands = {
        "ingest sample_data/line_a_up.csv --db " + db,
        "thresholds --vehicle sample_data/vehicles/crh380.toml --speeds 350 --wavelengths 100:120:10 --db " + db,
        "merge --into " + db + " " + Db("good.db"),
        "merge --into " + Db("n.db") + " " + db,
        "batch --inbox " + (dir_ / "inbox").string() + " --db " + db + " --done " + (dir_ / "done").string() +
            " --quarantine " + (dir_ / "q").string() + " --thresholds sample_data/thresholds_paper_table3.csv",
        "runs --db " + db,
        "analyze --db " + db + " --all --line-speed-kmh 350",
    };
    for (const auto& c : commands) {
      const auto r = Run(c);
      EXPECT_EQ(r.status, 1) << c << "\n" << r.err;
      EXPECT_NE(r.err.find(db + ": not a trackwave database: it is not an SQLite file"), std::string::npos)
          << c << "\n" << r.err;
      EXPECT_EQ(trackwave::testing::SlurpFile(db), content) << c;
      EXPECT_FALSE(fs::exists(db + "-wal")) << c;
      EXPECT_FALSE(fs::exists(Db("n.db"))) << c;
    }
  }
  EXPECT_TRUE(fs::exists(dir_ / "inbox" / "a.csv"));  // the batch moved nothing
}

// A failed ingest or merge leaves no new database behind; an existing one keeps its runs.
TEST_F(QueryCommands, AFailedIngestOrMergeLeavesNoNewDatabase) {
  auto r = Run("ingest /nonexistent.csv --db " + Db("a.db"));
  EXPECT_EQ(r.status, 1);
  EXPECT_FALSE(fs::exists(Db("a.db")));
  // A bad file (read, then refused) too.
  {
    std::ofstream bad(dir_ / "bad.csv");
    bad << "chainage_m,ll_left_mm\n0,1\nzero,2\n";
  }
  r = Run("ingest " + (dir_ / "bad.csv").string() + " --db " + Db("b.db"));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_FALSE(fs::exists(Db("b.db")));
  EXPECT_FALSE(fs::exists(Db("b.db-wal")));
  // One good file of two: the database stays, with that run.
  r = Run("ingest /nonexistent.csv sample_data/line_a_up.csv --db " + Db("c.db"));
  EXPECT_EQ(r.status, 1);
  ASSERT_TRUE(fs::exists(Db("c.db")));
  EXPECT_EQ(Run("runs --db " + Db("c.db")).status, 0);
  r = Run("merge --into " + Db("m.db") + " " + Db("nonexistent.db"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no such database " + Db("nonexistent.db")), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Db("m.db")));
  r = Run("merge --into " + Db("m.db"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("give the databases to merge after --into DB"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Db("m.db")));
  // A missing second source: nothing merged from the first either, no target.
  r = Run("merge --into " + Db("m.db") + " " + Db("c.db") + " " + Db("nonexistent.db"));
  EXPECT_EQ(r.status, 1);
  EXPECT_FALSE(fs::exists(Db("m.db")));
}

// merge opens its sources read-only: a source of an older schema is merged from an upgraded
// temporary copy and stays as it was (merge migrated it, and wrote content hashes into it).
TEST_F(QueryCommands, MergeNeverChangesItsSources) {
  ASSERT_EQ(Run("ingest sample_data/line_a_up.csv --db " + Db("s.db")).status, 0);
  ASSERT_EQ(Run("analyze --db " + Db("s.db") + " --all --thresholds sample_data/thresholds_paper_table3.csv "
                "--line-speed-kmh 350").status, 0);
  {  // As if stored by a build before db/019 (section_stats.near_edge) and before the content hashes.
    SQLite::Database d(Db("s.db"), SQLite::OPEN_READWRITE);
    d.exec("UPDATE threshold_tables SET content_sha256 = NULL");
    d.exec("ALTER TABLE section_stats DROP COLUMN near_edge");
    d.exec("DELETE FROM schema_migrations WHERE number = 19");
    d.exec("PRAGMA user_version = 18");
    d.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  }
  const std::string before = trackwave::testing::SlurpFile(Db("s.db"));
  const auto r = Run("merge --into " + Db("n.db") + " " + Db("s.db"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("1 runs added"), std::string::npos) << r.out;
  EXPECT_EQ(trackwave::testing::SlurpFile(Db("s.db")), before);
  SQLite::Database s(Db("s.db"), SQLite::OPEN_READONLY);
  // The paper's table, unchanged (the model's check of its rows is not stored).
  EXPECT_EQ(s.execAndGet("SELECT count(*) FROM threshold_tables WHERE content_sha256 IS NULL").getInt(), 1);
  // The merged table has its hash; merging again adds nothing.
  const auto again = Run("merge --into " + Db("n.db") + " " + Db("s.db"));
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find("0 runs added, 1 already present; 0 threshold"), std::string::npos) << again.out;
}

// Item 5: a busy timeout that is not whole milliseconds from 0 to 3600000 is refused before any
// database is opened (exit 2), naming the variable, the value and the range; it was ignored.
TEST_F(QueryCommands, ABadBusyTimeoutIsAUsageError) {
  ASSERT_EQ(Run("ingest sample_data/line_a_up.csv --db " + Db()).status, 0);
  for (const std::string v : {"abc", "-5", "99999999999", "3600001", "", " 7", "1.5"}) {
    const auto r = Run("runs --db " + Db(), "TRACKWAVE_BUSY_TIMEOUT_MS='" + v + "' ");
    EXPECT_EQ(r.status, 2) << "'" << v << "'";
    EXPECT_NE(r.err.find("TRACKWAVE_BUSY_TIMEOUT_MS=" + v + ": expected whole milliseconds from 0 to 3600000"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.out, "");
  }
  for (const std::string v : {"0", "250", "3600000"})
    EXPECT_EQ(Run("runs --db " + Db(), "TRACKWAVE_BUSY_TIMEOUT_MS=" + v + " ").status, 0) << v;
}

// A thread count in TRACKWAVE_THREADS that is not one (core::ThreadCount) is refused before any
// database is opened (exit 2), naming the variable, the value and the range.
TEST_F(QueryCommands, ABadThreadCountIsAUsageError) {
  ASSERT_EQ(Run("ingest sample_data/line_a_up.csv --db " + Db()).status, 0);
  for (const std::string v : {"0", "-1", "two", "", "1025"}) {
    const auto r = Run("runs --db " + Db(), "TRACKWAVE_THREADS='" + v + "' ");
    EXPECT_EQ(r.status, 2) << "'" << v << "'";
    EXPECT_NE(r.err.find("TRACKWAVE_THREADS=" + v + ": expected a whole number of threads from 1 to 1024"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.out, "");
  }
  EXPECT_EQ(Run("runs --db " + Db(), "TRACKWAVE_THREADS=1 ").status, 0);
}

// Item 4 (repro 9): a database in a directory the user cannot write (a backup on a read-only
// mount) is read by the read-only commands: opened immutable when no write-ahead log holds
// commits; a non-empty -wal there is refused, naming it. Needs a user the directory refuses:
// run as root, the commands run as nobody (from a copy of the binary it can reach, wherever
// the checkout lives); as another user, the directory's mode does it.
TEST_F(QueryCommands, ReadOnlyCommandsReadADatabaseInAReadOnlyDirectory) {
  const fs::path ro = dir_ / "ro";
  fs::create_directories(ro);
  const std::string db = (ro / "t.db").string();
  ASSERT_EQ(Run("ingest sample_data/line_a_up.csv --db " + db).status, 0);
  ASSERT_EQ(Run("analyze --db " + db + " --all --thresholds sample_data/thresholds_paper_table3.csv "
                "--line-speed-kmh 350").status, 0);
  ASSERT_FALSE(fs::exists(db + "-wal"));  // the last connection checkpointed and removed it
  const std::string expected_runs = Run("runs --db " + db).out;
  const std::string expected_findings = Run("findings --db " + db + " --format csv").out;
  // Readers in a writable directory leave an empty -wal and a -shm; a backup copies the file.
  fs::remove(db + "-wal");
  fs::remove(db + "-shm");
  // A copy with a -wal that holds a commit (a copy taken while a writer was busy).
  const std::string walled = (ro / "w.db").string();
  {
    fs::copy_file(db, walled);
    SQLite::Database w(walled, SQLite::OPEN_READWRITE);
    w.exec("PRAGMA wal_autocheckpoint = 0");
    w.exec("UPDATE runs SET line = 'X' WHERE id = 1");
    fs::copy_file(walled + "-wal", (dir_ / "w.db-wal").string());
  }
  fs::copy_file(dir_ / "w.db-wal", walled + "-wal", fs::copy_options::overwrite_existing);
  fs::remove(walled + "-shm");
  std::string as, exe = TRACKWAVE_EXE;  // the user the commands run as, and its binary
  if (::geteuid() == 0) {
    as = "runuser -u nobody -- ";
    exe = trackwave::testing::ExeForUser(as, dir_ / "bin");
    if (exe.empty())
      GTEST_SKIP() << "nobody cannot run a copy of trackwave in " << (dir_ / "bin")
                   << ": a directory above it is closed to other users; set TMPDIR to one every user can reach";
    ASSERT_EQ(std::system(("chown -R nobody " + dir_.string()).c_str()), 0);
  }
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                          fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  auto run_as = [&](const std::string& args) {
    // RunTrackwave puts the binary after `env`: the user switch goes there.
    return trackwave::testing::RunTrackwave(args, dir_, as, exe);
  };
  auto r = run_as("runs --db " + db);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, expected_runs);
  r = run_as("findings --db " + db + " --format csv");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, expected_findings);
  EXPECT_GT(r.out.size(), 200u);
  r = run_as("sections --db " + db + " --run 1 --format csv");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(run_as("trend --db " + db + " --line HSR-A").status, 0);
  r = run_as("runs --db " + walled);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(walled + ": cannot read it: its write-ahead log " + walled + "-wal holds commits"),
            std::string::npos)
      << r.err;
  fs::permissions(ro, fs::perms::owner_all);
}

// Item 3 (repro 8): an unknown run or line is an error naming what the database has, as in
// sections, report, align and trend; it read as "0 findings" with exit 0, like a clean run.
TEST_F(QueryCommands, AnUnknownRunOrLineIsAnErrorNamingWhatIsStored) {
  ASSERT_EQ(Run("ingest sample_data/line_a_up.csv --db " + Db()).status, 0);
  ASSERT_EQ(Run("ingest sample_data/line_a_down_cn_gbk.csv --db " + Db()).status, 0);
  struct Case {
    std::string args, message;
  };
  for (const auto& c : std::vector<Case>{
           {"findings --db " + Db() + " --run 99", Db() + ": no run with id 99 (it has runs 1-2)"},
           {"findings --db " + Db() + " --line NOPE", Db() + ": no runs of line \"NOPE\" (lines: HSR-A)"},
           {"findings --db " + Db() + " --run 1 --line NOPE --format csv", "no runs of line \"NOPE\""},
           {"runs --db " + Db() + " --line NOPE --format json", Db() + ": no runs of line \"NOPE\" (lines: HSR-A)"}}) {
    const auto r = Run(c.args);
    EXPECT_EQ(r.status, 1) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(r.out, "") << c.args;
  }
  // Known ones: exit 0; a run never analysed is named as such (its findings are unknown, not none).
  auto r = Run("findings --db " + Db() + " --run 2 --line HSR-A");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("0 findings in " + Db() + "\nnote: run 2 is not analysed, so its findings are unknown"),
            std::string::npos)
      << r.out;
  ASSERT_EQ(Run("analyze --db " + Db() + " --run 1 --thresholds sample_data/thresholds_paper_table3.csv "
                "--line-speed-kmh 350").status, 0);
  r = Run("findings --db " + Db() + " --format json");
  EXPECT_NE(r.out.find("\"runs_not_analysed\": [\n    2\n  ]"), std::string::npos) << r.out;
  r = Run("findings --db " + Db() + " --format csv");
  EXPECT_NE(r.err.find("warning: run 2 is not analysed"), std::string::npos) << r.err;
  r = Run("findings --db " + Db() + " --run 1");
  EXPECT_EQ(r.out.find("not analysed"), std::string::npos) << r.out;
  EXPECT_EQ(Run("runs --db " + Db() + " --line HSR-A").status, 0);
  // analyze --all with no runs stored says so, exit 1 (a database with a threshold table only).
  ASSERT_EQ(Run("thresholds --vehicle sample_data/vehicles/crh380.toml --speeds 350 --wavelengths 90:120:10 --db " +
                Db("empty.db")).status, 0);
  r = Run("analyze --db " + Db("empty.db") + " --all --line-speed-kmh 350");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(Db("empty.db") + ": no runs stored: nothing to analyse"), std::string::npos) << r.err;
  r = Run("runs --db " + Db("empty.db"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("(no runs stored in " + Db("empty.db") + ")"), std::string::npos) << r.out;
}

// Item 6: the runs table has a header and gives the track and the recording date.
TEST_F(QueryCommands, RunsTableHasAHeaderTrackAndDate) {
  ASSERT_EQ(Run("ingest sample_data/line_a_up.csv --db " + Db()).status, 0);
  ASSERT_EQ(Run("ingest sample_data/line_a_down_cn_gbk.csv --db " + Db() + " --track down").status, 0);
  const auto r = Run("runs --db " + Db());
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::string header, first, second;
  std::getline(lines, header);
  std::getline(lines, first);
  std::getline(lines, second);
  auto words = [](const std::string& line) {
    std::istringstream in(line);
    std::vector<std::string> w;
    for (std::string x; in >> x;) w.push_back(x);
    return w;
  };
  const std::vector<std::string> h = words(header);
  ASSERT_GE(h.size(), 8u) << header;
  EXPECT_EQ(std::vector<std::string>(h.begin(), h.begin() + 8),
            (std::vector<std::string>{"id", "line", "track", "date", "chainage_m", "samples", "segments", "direction"}));
  const auto a = words(first), b = words(second);
  ASSERT_GE(a.size(), 8u) << first;
  ASSERT_GE(b.size(), 8u) << second;
  EXPECT_EQ(a[0], "1");
  EXPECT_EQ(a[1], "HSR-A");
  EXPECT_EQ(a[2], "up");  // from the file's comments
  EXPECT_EQ(a[3], "2026-11-20");
  EXPECT_EQ(a[4], "100000.00-112000.00");
  EXPECT_EQ(b[2], "down");  // --track
  EXPECT_EQ(b[3], "2026-11-21");
  EXPECT_EQ(b[7], "decreasing");
  // Columns line up: each value ends where its header does (right-aligned) or starts there.
  EXPECT_EQ(header.find("chainage_m") + std::string("chainage_m").size(), first.find("112000.00") + 9) << header << "\n" << first;
  // JSON keeps its fields.
  const auto j = Run("runs --db " + Db() + " --format json");
  EXPECT_NE(j.out.find("\"recorded_date\": \"2026-11-20\""), std::string::npos) << j.out;
  EXPECT_NE(j.out.find("\"track\": \"down\""), std::string::npos);
}

// A listing offers table, csv and json, as every listing does; the channel list is one
// quoted CSV field.
TEST_F(QueryCommands, RunsCsvHasOneRowPerRunWithTheChannelsQuoted) {
  ASSERT_EQ(Run("ingest sample_data/line_a_up.csv --db " + Db()).status, 0);
  const auto r = Run("runs --db " + Db() + " --format csv");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::string header, row, extra;
  std::getline(lines, header);
  std::getline(lines, row);
  EXPECT_FALSE(std::getline(lines, extra)) << r.out;
  EXPECT_EQ(header, "id,line,track,date,chainage_start_m,chainage_end_m,spacing_m,samples,segments,direction,"
                    "source_file,source_sha256,profile,vehicle,channels");
  EXPECT_EQ(row.rfind("1,HSR-A,up,2026-11-20,100000.00,112000.00,0.25,47602,2,increasing,sample_data/line_a_up.csv,", 0),
            0u) << row;
  EXPECT_NE(row.find(",\"ll_left,ll_right,al_left,al_right,gauge,cross_level,speed\""), std::string::npos) << row;
  EXPECT_EQ(Run("runs --db " + Db() + " --format xml").status, 2);
}

}  // namespace
