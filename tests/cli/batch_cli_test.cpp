// SPDX-License-Identifier: GPL-3.0-or-later
// trackwave batch end to end: exit statuses, the lock, the summary, and crash safety (the
// batch killed with SIGKILL at many moments, then run again).
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <tuple>

#include "trackwave/app/lock.hpp"
#include "trackwave/io/file_bytes.hpp"
#include "../app/test_support.hpp"
#include "run_cli.hpp"

namespace {

namespace fs = std::filesystem;


std::string Slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

class BatchCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = trackwave::testing::FreshTestDir("trackwave_batch_cli");
    fs::create_directories(dir_ / "inbox");
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Dirs() const {
    return " --inbox " + (dir_ / "inbox").string() + " --db " + Db() + " --done " + (dir_ / "done").string() +
           " --quarantine " + (dir_ / "q").string();
  }
  std::string Command(const std::string& args, const std::string& env = "") const {
    return std::string("cd ") + TRACKWAVE_SOURCE_DIR + " && " + env + "exec " + TRACKWAVE_EXE + " " + args + " >" +
           (dir_ / "stdout").string() + " 2>" + (dir_ / "stderr").string() + " </dev/null";
  }
  int Run(const std::string& args) {
    const int raw = std::system(Command(args).c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }
  std::string Out() const { return Slurp(dir_ / "stdout"); }
  std::string Err() const { return Slurp(dir_ / "stderr"); }
  std::string Db() const { return (dir_ / "t.db").string(); }
  void Track(const std::string& name, double amp_mm, double start_m, int rows = 4001) {
    trackwave::testing::WriteWaveTrack(dir_ / "inbox" / name, amp_mm, start_m, rows, "# date: 2026-12-01\n");  // dated: no warning
  }
  fs::path dir_;
};

TEST_F(BatchCli, ExitStatusesAndSummary) {
  EXPECT_EQ(Run("batch --db " + Db()), 2);  // --inbox missing
  EXPECT_EQ(Run("batch" + Dirs() + " --jobs 0"), 2);
  EXPECT_EQ(Run("batch" + Dirs() + " --profile nope"), 2);
  EXPECT_EQ(Run("batch" + Dirs() + " --profile trackwave-csv --profile-map x.toml"), 2);
  EXPECT_EQ(Run("batch --inbox " + (dir_ / "none").string() + " --db " + Db() + " --done d --quarantine q"), 2);
  EXPECT_FALSE(fs::exists(Db()));  // nothing opened on a usage error
  Track("a.csv", 4.4, 10000);
  Track("b.csv", 1.0, 30000);
  const std::string summary = (dir_ / "summary.json").string();
  ASSERT_EQ(Run("batch" + Dirs() + " --thresholds sample_data/thresholds_paper_table3.csv --summary " + summary), 0)
      << Err();
  const auto j = nlohmann::json::parse(Slurp(summary));
  EXPECT_EQ(j["files"], 2);
  EXPECT_EQ(j["ingested"], 2);
  EXPECT_EQ(j["duplicates"], 0);
  EXPECT_TRUE(j["quarantined"].empty());
  EXPECT_EQ(j["runs"], nlohmann::json::array({1, 2}));
  EXPECT_GT(j["findings"]["action"].get<int>(), 0);
  EXPECT_TRUE(j.contains("seconds"));
  EXPECT_TRUE(Err().empty()) << Err();  // progress only on a terminal
  // A bad file: quarantined, exit 1, the others still done; --format json on stdout.
  Track("c.csv", 1.0, 50000);
  std::ofstream(dir_ / "inbox" / "d.csv") << "chainage_m,ll_left_mm\n0,1\n0,2\n";
  EXPECT_EQ(Run("batch" + Dirs() + " --format json"), 1);
  const auto out = nlohmann::json::parse(Out());
  EXPECT_EQ(out["ingested"], 1);
  ASSERT_EQ(out["quarantined"].size(), 1u);
  EXPECT_NE(out["quarantined"][0]["file"].get<std::string>().find("d.csv"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "q" / "d.csv.reason.txt"));
  EXPECT_NE(Err().find("d.csv"), std::string::npos);
}

TEST_F(BatchCli, WithAVehicleEachRunIsAlsoScoredByTheResponseAndReported) {
  Track("a.csv", 4.4, 10000);
  ASSERT_EQ(Run("batch" + Dirs() + " --vehicle sample_data/vehicles/crh380.toml --report-dir " +
                (dir_ / "reports").string() + " --format json"),
            0)
      << Err();
  SQLite::Database db(Db(), SQLite::OPEN_READONLY);
  EXPECT_EQ(db.execAndGet("SELECT COUNT(*) FROM response_analyses").getInt(), 1);
  EXPECT_TRUE(fs::exists(dir_ / "reports" / "run-1.html"));
  EXPECT_GT(db.execAndGet("SELECT COUNT(*) FROM section_responses").getInt(), 0);  // each section scored
}

TEST_F(BatchCli, ASecondBatchOnTheSameDatabaseExitsThreeOrWaits) {
  Track("a.csv", 1.0, 10000);
  std::string holder;
  auto lock = trackwave::app::BatchLock::TryAcquire(Db(), &holder);
  ASSERT_TRUE(lock);
  EXPECT_EQ(Run("batch" + Dirs()), 3);
  EXPECT_NE(Err().find("locked by another batch"), std::string::npos) << Err();
  EXPECT_NE(Err().find("pid " + std::to_string(getpid())), std::string::npos) << Err();
  EXPECT_TRUE(fs::exists(dir_ / "inbox" / "a.csv"));
  // --wait: says it waits, and waits (the file stays in the inbox) until the holder lets go.
  fs::remove(dir_ / "stderr");  // the refusal above is not the message waited for
  const pid_t pid = trackwave::testing::StartShell(Command("batch" + Dirs() + " --wait"));
  int status = 0;
  ASSERT_TRUE(trackwave::testing::WaitForText(dir_ / "stderr", "): waiting", pid, &status)) << Err();
  EXPECT_EQ(waitpid(pid, &status, WNOHANG), 0);  // the lock is held: it cannot have ended
  EXPECT_TRUE(fs::exists(dir_ / "inbox" / "a.csv"));
  lock.reset();
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << Err();
  EXPECT_TRUE(fs::exists(dir_ / "done" / "a.csv"));
}

// Another program holding DB.lock with flock (the backup recipe of docs/operations.md) leaves
// the last batch's text in the file: the message says a process that is not a batch holds it
// and that the text is stale, instead of naming a batch that has ended.
TEST_F(BatchCli, ALockHeldByAnotherProgramIsNotBlamedOnTheLastBatch) {
  ASSERT_EQ(Run("batch" + Dirs()), 0) << Err();  // leaves "trackwave batch, pid N ..." in the file
  const std::string text = Slurp(Db() + ".lock");
  ASSERT_NE(text.find("trackwave batch, pid "), std::string::npos) << text;
  const int fd = ::open((Db() + ".lock").c_str(), O_RDWR | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);  // as flock(1) does: the text stays as it was
  EXPECT_EQ(Run("batch" + Dirs()), 3);
  const std::string err = Err();
  EXPECT_EQ(err.find("locked by another batch"), std::string::npos) << err;
  EXPECT_NE(err.find("locked by another process, not a trackwave batch (pid " + std::to_string(getpid())),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("the file's text is stale: trackwave batch, pid "), std::string::npos) << err;
  EXPECT_NE(err.find("is not running"), std::string::npos) << err;
  ::close(fd);
  EXPECT_EQ(Run("batch" + Dirs()), 0) << Err();  // free again
}

// Kills the batch of eight files on two cores at steps of its first, middle and last files and
// of its settler; after each kill the database holds only whole runs (run, analysis, four PSDs)
// and every file already moved to done is stored; the next batch finishes the work and each
// file ends up stored exactly once.
TEST_F(BatchCli, KilledAtAnyStepTheNextBatchFinishesTheWork) {
  std::set<std::string> hashes;
  for (int k = 0; k < 8; ++k) {
    const std::string name = "run" + std::to_string(k) + ".csv";
    Track(name, 2.0 + 0.3 * k, 10000.0 + 4000 * k);
    hashes.insert(trackwave::io::Sha256File((dir_ / "inbox" / name).string()));
  }
  const std::string args = "batch" + Dirs() + " --thresholds sample_data/thresholds_paper_table3.csv --jobs 2";
  auto check = [&](const std::string& when) {
    // Read-write: the first connection after a crash recovers the WAL, as the next batch does.
    SQLite::Database db(Db(), SQLite::OPEN_READWRITE);
    EXPECT_EQ(db.execAndGet("PRAGMA integrity_check").getString(), "ok") << when;
    std::set<std::string> stored;
    // Killed before the schema was committed: an empty database, and nothing moved.
    if (!db.tableExists("psd")) {
      EXPECT_FALSE(fs::exists(dir_ / "done") && !fs::is_empty(dir_ / "done")) << when;
      return stored;
    }
    EXPECT_EQ(db.execAndGet("SELECT COUNT(*) FROM runs r WHERE (SELECT COUNT(*) FROM psd p WHERE p.run_id = r.id) != 4 "
                            "OR NOT EXISTS (SELECT 1 FROM analyses a WHERE a.run_id = r.id)")
                  .getInt(),
              0)
        << when << ": a half-stored run";
    SQLite::Statement q(db, "SELECT source_sha256 FROM runs");
    while (q.executeStep()) stored.insert(q.getColumn(0).getString());
    if (fs::exists(dir_ / "done")) {
      for (const auto& f : fs::directory_iterator(dir_ / "done"))
        EXPECT_TRUE(stored.count(trackwave::io::Sha256File(f.path().string())))
            << when << ": " << f.path() << " moved but not stored";
    }
    return stored;
  };
  const std::vector<trackwave::testing::Step> steps{
      {"database migrated", 1}, {"file read", 1},      {"run stored", 1},      {"committed", 1},
      {"files settled", 1},     {"file handed on", 2}, {"analysis stored", 4}, {"committed", 5},
      {"read file taken", 8},   {"results stored", 8}, {"committed", 8},       {"file handed on", 8}};
  fs::copy(dir_ / "inbox", dir_ / "files");
  auto reset = [&] {
    for (const char* p : {"t.db", "t.db-wal", "t.db-shm", "t.db.lock", "done", "q", "inbox"}) fs::remove_all(dir_ / p);
    fs::copy(dir_ / "files", dir_ / "inbox");
  };
  for (const auto& step : steps) {
    reset();
    const std::string when = "after a kill " + step.Describe();
    ASSERT_TRUE(trackwave::testing::KilledAtStep(Command(args, step.Env())))
        << step.Describe() << ": the batch ended without reaching it\n" << Err();
    if (fs::exists(Db())) check(when);
    ASSERT_EQ(Run(args), 0) << when << ": " << Err();
    EXPECT_EQ(check(when + ", then a batch"), hashes);
    EXPECT_TRUE(fs::is_empty(dir_ / "inbox")) << when;
  }
  SQLite::Database db(Db(), SQLite::OPEN_READONLY);
  EXPECT_EQ(db.execAndGet("SELECT COUNT(*) FROM runs").getInt(), 8);
}

class BatchCliLive : public BatchCli {
 protected:
  // Starts the command in the background (stdout and stderr to files, as under cron), stopped
  // at `step`: true once it has stopped there, false if it ended first.
  bool StartStoppedAt(const trackwave::testing::Step& step, const std::string& args) {
    pid_ = trackwave::testing::StartShell(Command(args, step.Env()));
    ended_ = !trackwave::testing::WaitUntilStopped(pid_, &status_);
    return !ended_;
  }
  // Lets the stopped command go on and waits for its end.
  int ContinueAndWait() {
    kill(pid_, SIGCONT);
    if (!ended_) waitpid(pid_, &status_, 0);
    ended_ = true;
    return status_;
  }
  void TearDown() override {
    if (pid_ > 0 && !ended_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &status_, 0);
    }
    BatchCli::TearDown();
  }
  pid_t pid_ = -1;
  int status_ = 0;
  bool ended_ = false;
};

