// SPDX-License-Identifier: GPL-3.0-or-later
// The section grid and the section speed (scoring/sections.hpp): one rule for the geometry
// statistics and the response scoring.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/scoring/analysis.hpp"
#include "trackwave/scoring/sections.hpp"

namespace trackwave::scoring {
namespace {

// A segment of `n` samples every 0.25 m from `start_m`, with a speed channel of `speed_ms`.
Segment SpeedSegment(double start_m, std::size_t n, double speed_ms) {
  Segment s;
  s.start_chainage_m = start_m;
  s.spacing_m = 0.25;
  s.channels[Channel::kLlLeft].assign(n, 0.0);
  s.channels[Channel::kSpeed].assign(n, speed_ms);
  return s;
}

TEST(SectionGrid, SpansTheSectionsTheSegmentsTouchOnRoundChainageGapsIncluded) {
  TrackRecord r;
  r.segments.push_back(SpeedSegment(150.0, 401, 80.0));   // 150-250 m
  r.segments.push_back(SpeedSegment(1010.0, 41, 80.0));  // 1010-1020 m, after a gap
  const SectionGrid g = MakeSectionGrid(r, 200.0);
  EXPECT_EQ(g.first, 0);
  EXPECT_EQ(g.last, 5);
  EXPECT_EQ(g.size(), 6u);
  EXPECT_EQ(g.IndexOf(199.999), 0);
  EXPECT_EQ(g.IndexOf(200.0), 1);
  EXPECT_EQ(g.OffsetOf(1015.0), 5);
  EXPECT_DOUBLE_EQ(g.StartOf(g.IndexAt(5)), 1000.0);
  EXPECT_DOUBLE_EQ(g.MidOf(1), 300.0);
}

TEST(SectionGrid, NegativeChainageRoundsDown) {
  TrackRecord r;
  r.segments.push_back(SpeedSegment(-50.0, 401, 80.0));  // -50-50 m
  const SectionGrid g = MakeSectionGrid(r, 200.0);
  EXPECT_EQ(g.first, -1);
  EXPECT_EQ(g.last, 0);
  EXPECT_EQ(g.OffsetOf(-0.1), 0);
  EXPECT_DOUBLE_EQ(g.StartOf(g.first), -200.0);
}

TEST(SectionGrid, ARecordWithoutSegmentsIsAnErrorNamingWhatIsMissing) {
  try {
    MakeSectionGrid(TrackRecord{}, 200.0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no segments"), std::string::npos) << e.what();
  }
  TrackRecord r;
  r.segments.push_back(SpeedSegment(0.0, 10, 80.0));
  EXPECT_THROW(MakeSectionGrid(r, 0.0), ConfigError);
  // The map form keeps its empty answer for no segments (no section, so no speed).
  EXPECT_TRUE(SectionSpeeds(TrackRecord{}, SpeedSource{}, 200.0).empty());
}

TEST(SectionSpeeds, LineSpeedsThenTheFixedSpeedThenTheSpeedChannelsMean) {
  TrackRecord r;
  Segment s = SpeedSegment(0.0, 2400, 80.0);  // 0-599.75 m: sections 0, 1, 2
  auto& v = s.channels[Channel::kSpeed];
  for (std::size_t i = 0; i < 800; ++i) v[i] = i % 2 ? 70.0 : 90.0;  // section 0: mean 80
  v[801] = std::numeric_limits<double>::quiet_NaN();                   // skipped, not 0
  for (std::size_t i = 1600; i < 2400; ++i) v[i] = std::numeric_limits<double>::quiet_NaN();
  r.segments.push_back(s);
  const SectionGrid g = MakeSectionGrid(r, 200.0);

  SpeedSource channel;
  const auto by_channel = SectionSpeedsOnGrid(r, g, channel);
  ASSERT_EQ(by_channel.size(), 3u);
  EXPECT_DOUBLE_EQ(*by_channel[0], 80.0);
  EXPECT_DOUBLE_EQ(*by_channel[1], 80.0);
  EXPECT_FALSE(by_channel[2]) << "a section whose speed samples are all masked has no speed";

  SpeedSource fixed;
  fixed.fixed_speed_ms = 50.0;
  for (const auto& s : SectionSpeedsOnGrid(r, g, fixed)) EXPECT_DOUBLE_EQ(*s, 50.0);

  SpeedSource line = fixed;
  line.line_speeds = LineSpeedProfile{{{0.0, 250.0, 60.0}}};  // read at each section's middle
  const auto by_line = SectionSpeedsOnGrid(r, g, line);
  EXPECT_DOUBLE_EQ(*by_line[0], 60.0);
  EXPECT_DOUBLE_EQ(*by_line[1], 50.0) << "300 m lies beyond the profile: the fixed speed";

  SpeedSource none;
  none.use_speed_channel = false;
  for (const auto& s : SectionSpeedsOnGrid(r, g, none)) EXPECT_FALSE(s);

  const auto map = SectionSpeeds(r, channel, 200.0);
  ASSERT_EQ(map.size(), 2u);
  EXPECT_DOUBLE_EQ(map.at(0), 80.0);
  EXPECT_EQ(map.count(2), 0u);
}

}  // namespace
}  // namespace trackwave::scoring
