// SPDX-License-Identifier: GPL-3.0-or-later
// Physical plausibility at ingest: unit mistakes refused or warned, isolated spikes masked.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <sstream>
#include <string>

#include "trackwave/core/error.hpp"
#include "trackwave/io/plausibility.hpp"
#include "trackwave/io/reader.hpp"

namespace trackwave::io {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A trackwave-csv text: chainage from 1000 m in `step` m, columns `columns` filled by `value(i, x)`.
std::string Table(int rows, double step, const std::string& columns,
                  const std::function<std::string(int, double)>& value) {
  std::ostringstream s;
  s.precision(10);
  s << "chainage_m," << columns << "\n";
  for (int i = 0; i < rows; ++i) {
    const double x = 1000 + step * i;
    s << x << ',' << value(i, x) << '\n';
  }
  return s.str();
}

std::string Wave(double x, double scale = 1) {
  std::ostringstream s;
  s.precision(10);
  s << scale * (3 * std::sin(2 * kPi * x / 110) + 0.4 * std::sin(2 * kPi * x / 7.3));
  return s.str();
}

TrackRecord Read(const std::string& text, RepairOptions options = {}) {
  return BuildRecord(ParseTable(text, CanonicalProfile(), "p.csv"), options);
}

std::string Refusal(const std::string& text, RepairOptions options = {}) {
  try {
    Read(text, options);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return {};
}

const Repair* Find(const TrackRecord& r, const std::string& kind) {
  for (const auto& x : r.repairs)
    if (x.kind == kind) return &x;
  return nullptr;
}

TEST(Plausibility, ChainageInKilometresIsRefused) {
  // 0.25 m written as 0.00025: chainage in km in a metres column.
  std::ostringstream s;
  s << "chainage_m,ll_left_mm\n";
  for (int i = 0; i < 4000; ++i) s << fmt::format("{:.5f},{}\n", 1.0 + 0.00025 * i, Wave(0.25 * i));
  const auto msg = Refusal(s.str());
  EXPECT_NE(msg.find("p.csv: chainage: rows 0.00025 m apart"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 2 at 1 m, line 3 at 1.00025 m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected 0.05-10 m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("in km?"), std::string::npos) << msg;
}

TEST(Plausibility, CoarseSpacingIsRefusedOrNeedsItsGapLimit) {
  const auto coarse = Table(200, 20, "ll_left_mm", [](int, double x) { return Wave(x); });
  EXPECT_NE(Refusal(coarse, {0.25, 50, true}).find("expected 0.05-10 m"), std::string::npos);
  // 2.25 m rows under the default 2 m gap limit: said so, not "no segment of two samples".
  const auto rows = Table(400, 2.25, "ll_left_mm", [](int, double x) { return Wave(x); });
  const auto msg = Refusal(rows);
  EXPECT_NE(msg.find("rows 2.25 m apart (median step), more than max_gap_m = 2 m"), std::string::npos) << msg;
  // With the limit above the spacing the file reads, resampled, and keeps its source spacing.
  const auto rec = Read(rows, {0.25, 3.0, true});
  EXPECT_DOUBLE_EQ(rec.source_spacing_m, 2.25);
  EXPECT_NE(Find(rec, "resampled"), nullptr);
}

TEST(Plausibility, AbsoluteGaugeInTheDeviationChannelIsRefused) {
  const auto text = Table(50, 0.25, "ll_left_mm,gauge_mm", [](int, double x) { return Wave(x) + ",1435.2"; });
  const auto msg = Refusal(text);
  EXPECT_NE(msg.find("p.csv: line 2: gauge 1435.2 mm: expected a gauge deviation"), std::string::npos) << msg;
  EXPECT_NE(msg.find("absolute gauge"), std::string::npos) << msg;
  // One sample beyond 100 mm is refused too (naming its line); 60 mm is bad track, but track.
  const auto one = Table(50, 0.25, "ll_left_mm,gauge_mm",
                         [](int i, double x) { return Wave(x) + (i == 7 ? ",120" : ",60"); });
  EXPECT_NE(Refusal(one).find("line 9: gauge 120 mm"), std::string::npos);
  EXPECT_NO_THROW(Read(Table(50, 0.25, "ll_left_mm,gauge_mm", [](int, double x) { return Wave(x) + ",60"; })));
}

TEST(Plausibility, ValuesInMetresAreRefusedOrWarned) {
  // A 1 mm wave written 0.001: std 0.0007 "mm", flatter than any measured track.
  const auto metres = Table(4000, 0.25, "ll_left_mm", [](int, double x) {
    return std::to_string(0.001 * std::sin(2 * kPi * x / 110));
  });
  const auto msg = Refusal(metres);
  EXPECT_NE(msg.find("p.csv: channel ll_left, lines 2-4001: standard deviation 0.00071 mm over 4000 samples"),
            std::string::npos) << msg;
  EXPECT_NE(msg.find("values in metres rather than mm"), std::string::npos) << msg;
  // A 3 mm wave in metres could still be (very smooth) track: a warning, nothing changed.
  const auto rec = Read(Table(4000, 0.25, "ll_left_mm", [](int, double x) { return Wave(x, 0.001); }));
  const Repair* w = Find(rec, "suspect_units");
  ASSERT_NE(w, nullptr);
  EXPECT_TRUE(IsWarning(*w));
  EXPECT_EQ(w->count, 0);
  EXPECT_NE(w->detail.find("ll_left: standard deviation 0.0021 mm"), std::string::npos) << w->detail;
  // The same in mm: nothing to say.
  EXPECT_TRUE(Read(Table(4000, 0.25, "ll_left_mm", [](int, double x) { return Wave(x); })).repairs.empty());
}

// The standard deviation skips missing samples and does not cancel on a channel far from zero:
// a 1 mm wave in metres on a 60 mm cross level, every seventh sample missing, in a row count
// that is no multiple of four (the moments add four samples at a time). The last row's is missing:
// the lines quoted end at the last present one.
TEST(Plausibility, TheFlatnessCheckCountsOnlyPresentSamplesAndKeepsItsPrecisionOffZero) {
  int present = 0;
  const auto text = Table(4001, 0.25, "ll_left_mm,cross_level_mm", [&](int i, double x) {
    if (i % 7 == 3) return Wave(x) + ",";
    ++present;
    return Wave(x) + "," + fmt::format("{:.9f}", 60 + 0.001 * std::sin(2 * kPi * x / 110));
  });
  const auto msg = Refusal(text);
  EXPECT_NE(msg.find(fmt::format("channel cross_level, lines 2-4001: standard deviation 0.00071 mm over {} samples",
                                 present)),
            std::string::npos)
      << msg;
}

TEST(Plausibility, ADeadChannelIsRefusedButAShortFlatOneIsNotJudged) {
  const auto dead = Table(400, 0.25, "ll_left_mm,al_left_mm", [](int, double x) { return Wave(x) + ",0"; });
  EXPECT_NE(Refusal(dead).find("channel al_left, lines 2-401: standard deviation 0 mm"), std::string::npos);
  // 100 samples (25 m) of a band-filtered long wave can be constant at 0.01 mm resolution.
  EXPECT_NO_THROW(Read(Table(100, 0.25, "ll_left_mm,al_left_mm", [](int, double x) { return Wave(x) + ",0.31"; })));
}

TEST(Plausibility, AChannelMissingInMostRowsIsWarnedAndADeadOneSaysSo) {
  // ll_right: no number at all; al_left: 30 % numbers; al_right: 60 % (no warning).
  const auto text = Table(400, 0.25, "ll_left_mm,ll_right_mm,al_left_mm,al_right_mm", [](int i, double x) {
    return Wave(x) + ",err," + (i % 10 < 3 ? Wave(x) : std::string("NaN")) + "," + (i % 10 < 6 ? Wave(x) : std::string(""));
  });
  const auto rec = Read(text);
  std::vector<std::string> warned;
  for (const auto& r : rec.repairs)
    if (r.kind == "suspect_coverage") warned.push_back(r.detail);
  ASSERT_EQ(warned.size(), 2u);
  EXPECT_EQ(warned[0], "ll_right: no value in any of its 400 rows is a number: a dead channel (its sections have no "
                       "statistics)");
  EXPECT_EQ(warned[1], "al_left: only 120 of its 400 values (30 %) are numbers: a failing sensor? sections where it is "
                       "missing are not scored");
  EXPECT_TRUE(IsWarning(*Find(rec, "suspect_coverage")));
}

TEST(Plausibility, AnIsolatedSpikeIsMaskedAndCounted) {
  // The review's case: one 500 mm sample in a level channel.
  const auto rec = Read(Table(4000, 0.25, "ll_left_mm,ll_right_mm", [](int i, double x) {
    return (i == 2000 ? std::string("500") : Wave(x)) + "," + Wave(x + 3);
  }));
  const Repair* r = Find(rec, "masked_spike");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->count, 1);
  EXPECT_NE(r->detail.find("ll_left: isolated samples more than 20.9 mm from both neighbours masked"),
            std::string::npos) << r->detail;
  EXPECT_NE(r->detail.find("first at line 2002: 500 mm"), std::string::npos) << r->detail;
  const auto& ll = rec.segments.at(0).channels.at(Channel::kLlLeft);
  EXPECT_TRUE(std::isnan(ll[2000]));
  EXPECT_FALSE(std::isnan(ll[1999]));
  EXPECT_FALSE(std::isnan(ll[2001]));
  EXPECT_EQ(rec.repairs.size(), 1u);  // the right rail is untouched
}

TEST(Plausibility, SpikesOfUpToThreeSamplesAndAtTheEndsAreMasked) {
  const auto rec = Read(Table(800, 0.25, "al_left_mm", [](int i, double x) {
    if (i == 0 || i == 799) return std::string("-80");
    if (i >= 300 && i < 302) return std::string("45");   // two samples
    if (i >= 500 && i < 503) return std::string("-60");  // three
    return Wave(x);
  }));
  const Repair* r = Find(rec, "masked_spike");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->count, 7);
  const auto& al = rec.segments.at(0).channels.at(Channel::kAlLeft);
  for (int i : {0, 300, 301, 500, 501, 502, 799}) EXPECT_TRUE(std::isnan(al[static_cast<std::size_t>(i)])) << i;
}

TEST(Plausibility, RealGeometryAndStepsAreNotSpikes) {
  // A 20 mm, 3 m wave (a bad D1 defect) moves 10.5 mm per 0.25 m step: kept. A 30 mm step that
  // stays is a feature of the data (not isolated): kept. So is a 4-sample plateau.
  const auto rec = Read(Table(2000, 0.25, "ll_left_mm", [](int i, double x) {
    if (i >= 200 && i < 260) return std::to_string(20 * std::sin(2 * kPi * x / 3.0));
    if (i >= 1000 && i < 1004) return std::string("60");
    return std::to_string(std::sin(2 * kPi * x / 110) + (i >= 1500 ? 30.0 : 0.0));
  }));
  EXPECT_EQ(Find(rec, "masked_spike"), nullptr);
}

TEST(Plausibility, TheSpikeLimitGrowsWithTheSpacing) {
  EXPECT_NEAR(SpikeLimitM(0.25), 0.020 + 0.03 * 0.0625 / 2, 1e-12);
  EXPECT_GT(SpikeLimitM(1.0), SpikeLimitM(0.25));
}

TEST(Plausibility, ADecreasingRunNamesTheSpikesFileLine) {
  const auto rec = Read(Table(400, -0.25, "ll_left_mm", [](int i, double x) {
    return i == 10 ? std::string("300") : Wave(x);
  }));
  const Repair* r = Find(rec, "masked_spike");
  ASSERT_NE(r, nullptr);
  EXPECT_NE(r->detail.find("first at line 12: 300 mm"), std::string::npos) << r->detail;
}

}  // namespace
}  // namespace trackwave::io