// The step at which the batch, with --jobs 1, has printed the first file's line and takes the
// second file: it is then still at work on the second.
const trackwave::testing::Step kSecondFileTaken{"read file taken", 2};

// stdout to a file is block-buffered: each file's lines are flushed as it is done, so a batch
// stopped by SIGTERM (systemd stop, cron) keeps in its log the lines of the files it stored.
// The batch is stopped as it takes the second file: the first one's line must be in the log
// already (before, every line came at the end, and the kill lost them all).
TEST_F(BatchCliLive, AKilledBatchKeepsTheLinesOfTheFilesItFinished) {
  Track("a.csv", 1.0, 10000);
  Track("b.csv", 1.0, 30000);
  ASSERT_TRUE(StartStoppedAt(kSecondFileTaken, "batch" + Dirs() +
                                                   " --thresholds sample_data/thresholds_paper_table3.csv "
                                                   "--line-speed-kmh 300 --jobs 1"))
      << Out() << Err();
  EXPECT_NE(Out().find("a.csv: run 1,"), std::string::npos)
      << "the first file's line came only when the batch ended:\n" << Out();
  kill(pid_, SIGTERM);  // delivered as it goes on
  EXPECT_TRUE(WIFSIGNALED(ContinueAndWait()));
  EXPECT_NE(Out().find("a.csv: run 1,"), std::string::npos) << Out();
  EXPECT_TRUE(fs::exists(dir_ / "inbox" / "b.csv"));  // killed while working on it
}

