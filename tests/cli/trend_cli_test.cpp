// SPDX-License-Identifier: GPL-3.0-or-later
// trackwave trend on histories a track engineer meets: a tamping between runs, runs scored in
// different sensitive bands, a run whose section had no usable input. Runs are written here,
// ingested, analysed and trended by the trackwave binary.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../app/test_support.hpp"
#include "run_cli.hpp"
#include "trackwave/app/trend.hpp"

namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

using Result = trackwave::testing::CliResult;

class TrendCli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = trackwave::testing::FreshTestDir("trackwave_trend"); }
  void TearDown() override { fs::remove_all(dir_); }
  Result Run(const std::string& args) { return trackwave::testing::RunTrackwave(args, dir_); }
  std::string Db() const { return (dir_ / "t.db").string(); }

  /// A 4 km run at 0.25 m: a 110 m long-wave defect of `amp_mm` on both rails' level at
  /// 2000-2660 m over a background of a few small waves (a different phase per run stands for
  /// the measurement's repeatability), speed `kmh`; the level of both rails NaN over
  /// [nan_from, nan_to).
  void Ingest(int k, const std::string& date, double amp_mm, double kmh = 350, double nan_from = -1, double nan_to = -1) {
    const fs::path file = dir_ / fmt::format("run{}.csv", k);
    {
      std::ofstream f(file);
      f << "# line: TEST-T\n# track: up\n# date: " << date
        << "\nchainage_m,ll_left_mm,ll_right_mm,al_left_mm,al_right_mm,speed_kmh\n";
      const double phase = 0.05 * k;
      for (int i = 0; i < 16000; ++i) {
        const double x = 0.25 * i;
        const double w = x >= 2000 && x < 2660 ? amp_mm * std::sin(2 * kPi * (x - 2000) / 110) : 0.0;
        const double bg = 0.3 * std::sin(2 * kPi * x / 37 + phase) + 0.2 * std::sin(2 * kPi * x / 71 + 2 * phase) +
                          0.25 * std::sin(2 * kPi * x / 173 + 3 * phase);
        const bool nan = x >= nan_from && x < nan_to;
        const std::string l = nan ? "NaN" : fmt::format("{:.4f}", w + bg);
        const std::string r = nan ? "NaN" : fmt::format("{:.4f}", w + 0.9 * bg);
        f << fmt::format("{:.2f},{},{},{:.4f},{:.4f},{}\n", x, l, r, 0.4 * std::sin(2 * kPi * x / 53 + phase),
                         0.4 * std::sin(2 * kPi * x / 53 + phase), kmh);
      }
    }
    const auto r = Run("ingest " + file.string() + " --db " + Db() + " -q");
    ASSERT_EQ(r.status, 0) << r.err;
  }
  void Analyse(const std::string& extra = "") {
    const auto r = Run("analyze --db " + Db() + " --all --thresholds sample_data/thresholds_paper_table3.csv -q " + extra);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  nlohmann::json Section(const nlohmann::json& trend, double start_m) {
    for (const auto& s : trend["sections"])
      if (s["section_start_m"].get<double>() == start_m) return s;
    ADD_FAILURE() << "no section at " << start_m;
    return nlohmann::json::object();
  }
  fs::path dir_;
};

// The reviewer's tamping case: 5.9 mm in November, tamped to 2.45 mm in December, regrowing
// 3.2 and 3.9 mm in January and February against the 4 mm management amplitude of 350 km/h.
// A straight line through all four says "stable, -5.7 mm/yr"; since the tamping the defect
// grows about 8 mm a year and reaches the limit within days.
TEST_F(TrendCli, ATampingStartsTheFitAfresh) {
  const char* dates[] = {"2026-11-01", "2026-12-01", "2027-01-05", "2027-02-05"};
  const double amp[] = {5.9, 2.45, 3.2, 3.9};
  for (int k = 0; k < 4; ++k) Ingest(k, dates[k], amp[k]);
  Analyse();
  auto r = Run("trend --db " + Db() + " --line TEST-T --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = Section(nlohmann::json::parse(r.out), 2200);
  ASSERT_EQ(s["values"].size(), 4u);
  EXPECT_EQ(s["since_drop_date"], "2026-12-01");
  EXPECT_EQ(s["fitted_runs"], 3);
  EXPECT_FALSE(s["values"][0]["in_fit"].get<bool>());
  EXPECT_TRUE(s["values"][1]["in_fit"].get<bool>());
  EXPECT_EQ(s["status"], "growing");
  // (3.9 - 2.45) mm over 66 days, give or take the background: 8 mm a year.
  EXPECT_NEAR(s["rate_per_year"].get<double>(), 8.0, 1.5);
  ASSERT_TRUE(s["projected_date"].is_string());
  EXPECT_LE(s["projected_date"].get<std::string>(), "2027-02-28");
  ASSERT_FALSE(s["notes"].empty());
  EXPECT_NE(s["notes"][0].get<std::string>().find("since the drop at 2026-12-01: maintenance?"), std::string::npos);
  // The background sections (about 0.7 mm, a few % apart from run to run) have no step.
  EXPECT_TRUE(Section(nlohmann::json::parse(r.out), 400)["since_drop_date"].is_null());

  r = Run("trend --db " + Db() + " --line TEST-T");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("(since the drop at 2026-12-01: maintenance?)"), std::string::npos) << r.out;
  r = Run("trend --db " + Db() + " --line TEST-T --format csv");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find(",status,in_fit,since_drop,notes\n"), std::string::npos);
  EXPECT_NE(r.out.find("2200.0,2400.0,long_wave_peak_mm,4,1,2026-11-01,"), std::string::npos);
  EXPECT_NE(r.out.find(",growing,0,2026-12-01,"), std::string::npos) << r.out;
}

