// SPDX-License-Identifier: GPL-3.0-or-later
// What analyze, sections and report say about a run (session 8, output plausibility): end to end
// through the binary, on the bundled sample data.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using trackwave::testing::CliResult;

class OutputPlausibility : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("trackwave_outplaus_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  CliResult Run(const std::string& args) { return trackwave::testing::RunTrackwave(args, dir_); }
  std::string Db() const { return (dir_ / "t.db").string(); }
  // The stored findings of `run` by kind.
  int Stored(long long run, const std::string& kind) {
    const auto r = Run("findings --db " + Db() + " --run " + std::to_string(run) + " --format json");
    EXPECT_EQ(r.status, 0) << r.err;
    int n = 0;
    const auto j = nlohmann::json::parse(r.out);  // named: a range-for over a temporary's member dangles
    for (const auto& f : j["findings"]) n += f["kind"] == kind;
    return n;
  }
  fs::path dir_;
};

const std::string kVehicle = " --vehicle sample_data/vehicles/crh380.toml";

TEST_F(OutputPlausibility, ReanalysingWithAVehicleKeepsTheStoredTableFindings) {
  ASSERT_EQ(Run("ingest sample_data/line_a_up.csv -q --db " + Db()).status, 0);
  auto r = Run("analyze --db " + Db() + " --run 1 --thresholds sample_data/thresholds_paper_table3.csv --line-speed-kmh 350");
  ASSERT_EQ(r.status, 0) << r.err;
  const int long_wave = Stored(1, "long_wave");
  ASSERT_GE(long_wave, 4);  // the injected 110 m waves: urgent
  // --vehicle alone: the newest stored table is used (before: none, and the urgent long-wave
  // findings were replaced by the response findings alone), and the output says so.
  r = Run("analyze --db " + Db() + " --run 1 --line-speed-kmh 350" + kVehicle);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("scored against paper-table3 (table 1), the newest stored table"), std::string::npos) << r.out;
  EXPECT_EQ(Stored(1, "long_wave"), long_wave);
  EXPECT_GT(Stored(1, "response"), 0);
  r = Run("analyze --db " + Db() + " --run 1 --line-speed-kmh 350 --format json" + kVehicle);
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out)["runs"][0];
  EXPECT_EQ(j["thresholds"], "paper-table3 (table 1)");
  EXPECT_EQ(j["thresholds_by_default"], true);
  // The explicit way to score without a table.
  r = Run("analyze --db " + Db() + " --run 1 --line-speed-kmh 350 --no-thresholds" + kVehicle);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("scored against no threshold table"), std::string::npos) << r.out;
  EXPECT_EQ(Stored(1, "long_wave"), 0);
  EXPECT_GT(Stored(1, "response"), 0);
  EXPECT_EQ(Run("analyze --db " + Db() + " --run 1 --no-thresholds --thresholds sample_data/thresholds_paper_table3.csv").status, 2);
  EXPECT_NE(Run("analyze --help").out.find("--no-thresholds"), std::string::npos);
}

TEST_F(OutputPlausibility, BatchWithAVehicleUsesTheNewestStoredTableAsAnalyzeDoes) {
  const fs::path in = dir_ / "in", done = dir_ / "done", q = dir_ / "q";
  fs::create_directories(in);
  const std::string dirs = " --inbox " + in.string() + " --done " + done.string() + " --quarantine " + q.string();
  fs::copy_file(fs::path(TRACKWAVE_SOURCE_DIR) / "sample_data/line_a_up.csv", in / "a.csv");
  auto r = Run("batch --db " + Db() + dirs + " --thresholds sample_data/thresholds_paper_table3.csv --line-speed-kmh 350");
  ASSERT_EQ(r.status, 0) << r.err;
  fs::copy_file(fs::path(TRACKWAVE_SOURCE_DIR) / "sample_data/line_a_up_20261218.csv", in / "b.csv");
  r = Run("batch --db " + Db() + dirs + " --line-speed-kmh 350" + kVehicle);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(Stored(2, "long_wave"), 0);  // before: only response findings
  EXPECT_GT(Stored(2, "response"), 0);
  EXPECT_EQ(Run("batch --db " + Db() + dirs + " --no-thresholds").status, 2);  // needs --vehicle
}

}  // namespace
