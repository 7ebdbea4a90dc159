// SPDX-License-Identifier: GPL-3.0-or-later
// Input plausibility (session 8): what ingest accepts and how it describes a run.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "../cli/run_cli.hpp"
#include "test_support.hpp"
#include "trackwave/app/ingest.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/dsp/chord.hpp"
#include "trackwave/io/builtin_profiles.hpp"
#include "trackwave/io/profile.hpp"

namespace trackwave::app {
namespace {

namespace fs = std::filesystem;
using testing::FreshTestDir;
using testing::RunTrackwave;

const std::string kSource = TRACKWAVE_SOURCE_DIR;
const std::string kRaitaSample = kSource + "/tests/data/io/raita_layout_sample.csv";

class IngestPlausibility : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = FreshTestDir("trackwave_ingest_plausibility"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// A trackwave-csv file with `rows` rows `step_m` apart: a 110 m wave of 3 mm on ll_left.
void WriteSpaced(const fs::path& file, double step_m, int rows, const std::string& preamble = "") {
  std::ofstream s(file, std::ios::binary);
  s << preamble << "chainage_m,ll_left_mm\n";
  for (int i = 0; i < rows; ++i) {
    const double x = 1000 + step_m * i;
    s << x << ',' << 3.0 * std::sin(2 * 3.14159265358979 * x / 110.0) << '\n';
  }
}

TEST(ResolvableRange, EmptyWhenTheSystemRangeLiesBeyondTheRecord) {
  // The RAITA snippet: a 70-150 m system on a 2.25 m record resolves nothing.
  const auto r = dsp::ResolvableRange(0.25, 2.25, 70, 150);
  EXPECT_TRUE(r.Empty());
  EXPECT_EQ(r.source, "measurement system and record length");
  EXPECT_EQ(dsp::BandCoverage(r, 70, 150), dsp::Coverage::kUnresolved);
  EXPECT_EQ(dsp::BandCoverage(r, 1, 2), dsp::Coverage::kUnresolved);
  const auto full = dsp::ResolvableRange(0.25, 5000, 1.5, 120);
  EXPECT_FALSE(full.Empty());
  EXPECT_EQ(dsp::BandCoverage(full, 3, 25), dsp::Coverage::kResolved);
  EXPECT_EQ(dsp::BandCoverage(full, 70, 150), dsp::Coverage::kPartial);
  EXPECT_EQ(dsp::BandCoverage(full, 120, 200), dsp::Coverage::kUnresolved);  // touching is not resolving
}

TEST_F(IngestPlausibility, ShortRaitaRunResolvesNoBandAndSaysSo) {
  const auto run = PrepareRun(kRaitaSample, io::BuiltinProfileByName("raita-tg-master"));
  EXPECT_TRUE(run.resolvable.Empty());
  // Stored as it is (70 above 2.25: nothing resolved), not clipped into a plausible range.
  EXPECT_DOUBLE_EQ(run.provenance.resolvable_min_wavelength_m, 70);
  EXPECT_NEAR(run.provenance.resolvable_max_wavelength_m, 2.25, 1e-9);
  ASSERT_EQ(run.bands.size(), 4u);  // D1, D2, D3 level, D3 alignment
  for (const auto& b : run.bands) EXPECT_EQ(b.coverage, dsp::Coverage::kUnresolved) << b.Label();

  const auto r = RunTrackwave("ingest tests/data/io/raita_layout_sample.csv --profile raita-tg-master --db " +
                                  (dir_ / "t.db").string(), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.find("resolves 70-2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("resolves no wavelength (short end 70 m, long end 2.25 m: measurement system and record "
                       "length)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("D1 (3-25 m) not resolved"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
  const auto j = RunTrackwave("ingest tests/data/io/raita_layout_sample.csv --profile raita-tg-master --format json "
                              "--db " + (dir_ / "u.db").string(), dir_);
  ASSERT_EQ(j.status, 0) << j.err;
  const auto item = nlohmann::json::parse(j.out)["files"][0];
  EXPECT_TRUE(item["resolvable_wavelength_m"].is_null());
  EXPECT_EQ(item["bands"][0]["coverage"], "not resolved");
}

TEST_F(IngestPlausibility, NyquistComesFromTheSourceSpacingNotTheResampledGrid) {
  // 1 m rows resampled onto the 0.25 m grid resolve 2 m at the short end, not 0.5 m.
  const auto file = (dir_ / "one_metre.csv").string();
  WriteSpaced(file, 1.0, 2001);
  const auto run = PrepareRun(file, io::CanonicalProfile());
  EXPECT_DOUBLE_EQ(run.record.segments.front().spacing_m, 0.25);
  EXPECT_DOUBLE_EQ(run.record.source_spacing_m, 1.0);
  EXPECT_DOUBLE_EQ(run.resolvable.min_m, 2.0);
  EXPECT_DOUBLE_EQ(run.provenance.resolvable_min_wavelength_m, 2.0);
  EXPECT_NEAR(run.resolvable.max_m, 2000.0, 1e-9);
  // Every standard band lies in 2-2000 m.
  for (const auto& b : run.bands) EXPECT_EQ(b.coverage, dsp::Coverage::kResolved) << b.Label();
  const auto native = (dir_ / "quarter.csv").string();
  WriteSpaced(native, 0.25, 801);
  EXPECT_DOUBLE_EQ(PrepareRun(native, io::CanonicalProfile()).resolvable.min_m, 0.5);
}

TEST_F(IngestPlausibility, AShortRecordResolvesD1ButNotD3) {
  const auto file = (dir_ / "short.csv").string();
  WriteSpaced(file, 0.25, 201);  // 50 m
  const auto run = PrepareRun(file, io::CanonicalProfile());
  ASSERT_EQ(run.bands.size(), 3u);  // level only: D1, D2, D3
  EXPECT_EQ(run.bands[0].coverage, dsp::Coverage::kResolved);
  EXPECT_EQ(run.bands[1].coverage, dsp::Coverage::kPartial);
  EXPECT_EQ(run.bands[2].coverage, dsp::Coverage::kUnresolved);
  EXPECT_EQ(run.bands[2].Label(), "D3 (70-150 m)");
}

TEST_F(IngestPlausibility, UnitMistakesAreRefusedOrWarnedAndSpikesReported) {
  // Chainage in km: refused, exit 1, nothing stored.
  {
    std::ofstream s(dir_ / "km.csv", std::ios::binary);
    s << "chainage_m,ll_left_mm\n";
    for (int i = 0; i < 1000; ++i) s << fmt::format("{:.5f},{:.3f}\n", 100.0 + 0.00025 * i, std::sin(i / 40.0));
  }
  const auto db = (dir_ / "t.db").string();
  auto r = RunTrackwave("ingest " + (dir_ / "km.csv").string() + " --db " + db, dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("km.csv: chainage: rows 0.00025 m apart"), std::string::npos) << r.err;
  // A smooth channel in metres: stored with a warning on stderr (the repair list on stdout
  // stays for changes).
  {
    std::ofstream s(dir_ / "metres.csv", std::ios::binary);
    s << "chainage_m,ll_left_mm\n";
    for (int i = 0; i < 1000; ++i) s << fmt::format("{:.2f},{:.6f}\n", 100.0 + 0.25 * i, 0.004 * std::sin(i / 40.0));
  }
  r = RunTrackwave("ingest " + (dir_ / "metres.csv").string() + " --db " + db, dir_);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning: " + (dir_ / "metres.csv").string() + ": ll_left: standard deviation"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("suspect_units"), std::string::npos) << r.out;
  // A 500 mm spike: masked and counted in the summary.
  {
    std::ofstream s(dir_ / "spike.csv", std::ios::binary);
    s << "chainage_m,ll_left_mm\n";
    for (int i = 0; i < 1000; ++i) s << fmt::format("{:.2f},{:.3f}\n", 100.0 + 0.25 * i, i == 500 ? 500.0 : 2 * std::sin(i / 40.0));
  }
  r = RunTrackwave("ingest " + (dir_ / "spike.csv").string() + " --db " + db, dir_);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("repair masked_spike: ll_left: isolated samples more than 20.9 mm from both neighbours masked"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(first at line 502: 500 mm) (1)"), std::string::npos) << r.out;
}

TEST_F(IngestPlausibility, BundledSamplesPassWithoutWarnings) {
  for (const auto& [file, profile] : std::vector<std::pair<std::string, std::string>>{
           {"sample_data/line_a_up.csv", "trackwave-csv"},
           {"sample_data/line_a_up_20261218.csv", "trackwave-csv"},
           {"sample_data/line_a_down_cn_gbk.csv", "cn-inspection-gbk"},
           {"tests/data/io/raita_layout_sample.csv", "raita-tg-master"}}) {
    const auto run = PrepareRun(kSource + "/" + file, io::BuiltinProfileByName(profile));
    for (const auto& rep : run.record.repairs) {
      EXPECT_NE(rep.kind, "masked_spike") << file;
      EXPECT_NE(rep.kind, "suspect_units") << file;
    }
  }
}

}  // namespace
}  // namespace trackwave::app