// A summary that cannot be written after all (here: a directory made where it goes while the
// batch runs) fails the batch (exit 1), but every file's line and the summary line are printed.
TEST_F(BatchCliLive, ASummaryThatFailsAfterTheBatchLeavesEveryLinePrinted) {
  Track("a.csv", 1.0, 10000);
  Track("b.csv", 1.0, 30000);
  const fs::path summary = dir_ / "s.json";
  ASSERT_TRUE(StartStoppedAt(kSecondFileTaken, "batch" + Dirs() +
                                                   " --thresholds sample_data/thresholds_paper_table3.csv "
                                                   "--line-speed-kmh 300 --jobs 1 --summary " + summary.string()))
      << Out() << Err();
  EXPECT_NE(Out().find("a.csv: run 1,"), std::string::npos) << Out();
  fs::create_directories(summary / "x");
  const int status = ContinueAndWait();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(Out().find("b.csv: run 2,"), std::string::npos) << Out();
  EXPECT_NE(Out().find("2 files: 2 ingested"), std::string::npos) << Out();
  EXPECT_NE(Err().find(summary.string()), std::string::npos) << Err();
  EXPECT_TRUE(fs::exists(dir_ / "done" / "b.csv"));
}

// --summary is checked with the other options: a path that cannot be written is a usage error
// before anything is read or moved (it used to be found after the whole batch).
TEST_F(BatchCli, AnUnwritableSummaryIsRefusedBeforeTheBatch) {
  Track("a.csv", 1.0, 10000);
  const std::string base = "batch" + Dirs() + " --thresholds sample_data/thresholds_paper_table3.csv --summary ";
  EXPECT_EQ(Run(base + (dir_ / "no" / "such" / "s.json").string()), 2);
  EXPECT_NE(Err().find("--summary"), std::string::npos) << Err();
  EXPECT_EQ(Run(base + dir_.string()), 2);  // a directory
  EXPECT_NE(Err().find("--summary " + dir_.string() + ": a directory"), std::string::npos) << Err();
  EXPECT_FALSE(fs::exists(Db()));
  EXPECT_FALSE(fs::exists(dir_ / "done"));
  EXPECT_TRUE(fs::exists(dir_ / "inbox" / "a.csv"));
  // A writable path works as before.
  EXPECT_EQ(Run(base + (dir_ / "s.json").string()), 0) << Err();
  EXPECT_TRUE(fs::exists(dir_ / "s.json"));
  EXPECT_NE(Out().find("a.csv: run 1,"), std::string::npos) << Out();
}

