// SPDX-License-Identifier: GPL-3.0-or-later
// What analyze, sections and report say about a run (output plausibility): end to end
// through the binary, on the bundled sample data.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../app/test_support.hpp"
#include "run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using trackwave::testing::CliResult;

class OutputPlausibility : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = trackwave::testing::FreshTestDir("trackwave_outplaus");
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

TEST_F(OutputPlausibility, ReanalysingWithoutTheLimitsSaysTheirFindingsAreGone) {
  ASSERT_EQ(Run("ingest sample_data/line_a_up.csv -q --db " + Db()).status, 0);
  auto r = Run("analyze --db " + Db() + " --run 1 --thresholds sample_data/thresholds_paper_table3.csv "
               "--limits sample_data/limits_example.csv --line-speed-kmh 350");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_GT(Stored(1, "isolated_defect"), 0);
  // The README's next step (--vehicle, no --limits) replaces the analysis: said, not silent.
  r = Run("analyze --db " + Db() + " --run 1 --line-speed-kmh 350" + kVehicle);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Stored(1, "isolated_defect"), 0);
  EXPECT_NE(r.out.find("the run's previous analysis also scored the defect limits of sample_data/limits_example.csv; "
                       "this one scores none, so its isolated-defect findings are gone: give --limits "
                       "sample_data/limits_example.csv to keep them"),
            std::string::npos)
      << r.out;
  // With the limits given again, no such warning.
  r = Run("analyze --db " + Db() + " --run 1 --line-speed-kmh 350 --limits sample_data/limits_example.csv" + kVehicle);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(Stored(1, "isolated_defect"), 0);
  EXPECT_EQ(r.out.find("previous analysis also scored"), std::string::npos) << r.out;
}

TEST_F(OutputPlausibility, AnUndatedRunIsDatedByIngestingItsFileAgainWithADate) {
  // The repeat run's date is only in its file name (which the canonical profile does not read).
  const std::string undated = (dir_ / "repeat.csv").string();
  fs::copy_file(std::string(TRACKWAVE_SOURCE_DIR) + "/sample_data/line_a_up_20261218.csv", undated);
  ASSERT_EQ(Run("ingest " + undated + " -q --db " + Db()).status, 0);
  auto r = Run("runs --db " + Db() + " --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(nlohmann::json::parse(r.out)["runs"][0].value("recorded_date", std::string()), "") << r.out;
  r = Run("ingest " + undated + " --date 2026-12-18 --db " + Db());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("already ingested as run 1 (same SHA-256), which had no date: dated 2026-12-18"),
            std::string::npos) << r.out;
  r = Run("runs --db " + Db() + " --format json");
  EXPECT_EQ(nlohmann::json::parse(r.out)["runs"][0]["recorded_date"], "2026-12-18") << r.out;
  // Once known, a date is kept: another one is an error; the same one is nothing to do.
  r = Run("ingest " + undated + " --date 2026-12-19 --db " + Db());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("already ingested as run 1 recorded 2026-12-18; --date 2026-12-19 is not applied"),
            std::string::npos) << r.err;
  r = Run("ingest " + undated + " --date 2026-12-18 --db " + Db());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("nothing added"), std::string::npos) << r.out;
}

