// SPDX-License-Identifier: GPL-3.0-or-later
// Sections within a band filter's settling length of a record end are flagged near_edge: their
// statistics depend on how the filter extends the record, the others do not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "trackwave/dsp/generator.hpp"
#include "trackwave/scoring/analysis.hpp"

namespace trackwave::scoring {
namespace {

// ll_left of generated track (PSD 1e-7 / f^2 m^2/(1/m), 2-300 m) over [from, to) of 0-20 km.
TrackRecord Track(double from_m, double to_m) {
  static const std::vector<double> y = dsp::GenerateIrregularity(
      [](double f) { return 1e-7 / (f * f) * 1e-3; }, 80000, 0.25, 1.0 / 300, 1.0 / 2, 11);
  TrackRecord r;
  Segment s;
  s.spacing_m = 0.25;
  s.start_chainage_m = from_m;
  auto& ll = s.channels[Channel::kLlLeft];
  ll.assign(y.begin() + static_cast<long>(from_m / 0.25), y.begin() + static_cast<long>(to_m / 0.25));
  r.segments.push_back(s);
  return r;
}

TEST(EdgeFlag, SettlingLengthIsFourPointSixDecayLengthsOfTheLongestWavelength) {
  EXPECT_NEAR(FilterSettlingLength(dsp::Band::Range(70, 150)), 287.3, 0.1);  // 150 m / 2.4045 x 4.6052
  EXPECT_NEAR(FilterSettlingLength(dsp::Band::Range(3, 25)), 47.9, 0.1);
}

TEST(EdgeFlag, SectionsNearTheEndsAreFlaggedAndTheOthersMatchTheUncutRecord) {
  // The review's finding: D3 std of a record's first/last sections was off by -29 % / +17 %
  // with valid 1.00 and no flag.
  const auto full = AnalyzeRecord(Track(0, 20000), ThresholdTable{}, {}, SpeedSource{}, AnalysisOptions{});
  const auto cut = AnalyzeRecord(Track(6000, 14000), ThresholdTable{}, {}, SpeedSource{}, AnalysisOptions{});
  std::map<double, double> reference;
  for (const auto& s : full.stats)
    if (s.band == "D3") reference[s.section_start_m] = s.std_m;
  int flagged = 0;
  double worst_unflagged = 0, worst_flagged = 0;
  for (const auto& s : cut.stats) {
    if (s.band != "D3") continue;
    const double dev = std::abs(s.std_m / reference.at(s.section_start_m) - 1);
    // D3 70-150 m settles in 287 m: the first two and the last two 200 m sections.
    const bool expect = s.section_start_m < 6000 + 287.3 || s.section_end_m > 14000 - 287.3;
    EXPECT_EQ(s.near_edge, expect) << s.section_start_m;
    if (s.near_edge) {
      ++flagged;
      worst_flagged = std::max(worst_flagged, dev);
    } else {
      worst_unflagged = std::max(worst_unflagged, dev);
    }
  }
  EXPECT_EQ(flagged, 4);
  // Beyond the settling length the filter's output is that of the uncut record to about 1 % of
  // its impulse response (seen: the std agrees to below 5e-5); nearer, it does not (seen 3.4 %
  // on this track; the review saw -29 % / +17 % on the sample data's D3).
  EXPECT_LT(worst_unflagged, 1e-3);
  EXPECT_GT(worst_flagged, 2 * worst_unflagged);
  std::printf("D3 std against the uncut record: flagged sections up to %.4f, the others up to %.4f\n", worst_flagged,
              worst_unflagged);
  // The warning counts every section flagged in some band (before: those of the band with the
  // longest wavelength only, 1 where `sections` starred 9).
  std::set<double> any_band;
  for (const auto& s : cut.stats)
    if (s.near_edge) any_band.insert(s.section_start_m);
  bool warned = false;
  for (const auto& w : cut.warnings)
    warned |= w.rfind(std::to_string(any_band.size()) + " sections lie within a band filter's settling length of a "
                      "record end or gap", 0) == 0 &&
              w.find("D3 (70-150 m): 287 m") != std::string::npos;
  EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace trackwave::scoring