// Night 2's files named like night 1's: the table says where each went (nothing replaced).
TEST_F(BatchCli, AFileWhoseNameIsTakenSaysWhereItWent) {
  const std::string args = "batch" + Dirs() + " --thresholds sample_data/thresholds_paper_table3.csv --summary " +
                           (dir_ / "s.json").string();
  Track("export.csv", 1.0, 10000);
  std::ofstream(dir_ / "inbox" / "bad.csv") << "chainage_m,ll_left_mm\n0,1\n0,2\n";
  EXPECT_EQ(Run(args), 1) << Err();
  Track("export.csv", 2.0, 20000);
  std::ofstream(dir_ / "inbox" / "bad.csv") << "chainage_m,ll_left_mm\n0,1\nkm9,2\n";
  EXPECT_EQ(Run(args), 1) << Err();
  const std::string q2 = (dir_ / "q" / "bad.2.csv").string(), d2 = (dir_ / "done" / "export.2.csv").string();
  EXPECT_NE(Out().find("bad.csv: quarantined as " + q2 + " (" + q2 + ".reason.txt)"), std::string::npos) << Out();
  EXPECT_NE(Out().find("  moved to: " + d2 + " (" + (dir_ / "done" / "export.csv").string() + " was taken)"),
            std::string::npos)
      << Out();
  const auto j = nlohmann::json::parse(Slurp(dir_ / "s.json"));
  EXPECT_EQ(j["quarantined"][0]["moved_to"], q2);
  EXPECT_EQ(j["per_file"][1]["moved_to"], d2);
  EXPECT_EQ(j["per_file"][1]["renamed"], true);
  for (const char* f : {"q/bad.csv", "q/bad.csv.reason.txt", "q/bad.2.csv", "q/bad.2.csv.reason.txt", "done/export.csv",
                        "done/export.2.csv"})
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
}

