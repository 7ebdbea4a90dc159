// SPDX-License-Identifier: GPL-3.0-or-later
// The simulate use case without the command line: the sensor positions, the short-sine check,
// the status across segments, the worst-of-segments selection, and a sine run end to end.
#include <gtest/gtest.h>

#include <cmath>

#include "trackwave/app/model_response.hpp"
#include "trackwave/app/model_thresholds.hpp"
#include "trackwave/app/simulate.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/vtsdm/frequency_response.hpp"

namespace trackwave::app {
namespace {

using vtsdm::RunStatus;

const vtsdm::VehicleParameters& Crh380() {
  static const params::LoadedVehicle v = BundledVehicle();
  return v.params;
}

TEST(AboveBogieSensors, SitAtHalfTheBogieSpacingForwardAndBack) {
  const auto sensors = AboveBogieSensors(Crh380());
  ASSERT_EQ(sensors.size(), 2u);
  EXPECT_EQ(sensors[0].name, "above_bogie_1");
  EXPECT_DOUBLE_EQ(sensors[0].x_m, 17.375 / 2);
  EXPECT_EQ(sensors[1].name, "above_bogie_2");
  EXPECT_DOUBLE_EQ(sensors[1].x_m, -17.375 / 2);
  EXPECT_EQ(sensors[0].y_m, 0);
  EXPECT_EQ(sensors[0].z_m, 0);
}

TEST(ShortSineWarning, OnlyWhenTheWavesBeforeTheWindowDoNotCoverTheVehicle) {
  const auto& v = Crh380();  // bogie spacing 17.375 m + wheelset spacing 2.5 m = 19.875 m
  vtsdm::SineExcitation sine{110, 0.002, 10, 0, vtsdm::Direction::kVertical};
  EXPECT_FALSE(ShortSineWarning(v, sine, 0.5, 0.5));
  sine.waves = 3;  // no wave before the window
  const auto w = ShortSineWarning(v, sine, 0.5188, 0.3719);
  ASSERT_TRUE(w);
  EXPECT_NE(w->find("the 0 waves before the a_max window cover 0 m"), std::string::npos) << *w;
  EXPECT_NE(w->find("19.9 m wheelbase"), std::string::npos) << *w;
  EXPECT_NE(w->find("(-28 %)"), std::string::npos) << *w;
  sine = {19.875, 0.002, 4, 0, vtsdm::Direction::kVertical};  // one wave of exactly the vehicle's length
  EXPECT_FALSE(ShortSineWarning(v, sine, 0.5, 0.5));
  sine.wavelength_m = 19.8;
  EXPECT_TRUE(ShortSineWarning(v, sine, 0.5, 0.5));
}

response::SegmentRun Segment(RunStatus status, double acc_z, double min_load_n, double lift_s = 0) {
  response::SegmentRun s;
  s.status = status;
  s.acc_z[0].value = acc_z;
  s.acc_y[0].value = acc_z / 2;
  s.unloading_ratio.value = acc_z / 10;
  s.q_over_p.value = std::nan("");  // no alignment
  s.min_wheel_load_n.value = min_load_n;
  s.rail_deflection_m.value = 1e-3 * acc_z;
  s.wheel_lift_s = lift_s;
  return s;
}

TEST(CombineSegmentStatus, LeavingTheModelWinsOverNotConverging) {
  std::vector<response::SegmentRun> s{Segment(RunStatus::kOk, 1, 50e3), Segment(RunStatus::kOk, 1, 50e3)};
  EXPECT_EQ(CombineSegmentStatus(s).status, RunStatus::kOk);
  EXPECT_EQ(CombineSegmentStatus(s).message, "");
  s.push_back(Segment(RunStatus::kNotConverged, 1, 50e3));
  EXPECT_EQ(CombineSegmentStatus(s).status, RunStatus::kNotConverged);
  EXPECT_EQ(CombineSegmentStatus(s).message, "1 of 3 segments did not converge");
  s.push_back(Segment(RunStatus::kOutsideModel, 1, 50e3));
  const auto c = CombineSegmentStatus(s);
  EXPECT_EQ(c.status, RunStatus::kOutsideModel);
  EXPECT_EQ(c.message,
            "1 of 4 segments left the model's range of validity (outside_model); 1 of 4 segments did not converge");
}

TEST(SelectWorstSegments, TakesEachMaximumOverTheUsableSegmentsOnly) {
  response::MeasuredSimulation m;
  m.segments = {Segment(RunStatus::kOk, 0.4, 60e3, 0.01), Segment(RunStatus::kNotConverged, 1e19, -1e19, 5),
                Segment(RunStatus::kOk, 0.7, 62e3, 0.02), Segment(RunStatus::kOk, 0.7, 55e3)};
  const auto w = SelectWorstSegments(m);
  EXPECT_TRUE(w.any_usable);
  EXPECT_DOUBLE_EQ(w.wheel_lift_s, 0.03);  // the diverged segment's 5 s are not counted
  EXPECT_EQ(w[Maximum::kAccZ], std::optional<std::size_t>(2));  // a tie: the first segment
  EXPECT_EQ(w[Maximum::kAccY], std::optional<std::size_t>(2));
  EXPECT_EQ(w[Maximum::kUnloadingRatio], std::optional<std::size_t>(2));
  EXPECT_EQ(w[Maximum::kRailDeflection], std::optional<std::size_t>(2));
  EXPECT_EQ(w[Maximum::kMinWheelLoad], std::optional<std::size_t>(3));  // the smallest load
  EXPECT_EQ(w[Maximum::kQOverP], std::optional<std::size_t>(0));       // all NaN: the first usable
  EXPECT_EQ(&PeakOf(m.segments[3], Maximum::kMinWheelLoad), &m.segments[3].min_wheel_load_n);
}

TEST(SelectWorstSegments, NoneWhenNoSegmentIsUsable) {
  response::MeasuredSimulation m;
  m.segments = {Segment(RunStatus::kOutsideModel, 1, 50e3, 1)};
  const auto w = SelectWorstSegments(m);
  EXPECT_FALSE(w.any_usable);
  EXPECT_EQ(w.wheel_lift_s, 0);
  for (const auto& s : w.segment) EXPECT_FALSE(s);
}

TEST(SimulateSineRun, RecordsTheSensorsAndComparesWithTheSteadyState) {
  SineRequest request;
  request.excitation = {110, units::MmToM(2), 3, 0, vtsdm::Direction::kVertical};
  request.options.speed_ms = units::KmhToMs(350);
  request.options.flexible_track = false;
  std::size_t samples = 0, with_sensors = 0;
  request.options.on_sample = [&](const vtsdm::SimulationSample& s) {
    ++samples;
    with_sensors += s.sensor_acc_z_ms2.size() == 2;
  };
  const SineRun run = SimulateSineRun(Crh380(), request);
  EXPECT_EQ(run.result.status, RunStatus::kOk);
  EXPECT_GT(samples, 100u);
  EXPECT_EQ(with_sensors, samples);
  EXPECT_DOUBLE_EQ(run.steady_acc_ms2, units::MmToM(2) * vtsdm::VerticalAccelerationPerAmplitude(vtsdm::AssembledVehicle(
                                                            Crh380()), units::KmhToMs(350), 110));
  ASSERT_EQ(run.warnings.size(), 1u);  // 3 waves: the short-sine check
  EXPECT_EQ(run.run_from_m, -request.options.lead_in_m);
  EXPECT_EQ(run.run_to_m, 330);
}

TEST(ComputeFrequencyResponse, EverySpeedThenEveryWavelength) {
  FrequencyResponseRequest request;
  request.speeds_ms = {units::KmhToMs(250), units::KmhToMs(350)};
  request.wavelengths_m = {80, 110, 140};
  const auto points = ComputeFrequencyResponse(Crh380(), request);
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(SpeedKmh(points[3].speed_ms), 350);
  EXPECT_EQ(points[4].wavelength_m, 110);
  EXPECT_DOUBLE_EQ(points[4].frequency_hz, units::KmhToMs(350) / 110);
  EXPECT_DOUBLE_EQ(points[4].acc_ms2_per_m, vtsdm::VerticalAccelerationPerAmplitude(vtsdm::AssembledVehicle(Crh380()), units::KmhToMs(350), 110));
  request.flexible_track = true;
  const auto flexible = ComputeFrequencyResponse(Crh380(), request);
  EXPECT_NE(flexible[4].acc_ms2_per_m, points[4].acc_ms2_per_m);  // the rails' receptance counts
  request.direction = vtsdm::Direction::kLateral;
  EXPECT_THROW(ComputeFrequencyResponse(Crh380(), request), ConfigError);
}

TEST(SpeedKmh, UndoesTheRoundTripsRoundOff) {
  EXPECT_EQ(SpeedKmh(units::KmhToMs(350)), 350);
  EXPECT_EQ(SpeedKmh(units::KmhToMs(287.5)), 287.5);
}

}  // namespace
}  // namespace trackwave::app
