// SPDX-License-Identifier: GPL-3.0-or-later
// The vehicle-track commands' option parsing, without a vehicle file or a database: the
// defaults, and values refused before anything is opened.
#include <gtest/gtest.h>

#include <sstream>

#include "trackwave/core/units.hpp"
#include "commands/vtsdm.hpp"

namespace trackwave::cli {
namespace {

// No file of these names exists: a parser that opened one would fail.
const std::string kVehicle = "no_such_vehicle.toml";

struct Quiet {
  std::ostringstream out, err;
  Context ctx{Verbosity::kQuiet, false, out, err};
};

TEST(ParseModal, DefaultsToATableAndRefusesCsv) {
  Quiet q;
  const auto o = ParseModal({"--vehicle", kVehicle}, q.ctx);
  EXPECT_EQ(o.vehicle_file, kVehicle);
  EXPECT_EQ(o.format, present::Format::kTable);
  EXPECT_THROW(ParseModal({"--vehicle", kVehicle, "--format", "csv"}, q.ctx), UsageError);
}

TEST(ParseResponse, SpeedsInMetresPerSecondAndNoFlexibleLateral) {
  Quiet q;
  const auto o = ParseResponse({"--vehicle", kVehicle, "--speeds", "250,350", "--point-x-m", "8.6875"}, q.ctx);
  ASSERT_EQ(o.speeds_ms.size(), 2u);
  EXPECT_DOUBLE_EQ(o.speeds_ms[1], units::KmhToMs(350));
  EXPECT_EQ(o.wavelengths_m.size(), 17u);  // 40:200:10
  EXPECT_EQ(o.track, "rigid");
  EXPECT_EQ(o.format, present::Format::kCsv);
  EXPECT_EQ(o.point.x_m, 8.6875);
  EXPECT_THROW(ParseResponse({"--vehicle", kVehicle, "--speeds", "300", "--track", "flexible", "--direction", "lateral"},
                             q.ctx),
               UsageError);
  EXPECT_THROW(ParseResponse({"--vehicle", kVehicle, "--speeds", "300", "--format", "table"}, q.ctx), UsageError);
}

TEST(ParseSimulate, SineDefaults) {
  Quiet q;
  const auto o = ParseSimulate({"--vehicle", kVehicle, "--speed", "350", "--sine", "110:2:10"}, q.ctx);
  EXPECT_EQ(o.input, SimulateInput::kSine);
  EXPECT_EQ(o.track, "flexible");
  EXPECT_EQ(o.sine.wavelength_m, 110);
  EXPECT_DOUBLE_EQ(o.sine.amplitude_m, 0.002);
  EXPECT_EQ(o.sine_amplitude_mm, 2);
  EXPECT_EQ(o.sine.waves, 10);
  EXPECT_EQ(o.sine.direction, vtsdm::Direction::kVertical);
  EXPECT_DOUBLE_EQ(o.dt_s, 0.001);
  EXPECT_DOUBLE_EQ(o.record_every_s, 0.005);
  EXPECT_EQ(o.format, present::Format::kTable);
  EXPECT_FALSE(o.out);
}

TEST(ParseSimulate, MeasuredInputDefaultsAndProfiles) {
  Quiet q;
  const auto file = ParseSimulate({"--vehicle", kVehicle, "--speed", "300", "--input", "no_such.csv"}, q.ctx);
  EXPECT_EQ(file.input, SimulateInput::kFile);
  EXPECT_EQ(file.track, response::kDefaultMeasuredTrack);
  EXPECT_TRUE(file.recognise_profile);
  EXPECT_EQ(file.section_m, 200);
  const auto named = ParseSimulate(
      {"--vehicle", kVehicle, "--speed", "300", "--input", "x.csv", "--profile", "cn-inspection-gbk"}, q.ctx);
  EXPECT_FALSE(named.recognise_profile);
  EXPECT_EQ(named.reader_profile.name, "cn-inspection-gbk");
  const auto given = ParseSimulate(
      {"--vehicle", kVehicle, "--speed", "300", "--input", "x.csv", "--profile-file", "no_such_profile.toml"}, q.ctx);
  EXPECT_EQ(given.profile_file, std::optional<std::string>("no_such_profile.toml"));  // read with the input
  const auto run = ParseSimulate({"--vehicle", kVehicle, "--speed", "300", "--run", "4", "--db", "no_such.db",
                                  "--travel", "decreasing", "--section-m", "500"},
                                 q.ctx);
  EXPECT_EQ(run.input, SimulateInput::kRun);
  EXPECT_EQ(run.run_id, 4);
  EXPECT_EQ(run.db, "no_such.db");
  EXPECT_EQ(run.section_m, 500);
  EXPECT_EQ(run.input_options.travel, std::optional<TravelDirection>(TravelDirection::kDecreasing));
}

TEST(ParseSimulate, RefusesBadValuesBeforeOpeningAnything) {
  Quiet q;
  const std::vector<std::vector<std::string>> bad{
      {"--speed", "350"},                                            // no input
      {"--speed", "350", "--sine", "110:2:2"},                      // fewer than 3 waves
      {"--speed", "1350", "--sine", "110:2:10"},                    // speed
      {"--speed", "350", "--sine", "110:2:10", "--travel", "increasing"},
      {"--speed", "350", "--run", "1"},                             // --run without --db
      {"--speed", "350", "--input", "x.csv", "--direction", "lateral"},
      {"--speed", "350", "--input", "x.csv", "--profile", "foo.toml"},
      {"--speed", "350", "--sine", "110:2:10", "--record-every-ms", "0"},
      {"--speed", "350", "--input", "x.csv", "--section-m", "0"},
      {"--speed", "350", "--input", "x.csv", "--reader-profile", "y"},
  };
  for (auto args : bad) {
    args.insert(args.begin(), {"--vehicle", kVehicle});
    EXPECT_THROW(ParseSimulate(args, q.ctx), UsageError) << ::testing::PrintToString(args);
  }
}

TEST(ParseThresholds, DefaultsAndEveryFormat) {
  Quiet q;
  const auto o = ParseThresholds({"--vehicle", kVehicle, "--vehicle", "b.toml", "--speeds", "250,350"}, q.ctx);
  EXPECT_EQ(o.vehicle_files, (std::vector<std::string>{kVehicle, "b.toml"}));
  EXPECT_EQ(o.format, present::Format::kJson);
  EXPECT_EQ(o.protocol, "paper");
  EXPECT_EQ(o.thresholds.protocol, vtsdm::Protocol::kPaper);
  EXPECT_EQ(o.track, "flexible");
  EXPECT_EQ(o.thresholds.rounding, vtsdm::Rounding::kFloor);
  EXPECT_EQ(o.thresholds.search, vtsdm::Search::kContinuous);
  EXPECT_DOUBLE_EQ(o.thresholds.sweep_amplitude_m, 0.002);
  EXPECT_EQ(o.thresholds.amplitudes_m.size(), 6u);
  EXPECT_FALSE(o.db);
  for (const char* f : {"json", "csv", "markdown", "table"})
    EXPECT_STREQ(present::ToString(ParseThresholds({"--vehicle", kVehicle, "--speeds", "250", "--format", f}, q.ctx).format), f);
  EXPECT_THROW(ParseThresholds({"--vehicle", kVehicle, "--speeds", "250", "--protocol", "foo"}, q.ctx), UsageError);
  EXPECT_THROW(ParseThresholds({"--vehicle", kVehicle, "--speeds", "250", "--search", "foo"}, q.ctx), UsageError);
  EXPECT_THROW(ParseThresholds({"--vehicle", kVehicle, "--speeds", "250", "--format", "xml"}, q.ctx), UsageError);
}

}  // namespace
}  // namespace trackwave::cli