TEST_F(BatchCli, MergeCombinesPerLineDatabasesOnce) {
  const std::string a = (dir_ / "a.db").string(), b = (dir_ / "b.db").string(), n = (dir_ / "n.db").string();
  Track("a.csv", 1.0, 10000);
  Track("b.csv", 2.0, 20000);
  ASSERT_EQ(Run("ingest " + (dir_ / "inbox" / "a.csv").string() + " " + (dir_ / "inbox" / "b.csv").string() + " --db " + a), 0);
  ASSERT_EQ(Run("ingest " + (dir_ / "inbox" / "b.csv").string() + " --db " + b), 0);
  ASSERT_EQ(Run("merge --into " + n + " " + a + " " + b + " --format json"), 0) << Err();
  auto j = nlohmann::json::parse(Out());
  EXPECT_EQ(j["sources"][0]["runs_added"], 2);
  EXPECT_EQ(j["sources"][1]["runs_added"], 0);
  EXPECT_EQ(j["sources"][1]["runs_present"], 1);
  ASSERT_EQ(Run("merge --into " + n + " " + a + " " + b), 0);
  EXPECT_NE(Out().find("0 runs added, 2 already present"), std::string::npos) << Out();
  EXPECT_EQ(Run("merge --into " + n), 2);
  EXPECT_EQ(Run("merge --into " + n + " " + (dir_ / "none.db").string()), 1);
  std::string holder;
  auto lock = trackwave::app::BatchLock::TryAcquire(n, &holder);
  EXPECT_EQ(Run("merge --into " + n + " " + a), 3);
}

