// SPDX-License-Identifier: GPL-3.0-or-later
// The thresholds use case without the command line: tables of several vehicles and their
// envelope, the conversion to stored tables, and storing them once, all or nothing.
#include <gtest/gtest.h>

#include "test_support.hpp"
#include "trackwave/app/model_thresholds.hpp"
#include "trackwave/app/thresholds.hpp"
#include "trackwave/core/units.hpp"

namespace trackwave::app {
namespace {

// The steady protocol (milliseconds per speed) at two speeds.
vtsdm::ThresholdOptions SteadyOptions() {
  vtsdm::ThresholdOptions o;
  o.protocol = vtsdm::Protocol::kSteady;
  o.speeds_ms = {units::KmhToMs(250), units::KmhToMs(350)};
  for (double l = 40; l <= 200; l += 10) o.wavelengths_m.push_back(l);
  for (double a = 1; a <= 6; a += 1) o.amplitudes_m.push_back(units::MmToM(a));
  return o;
}

std::vector<params::LoadedVehicle> TwoVehicles() {
  return {BundledVehicle(),
          params::LoadVehicleFile(std::string(TRACKWAVE_SOURCE_DIR) + "/sample_data/vehicles/manchester_benchmark.toml")};
}

TEST(TableRow, TakesTheRoundedOrTheMonotoneAmplitude) {
  vtsdm::ThresholdRowResult r;
  r.speed_ms = 97;
  r.sensitive_wavelength_m = 105.6;
  r.management_amplitude_rounded_m = 0.003;
  r.management_amplitude_monotone_m = 0.002;
  const auto plain = TableRow(r, false), monotone = TableRow(r, true);
  EXPECT_EQ(plain.speed_ms, 97);
  EXPECT_EQ(plain.sensitive_wavelength_m, 105.6);
  EXPECT_EQ(plain.management_amplitude_m, 0.003);
  EXPECT_EQ(monotone.management_amplitude_m, 0.002);
  EXPECT_EQ(TableDirection(vtsdm::Direction::kLateral), scoring::ThresholdDirection::kLateral);
  EXPECT_EQ(TableDirection(vtsdm::Direction::kVertical), scoring::ThresholdDirection::kVertical);
}

TEST(ComputeThresholdTables, OneResultPerVehicleAndTheirEnvelope) {
  const auto vehicles = TwoVehicles();
  std::vector<std::string> seen;
  ThresholdObserver observer;
  observer.begin = [&](std::size_t i) { seen.push_back("begin " + std::to_string(i)); };
  observer.end = [&](std::size_t i) { seen.push_back("end " + std::to_string(i)); };
  const auto tables = ComputeThresholdTables(vehicles, SteadyOptions(), observer);
  ASSERT_EQ(tables.results.size(), 2u);
  EXPECT_EQ(tables.results[1].vehicle, vehicles[1].params.name);
  EXPECT_EQ(seen, (std::vector<std::string>{"begin 0", "end 0", "begin 1", "end 1"}));
  ASSERT_EQ(tables.envelope.size(), 2u);
  for (std::size_t s = 0; s < 2; ++s) {  // the envelope: the smallest amplitude of the two
    EXPECT_EQ(tables.envelope[s].management_amplitude_rounded_m,
              std::min(tables.results[0].rows[s].management_amplitude_rounded_m,
                       tables.results[1].rows[s].management_amplitude_rounded_m));
  }
  const auto one = ComputeThresholdTables({vehicles[0]}, SteadyOptions());
  EXPECT_TRUE(one.envelope.empty());
  EXPECT_EQ(ThresholdResultJson(one.results[0], false)["rows"][1]["speed_kmh"], 350.0);
  EXPECT_FALSE(ThresholdRowJson(one.results[0].rows[0], false).contains("management_amplitude_monotone_mm"));
  EXPECT_TRUE(ThresholdRowJson(one.results[0].rows[0], true).contains("management_amplitude_monotone_mm"));
}

TEST(StoreThresholdTables, StoresEachVehicleAndTheEnvelopeOnce) {
  const auto dir = testing::FreshTestDir("thresholds_use_case");
  const auto vehicles = TwoVehicles();
  const auto tables = ComputeThresholdTables(vehicles, SteadyOptions());
  ThresholdStoreRequest request;
  request.protocol = "steady";
  request.search = "continuous";
  request.track_label = "rigid (steady protocol)";
  request.monotone = true;
  request.grids = {{"speeds_kmh", "250,350"}};
  request.track_json = {{"type", "rigid"}};
  request.vehicle_json = {{{"name", "a"}}, {{"name", "b"}}};
  store::Database db((dir / "t.db").string());
  const auto stored = StoreThresholdTables(db, vehicles, tables, request);
  ASSERT_EQ(stored.size(), 3u);
  EXPECT_EQ(stored[0].name, vehicles[0].params.name + " steady");
  EXPECT_EQ(stored[2].name, "envelope steady");
  const auto loaded = db.LoadThresholdTable(std::to_string(stored[1].id));
  ASSERT_TRUE(loaded);
  const auto& table = loaded->second;
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.rows[1].management_amplitude_m, TableRow(tables.results[1].rows[1], true).management_amplitude_m);
  EXPECT_NE(table.source.find("steady protocol, continuous search, rigid (steady protocol) track"), std::string::npos);
  const auto again = StoreThresholdTables(db, vehicles, tables, request);  // the same content: the same tables
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(again[i].id, stored[i].id);
}

}  // namespace
}  // namespace trackwave::app