TEST_F(OutputPlausibility, HelpPrintsDefaultsAsWritten) {
  // boost's default text of 0.6 was its 17-digit round trip, 0.59999999999999998.
  const auto r = Run("analyze --help");
  EXPECT_NE(r.out.find("(=0.6)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("9999999"), std::string::npos) << r.out;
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

// The first 2 km of sample_data/line_a_up.csv as a system resolving 70-150 m only would declare
// it (as the RAITA profile does): D1 and D2 are not available.
std::string D3OnlyFile(const fs::path& dir) {
  std::ifstream in(fs::path(TRACKWAVE_SOURCE_DIR) / "sample_data/line_a_up.csv");
  const auto path = (dir / "d3only.csv").string();
  std::ofstream out(path);
  std::string line;
  int rows = 0;
  while (std::getline(in, line) && rows < 8000) {
    if (line.rfind("# wavelength_min_m:", 0) == 0) line = "# wavelength_min_m: 70";
    if (line.rfind("# wavelength_max_m:", 0) == 0) line = "# wavelength_max_m: 150";
    rows += !line.empty() && std::isdigit(static_cast<unsigned char>(line[0]));
    out << line << "\n";
  }
  return path;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

TEST_F(OutputPlausibility, SectionsTableAndCsvCarryTheBandStatisticsAndNaForBandsNotResolved) {
  ASSERT_EQ(Run("ingest " + D3OnlyFile(dir_) + " -q --db " + Db()).status, 0);
  auto r = Run("analyze --db " + Db() + " --run 1 --line-speed-kmh 350 --thresholds sample_data/thresholds_paper_table3.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("D1 (3-25 m) not available: the run resolves 70-150 m"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(Run("sections --db " + Db() + " --run 1 --format json").out);
  const auto csv = Run("sections --db " + Db() + " --run 1 --format csv");
  ASSERT_EQ(csv.status, 0) << csv.err;
  std::stringstream lines(csv.out);
  std::string header, row;
  std::getline(lines, header);
  const auto names = Split(header);
  auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return i;
    ADD_FAILURE() << name << " not in " << header;
    return std::size_t{0};
  };
  const std::size_t d1 = column("d1_std_mm"), d2 = column("d2_std_mm"), d3 = column("d3_std_mm"),
                    al_d3 = column("al_d3_std_mm");
  std::size_t k = 0;
  while (std::getline(lines, row)) {
    const auto f = Split(row);
    ASSERT_EQ(f.size(), names.size()) << row;
    EXPECT_EQ(f[d1], "") << row;  // not resolved: empty, never a small number
    EXPECT_EQ(f[d2], "") << row;
    // D3: the larger of the two rails' std, as in the JSON statistics.
    double ll = 0, al = 0;
    for (const auto& s : j["sections"][k]["statistics"]) {
      if (s["band"] != "D3") continue;
      double& worst = s["channel"].get<std::string>().rfind("ll_", 0) == 0 ? ll : al;
      worst = std::max(worst, s["std_mm"].get<double>());
    }
    EXPECT_NEAR(std::stod(f[d3]), ll, 5e-4) << row;
    EXPECT_NEAR(std::stod(f[al_d3]), al, 5e-4) << row;
    for (const auto& s : j["sections"][k]["statistics"]) {
      if (s["band"] == "D1" || s["band"] == "D2") {
        EXPECT_TRUE(s["std_mm"].is_null()) << s.dump();
      }
    }
    ++k;
  }
  EXPECT_EQ(k, 10u);
  const auto table = Run("sections --db " + Db() + " --run 1");
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_NE(table.out.find("d1_std_mm"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("n/a"), std::string::npos) << table.out;
  // The column's name ends where its numbers end (the "*" mark stands after both).
  std::stringstream tl(table.out);
  std::string line, head;
  while (std::getline(tl, line) && head.empty())
    if (line.find("from_m") != std::string::npos) head = line;
  ASSERT_FALSE(head.empty()) << table.out;
  const std::size_t d3_end = head.find("d3_std_mm") + std::string("d3_std_mm").size();
  ASSERT_TRUE(std::getline(tl, line)) << table.out;
  ASSERT_GT(line.size(), d3_end) << line;
  EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(line[d3_end - 1]))) << head << "\n" << line;
  EXPECT_TRUE(line[d3_end] == ' ' || line[d3_end] == '*') << head << "\n" << line;
}

TEST_F(OutputPlausibility, ADropoutOfTheLevelOverADefectIsNeitherValidNorOk) {
  // 4 km of the sample line with both rails' level missing over 102000-102400 m (the alignment
  // is there): the section is 0 % valid, its response not scored, the report's strip not "ok".
  std::ifstream in(std::string(TRACKWAVE_SOURCE_DIR) + "/sample_data/line_a_up.csv");
  ASSERT_TRUE(in.good());
  std::ofstream out(dir_ / "drop.csv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("chainage", 0) == 0) {
      out << line << "\n";
      continue;
    }
    const double x = std::stod(line.substr(0, line.find(',')));
    if (x >= 104000) break;
    if (x >= 102000 && x < 102400) {  // chainage,ll_left,ll_right,...: blank both levels
      const auto a = line.find(','), b = line.find(',', a + 1), c = line.find(',', b + 1);
      line = line.substr(0, a) + ",NaN,NaN" + line.substr(c);
    }
    out << line << "\n";
  }
  out.close();
  ASSERT_EQ(Run("ingest " + (dir_ / "drop.csv").string() + " -q --db " + Db()).status, 0);
  auto r = Run("analyze --db " + Db() + " --run 1 --line-speed-kmh 350 --thresholds sample_data/thresholds_paper_table3.csv" +
               kVehicle);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(Run("sections --db " + Db() + " --run 1 --format json").out);
  int checked = 0;
  for (const auto& s : j["sections"]) {
    const double start = s["section_start_m"];
    if (start == 102000 || start == 102200) {
      EXPECT_EQ(s["valid_fraction"], 0.0) << s.dump();  // before: 1.0, the alignment's
      ASSERT_TRUE(s["response"].is_object()) << s.dump();
      EXPECT_EQ(s["response"]["status"], "no_data") << s.dump();
      ++checked;
    }
    if (start == 103600) {
      EXPECT_EQ(s["valid_fraction"], 1.0) << s.dump();
    }
  }
  EXPECT_EQ(checked, 2);
  ASSERT_EQ(Run("report --db " + Db() + " --run 1 --out " + (dir_ / "r.html").string()).status, 0);
  const std::string html = trackwave::testing::SlurpFile(dir_ / "r.html");
  EXPECT_EQ(html.find("<title>102+000 - 102+200: ok</title>"), std::string::npos);
  EXPECT_EQ(html.find("<title>102+200 - 102+400: ok</title>"), std::string::npos);
  EXPECT_NE(html.find("<title>103+600 - 103+800: ok</title>"), std::string::npos);
}

TEST_F(OutputPlausibility, SectionsStatesTheRealUnscoredLengthAtTheSegmentStart) {
  // 200 m of taper (the band's longest wavelength) plus the carbody's settling: 2.3 time
  // constants of the CRH380's bounce (0.92 Hz, damping 0.038) at 350 km/h, 1009 m.
  ASSERT_EQ(Run("ingest sample_data/line_a_up.csv -q --db " + Db()).status, 0);
  ASSERT_EQ(Run("analyze --db " + Db() + " --run 1 --line-speed-kmh 350" + kVehicle).status, 0);
  auto r = Run("sections --db " + Db() + " --run 1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("lead-in 200 m taper + 1009 m settling: the first 1209 m of each segment not scored"),
            std::string::npos) << r.out.substr(0, 400);
  // And that is where the scoring starts: no scored window begins before 100 000 + 1209 m.
  const auto j = nlohmann::json::parse(Run("sections --db " + Db() + " --run 1 --format json").out);
  double first = 1e300;
  for (const auto& s : j["sections"])
    if (!s["response"].is_null() && s["response"]["status"] == "scored")
      first = std::min(first, s["response"]["window_m"][0].get<double>());
  EXPECT_GE(first, 100000.0 + 1209.0 - 0.25);
  EXPECT_LT(first, 100000.0 + 1209.0 + 200.0);
}

}  // namespace