// A field database's plan and planned run merged into one with other runs and plans: merge
// says how many plans it added on a line of its own (a source without plans prints as before),
// the planned run points at the merged plan, report and findings read them; merging again adds
// nothing.
TEST_F(BatchCli, MergeCarriesPlansAndSaysSo) {
  const std::string f = (dir_ / "f.db").string(), n = (dir_ / "n.db").string(), b = (dir_ / "b.db").string();
  const std::string tables = " --thresholds sample_data/thresholds_paper_table3.csv";
  Track("a.csv", 4.4, 10000);
  Track("b.csv", 2.0, 20000);
  Track("c.csv", 1.0, 30000);
  ASSERT_EQ(Run("ingest " + (dir_ / "inbox" / "c.csv").string() + " --db " + b), 0) << Err();
  for (const auto& [db, csv, from] : {std::tuple{f, "a.csv", 10200}, std::tuple{n, "b.csv", 20200}}) {
    ASSERT_EQ(Run("ingest " + (dir_ / "inbox" / csv).string() + " --db " + db), 0) << Err();
    ASSERT_EQ(Run(fmt::format("plan --db {} --run 1 --from {} --to {}{} --as-run", db, from, from + 200, tables)), 0)
        << Err();
    ASSERT_EQ(Run("analyze --db " + db + " --all" + tables), 0) << Err();
  }
  ASSERT_EQ(Run("merge --into " + n + " " + f + " " + b), 0) << Err();
  EXPECT_EQ(Out(), f + ": 2 runs added, 0 already present; 0 threshold and 0 limit tables added; 0 response scorings added\n" +
                       f + ": 1 plans added, 0 already present\n" + b +
                       ": 1 runs added, 0 already present; 0 threshold and 0 limit tables added; 0 response scorings added\n");
  EXPECT_EQ(Err(), "");  // no "table plans not merged"
  // n.db: its own run 1, plan 1 and planned run 2; f.db's run 3, plan 2 and planned run 4.
  ASSERT_EQ(Run("runs --db " + n + " --format json"), 0) << Err();
  const auto runs = nlohmann::json::parse(Out());
  EXPECT_EQ(runs["runs"][3]["planned_from_run"], 3) << runs.dump();
  EXPECT_EQ(runs["runs"][3]["plan_id"], 2) << runs.dump();
  ASSERT_EQ(Run("report --db " + n + " --run 3 --out " + (dir_ / "r.html").string()), 0) << Err();
  EXPECT_NE(Slurp(dir_ / "r.html").find("<h2>Adjustment plan 2</h2>"), std::string::npos);
  ASSERT_EQ(Run("findings --db " + n + " --run 4"), 0) << Err();
  EXPECT_NE(Out().find("PLANNED from run 3"), std::string::npos) << Out();
  // Its texts name the ids here, as a plan made here would: plan 2 of run 3, not f.db's 1 and 1.
  EXPECT_NE(Out().find("planned: plan 2 of run 3"), std::string::npos) << Out();
  EXPECT_EQ(Out().find("plan 1 of run 1"), std::string::npos) << Out();
  EXPECT_EQ(runs["runs"][3]["source_file"], "planned: plan 2 of run 3") << runs.dump();
  {
    SQLite::Database merged(n);
    const auto config = nlohmann::json::parse(merged.execAndGet("SELECT config_json FROM runs WHERE id = 4").getString());
    EXPECT_EQ(config.at("planned_from_run"), 3) << config.dump();
    EXPECT_EQ(config.at("plan_id"), 2) << config.dump();
    const auto metadata = nlohmann::json::parse(merged.execAndGet("SELECT metadata_json FROM runs WHERE id = 4").getString());
    EXPECT_EQ(metadata.at("measurement_system").get<std::string>().rfind(
                  "PLANNED geometry, not a measurement (planned: plan 2 of run 3)", 0),
              0u) << metadata.dump();
  }
  ASSERT_EQ(Run("merge --into " + n + " " + f + " --format json"), 0) << Err();
  const auto again = nlohmann::json::parse(Out());
  EXPECT_EQ(again["sources"][0]["plans_added"], 0);
  EXPECT_EQ(again["sources"][0]["plans_present"], 1);
  ASSERT_EQ(Run("merge --into " + n + " " + f), 0) << Err();
  EXPECT_EQ(Out(), f + ": 0 runs added, 2 already present; 0 threshold and 0 limit tables added; 0 response scorings added\n" +
                       f + ": 0 plans added, 1 already present\n");
}

}  // namespace
