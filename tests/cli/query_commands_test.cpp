// SPDX-License-Identifier: GPL-3.0-or-later
// The query commands (runs, findings) and how every command opens a database (session 10):
// each finding in its own unit, unknown runs and lines refused, a foreign SQLite database
// refused untouched, read-only databases readable, the busy timeout validated. End to end
// through the binary.
#include <gtest/gtest.h>

#include <SQLiteCpp/SQLiteCpp.h>

#include <cmath>
#include <filesystem>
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

// Repro 2 of the session-10 review: a response finding (a carbody acceleration, 1.30 m/s^2)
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
                    "severity,severity_name,speed_kmh,sensitive_wavelength_m,value_ms2,limit_ms2");
  int geometry = 0, response = 0;
  while (std::getline(lines, row)) {
    const auto f = SplitCsv(row);
    ASSERT_EQ(f.size(), 18u) << row;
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

}  // namespace