TEST(TrendStep, AFallIsAStepOnlyBeyondAQuarterAndTheFloor) {
  using trackwave::app::LastMaintenanceStep;
  auto series = [](std::vector<double> v) {
    std::vector<trackwave::compare::TrendSample> s;
    for (std::size_t k = 0; k < v.size(); ++k) s.push_back({static_cast<long long>(k + 1), fmt::format("2026-0{}-01", k + 1), v[k]});
    return s;
  };
  EXPECT_EQ(LastMaintenanceStep(series({5.92, 2.45, 3.19, 3.93}), "long_wave_peak_mm", 4.0), 1u);
  // 21 % and 0.56 mm: the largest falls between runs of an untouched line (docs/commands.md#trend).
  EXPECT_EQ(LastMaintenanceStep(series({3.02, 2.46, 3.1}), "long_wave_peak_mm", 4.0), 0u);
  // A quarter of a small value is below the floor of 0.8 mm (a fifth of the 4 mm limit).
  EXPECT_EQ(LastMaintenanceStep(series({1.2, 0.6, 0.7}), "long_wave_peak_mm", 4.0), 0u);
  // The last of two steps.
  EXPECT_EQ(LastMaintenanceStep(series({5.0, 2.0, 4.5, 1.5, 2.0}), "long_wave_peak_mm", 4.0), 3u);
  // No limit (a standard deviation): a floor of 0.1 mm.
  EXPECT_EQ(LastMaintenanceStep(series({1.0, 0.5, 0.55}), "d2_std_mm", std::nan("")), 1u);
  EXPECT_EQ(LastMaintenanceStep(series({0.3, 0.21}), "d1_std_mm", std::nan("")), 0u);
}

// Runs 1 and 2 at 250 km/h score the section's peak in the 40-160 m band against 5 mm; run 3
// at 350 km/h in 55-220 m against 4 mm. Their peaks are not one quantity growing: only the
// runs scored like the latest enter its history, the others are named with the reason.
TEST_F(TrendCli, PeaksOfAnotherSensitiveBandAreLeftOut) {
  Ingest(0, "2026-11-01", 3.0, 250);
  Ingest(1, "2026-12-01", 3.3, 250);
  Ingest(2, "2027-01-05", 3.1, 350);
  Analyse();
  auto r = Run("trend --db " + Db() + " --line TEST-T --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = Section(nlohmann::json::parse(r.out), 2200);
  ASSERT_EQ(s["values"].size(), 1u);
  EXPECT_EQ(s["values"][0]["run_id"], 3);
  EXPECT_EQ(s["limit"].get<double>(), 4.0);
  ASSERT_EQ(s["left_out"].size(), 2u);
  EXPECT_EQ(s["left_out"][0]["run_id"], 1);
  EXPECT_NE(s["left_out"][0]["reason"].get<std::string>().find("40-160 m band against limit 5.00 mm, the latest run in "
                                                                 "55-220 m against limit 4.00 mm"),
            std::string::npos)
      << s["left_out"][0]["reason"];
  EXPECT_NE(r.err.find("run 1 is left out of"), std::string::npos) << r.err;
  EXPECT_EQ(s["status"], "undetermined");
  r = Run("trend --db " + Db() + " --line TEST-T --all");
  EXPECT_NE(r.out.find("run 2 (2026-12-01) left out: scored in the 40-160 m band"), std::string::npos) << r.out;
}

// The latest run's level is NaN on both rails over the whole section 2200-2400 m: the model ran
// over a straight line bridging it. Its small predicted acceleration is not good track.
TEST_F(TrendCli, ACarbodyValueOverBridgedInputIsLeftOut) {
  const char* dates[] = {"2026-11-01", "2026-12-01", "2027-01-05", "2027-02-05"};
  for (int k = 0; k < 4; ++k) Ingest(k, dates[k], 5.0 + 0.5 * k, 350, k == 3 ? 2150 : -1, k == 3 ? 2450 : -1);
  Analyse("--vehicle sample_data/vehicles/crh380.toml --engine frf");
  auto r = Run("trend --db " + Db() + " --line TEST-T --metric carbody_acc_z_ms2 --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = Section(nlohmann::json::parse(r.out), 2200);
  ASSERT_EQ(s["values"].size(), 3u) << s.dump();
  for (const auto& v : s["values"]) EXPECT_NE(v["run_id"], 4);
  ASSERT_EQ(s["left_out"].size(), 1u) << s.dump();
  EXPECT_EQ(s["left_out"][0]["run_id"], 4);
  EXPECT_TRUE(s["left_out"][0]["value"].is_null());
  EXPECT_NE(s["left_out"][0]["reason"].get<std::string>().find("no usable input"), std::string::npos);
  // The geometry history leaves the run out the same way.
  r = Run("trend --db " + Db() + " --line TEST-T --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Section(nlohmann::json::parse(r.out), 2200)["values"].size(), 3u);

  // Run 1 scored over another model input band than the latest run: not comparable, left out.
  r = Run("analyze --db " + Db() + " --run 1 --thresholds sample_data/thresholds_paper_table3.csv -q "
          "--vehicle sample_data/vehicles/crh380.toml --engine frf --response-band 5:150");
  ASSERT_EQ(r.status, 0) << r.err;
  r = Run("trend --db " + Db() + " --line TEST-T --metric carbody_acc_z_ms2 --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("run 1 was scored with"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not comparable, so it is left out"), std::string::npos) << r.err;
  const auto t = Section(nlohmann::json::parse(r.out), 2200);
  ASSERT_EQ(t["values"].size(), 2u) << t.dump();
  EXPECT_EQ(t["values"][0]["run_id"], 2);
}

}  // namespace
