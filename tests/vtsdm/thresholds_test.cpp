// SPDX-License-Identifier: GPL-3.0-or-later
// Threshold tables: monotone amplitudes, the refined sensitive wavelength, the pruned sweep,
// runs that did not converge, the regression warning.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sample_vehicle.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/vtsdm/frequency_response.hpp"
#include "trackwave/vtsdm/simulation.hpp"
#include "trackwave/vtsdm/thresholds.hpp"

namespace trackwave::vtsdm {
namespace {

using testing::Crh380;
using testing::Crh380Text;

ThresholdOptions Steady(std::vector<double> speeds_kmh) {
  ThresholdOptions o;
  o.protocol = Protocol::kSteady;
  for (double v : speeds_kmh) o.speeds_ms.push_back(units::KmhToMs(v));
  for (double l = 40; l <= 200; l += 10) o.wavelengths_m.push_back(l);
  o.amplitudes_m = {1e-3, 2e-3, 3e-3};
  return o;
}

TEST(Thresholds, MonotoneAmplitudeNeverIncreasesWithSpeed) {
  // The zigzag (4, 5, 3, 4, 3 mm), given out of speed order.
  std::vector<ThresholdRowResult> rows(5);
  const double speeds[] = {250, 200, 230, 210, 260}, amps[] = {4, 4, 3, 5, 3};
  for (int i = 0; i < 5; ++i) {
    rows[i].speed_ms = units::KmhToMs(speeds[i]);
    rows[i].management_amplitude_rounded_m = amps[i] * 1e-3;
  }
  MonotoneAmplitudes(rows);
  // In speed order 200, 210, 230, 250, 260: 4, 5, 3, 4, 3 -> 4, 4, 3, 3, 3.
  const double expected[] = {3, 4, 3, 4, 3};
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(rows[i].management_amplitude_monotone_m, expected[i] * 1e-3) << speeds[i];
}

TEST(Thresholds, RefinedSensitiveWavelengthIsTheSteadyPeak) {
  // Steady protocol: the refined wavelength is the peak of the frequency response, found here
  // by a 0.05 m scan; 0.1 m: the output's rounding (0.05) and the scan's step.
  auto o = Steady({250, 350});
  const auto vehicle = Crh380();
  const auto t = ComputeThresholds(vehicle, o);
  for (const auto& row : t.rows) {
    double best = 0, best_l = 0;
    for (double l = row.sensitive_wavelength_m - 10; l <= row.sensitive_wavelength_m + 10; l += 0.05) {
      const double a = VerticalAccelerationPerAmplitude(AssembledVehicle(vehicle), row.speed_ms, l);
      if (a > best) best = a, best_l = l;
    }
    EXPECT_NEAR(row.sensitive_wavelength_continuous_m, best_l, 0.1) << units::MsToKmh(row.speed_ms);
    EXPECT_LT(std::abs(row.sensitive_wavelength_continuous_m - row.sensitive_wavelength_grid_m), 5.0 + 1e-9);
  }
}

TEST(Thresholds, RefinedSensitiveWavelengthIsTheProtocolsPeak) {
  // Paper protocol on rigid rails (fast): the refined wavelength is the vertex of the 10-wave
  // a_max found by a 0.25 m scan around it. 0.1 m: the output's rounding (0.05) and the
  // parabola through the scan's three best points (0.05 at most on this peak, 6 m wide at half
  // height). And it is not the grid point: the refinement did something. At 210 km/h the
  // earlier search (successive parabolic interpolation from the grid points) gave 64.0 m here.
  ThresholdOptions o;
  o.speeds_ms = {units::KmhToMs(210)};
  for (double l = 40; l <= 200; l += 10) o.wavelengths_m.push_back(l);
  o.amplitudes_m = {1e-3, 2e-3};
  const auto vehicle = Crh380();
  const auto t = ComputeThresholds(vehicle, o);
  const double refined = t.rows[0].sensitive_wavelength_continuous_m;
  EXPECT_GT(std::abs(refined - t.rows[0].sensitive_wavelength_grid_m), 0.2);
  SimulationOptions so;
  so.speed_ms = o.speeds_ms[0];
  so.record_every_s = 1.0;
  so.on_sample = [](const SimulationSample&) {};
  std::vector<std::pair<double, double>> scan;
  for (double l = refined - 2; l <= refined + 2 + 1e-9; l += 0.25)
    scan.emplace_back(l, SimulateSine(AssembledVehicle(vehicle), SineExcitation{l, o.sweep_amplitude_m, o.waves}, so).max_carbody_acc_ms2);
  std::size_t k = 1;
  for (std::size_t i = 1; i + 1 < scan.size(); ++i)
    if (scan[i].second > scan[k].second) k = i;
  const auto [x0, y0] = scan[k - 1];
  const auto [x1, y1] = scan[k];
  const auto [x2, y2] = scan[k + 1];
  const double vertex = x1 - 0.5 * ((x1 - x0) * (x1 - x0) * (y1 - y2) - (x1 - x2) * (x1 - x2) * (y1 - y0)) /
                                 ((x1 - x0) * (y1 - y2) - (x1 - x2) * (y1 - y0));
  EXPECT_NEAR(refined, vertex, 0.1);
}

TEST(Thresholds, PrunedSweepGivesTheFullSweepsRow) {
  // Paper protocol on rigid rails (fast), 20 m grid: the pruned sweep simulates fewer points and
  // gives the same row as simulating every point.
  ThresholdOptions o;
  o.speeds_ms = {units::KmhToMs(300)};
  for (double l = 40; l <= 200; l += 20) o.wavelengths_m.push_back(l);
  o.amplitudes_m = {1e-3, 2e-3};
  o.refine_evaluations = 0;
  const auto pruned = ComputeThresholds(Crh380(), o);
  o.prune_fraction = 0;
  const auto full = ComputeThresholds(Crh380(), o);
  std::size_t simulated = 0;
  for (const auto& p : pruned.sweep) simulated += p.simulated;
  EXPECT_LT(simulated, full.sweep.size());
  EXPECT_EQ(pruned.rows[0].sensitive_wavelength_m, full.rows[0].sensitive_wavelength_m);
  EXPECT_DOUBLE_EQ(pruned.rows[0].linear_factor_per_s2, full.rows[0].linear_factor_per_s2);
  // A pruned point is one whose steady response is below a fifth of the peak or, times the
  // transient bound, below the largest a_max simulated; the full sweep confirms that the bound
  // holds there and that the point is far below the largest a_max.
  for (std::size_t i = 0; i < pruned.sweep.size(); ++i)
    if (!pruned.sweep[i].simulated) {
      EXPECT_TRUE(std::isnan(pruned.sweep[i].a_max_ms2));
      EXPECT_LT(full.sweep[i].a_max_ms2, 0.5 * full.rows[0].a_max_ms2);
      EXPECT_LE(full.sweep[i].a_max_ms2, o.transient_bound * full.sweep[i].steady_a_max_ms2);
    }
}

TEST(Thresholds, AmplitudeSweepShortcutGivesTheFullSweepsAmplitude) {
  // Paper protocol on rigid rails: the smallest and largest amplitudes (and the reused sweep
  // amplitude) give k within the tolerance of the fit over every amplitude, and the same
  // rounded management amplitude, with 3 runs fewer.
  ThresholdOptions o;
  o.speeds_ms = {units::KmhToMs(300)};
  for (double l = 60; l <= 120; l += 10) o.wavelengths_m.push_back(l);
  o.amplitudes_m = {1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3};
  o.refine_evaluations = 0;
  const auto vehicle = Crh380();
  const auto shortcut = ComputeThresholds(vehicle, o);
  o.amplitude_tolerance = 0;
  const auto full = ComputeThresholds(vehicle, o);
  const auto& a = shortcut.rows[0];
  const auto& b = full.rows[0];
  std::size_t simulated = 0;
  for (auto [amp, acc] : a.amplitude_sweep) simulated += !std::isnan(acc);
  EXPECT_EQ(simulated, 3u);  // 1, 2 (reused) and 6 mm
  for (auto [amp, acc] : b.amplitude_sweep) EXPECT_FALSE(std::isnan(acc)) << amp;
  // Guaranteed: within the tolerance (1e-3) when a_max / amplitude is monotone in the amplitude;
  // measured: 7e-8.
  EXPECT_NEAR(a.linear_factor_per_s2, b.linear_factor_per_s2, ThresholdOptions{}.amplitude_tolerance * b.linear_factor_per_s2);
  EXPECT_EQ(a.management_amplitude_rounded_m, b.management_amplitude_rounded_m);
  EXPECT_GT(a.linearity_r2, 0.9999);

  // An allowable acceleration that puts [a] / k on a rounding step: the two end ratios could
  // round differently, so every amplitude is simulated and the table is the full sweep's.
  ThresholdOptions edge = o;
  edge.amplitude_tolerance = 1e-3;
  edge.allowable_acc_ms2 = b.linear_factor_per_s2 * 3e-3;
  const auto on_step = ComputeThresholds(vehicle, edge);
  for (auto [amp, acc] : on_step.rows[0].amplitude_sweep) EXPECT_FALSE(std::isnan(acc)) << amp;
  EXPECT_DOUBLE_EQ(on_step.rows[0].linear_factor_per_s2, b.linear_factor_per_s2);
}

TEST(Thresholds, TableDoesNotDependOnTheThreads) {
  // Every decision (which points and amplitudes to simulate) is taken per speed once a batch of
  // its runs is complete, so one thread and three give the same runs and the same table.
  ThresholdOptions o;
  o.speeds_ms = {units::KmhToMs(250), units::KmhToMs(350)};
  for (double l = 40; l <= 200; l += 10) o.wavelengths_m.push_back(l);
  o.amplitudes_m = {1e-3, 2e-3, 4e-3};
  const auto vehicle = Crh380();
  o.threads = 1;
  const auto one = ComputeThresholds(vehicle, o);
  o.threads = 3;
  const auto three = ComputeThresholds(vehicle, o);
  ASSERT_EQ(one.sweep.size(), three.sweep.size());
  for (std::size_t i = 0; i < one.sweep.size(); ++i) {
    EXPECT_EQ(one.sweep[i].simulated, three.sweep[i].simulated) << i;
    if (one.sweep[i].simulated) {
      EXPECT_EQ(one.sweep[i].a_max_ms2, three.sweep[i].a_max_ms2) << i;
    }
  }
  for (std::size_t s = 0; s < 2; ++s) {
    EXPECT_EQ(one.rows[s].sensitive_wavelength_continuous_m, three.rows[s].sensitive_wavelength_continuous_m);
    EXPECT_EQ(one.rows[s].linear_factor_per_s2, three.rows[s].linear_factor_per_s2);
  }
  EXPECT_EQ(one.warnings, three.warnings);
}

TEST(Thresholds, RegressionOutsideItsRangeIsFlagged) {
  // The Manchester benchmark car's sensitive wavelengths do not follow a_max = c lambda_s over
  // 160-350 km/h (R^2 0.51): the table says that equations 6-7 do not describe this range.
  auto o = Steady({160, 250, 350});
  o.search = Search::kGrid;  // the paper's equations are of its grid rows
  o.wavelengths_m.insert(o.wavelengths_m.begin(), {20, 30});
  const auto crh = ComputeThresholds(Crh380(), o);
  bool flagged = false;
  for (const auto& w : crh.warnings) flagged |= w.find("equations 6-7 do not describe this range") != std::string::npos;
  EXPECT_EQ(flagged, crh.regression.a_max_r2 < 0.9 || crh.regression.k_r2 < 0.9);
  // A range where equation 6 fails: the CRH380 at 160-350 km/h on this grid.
  EXPECT_LT(crh.regression.a_max_r2, 0.9);
  EXPECT_TRUE(flagged);
}

TEST(Thresholds, RunsThatLeaveTheModelAreNotUsed) {
  // Yaw dampers worn to 20 kN s/m (from 250): at 350 km/h the vehicle is barely unstable and an
  // alignment sine builds the wheelsets' lateral motion up over the run. A run in which a
  // wheelset moves beyond the flange clearance relative to the track is outside the model (it
  // has no flange contact; docs/model.md, "Range of validity") and must not make a row. The
  // margins are wide, so no floating-point detail (the sanitizer build's, say) moves a run
  // across: with 4 waves the 60 m and 80 m runs stay below 5 mm, the 160 m run reaches
  // 13.8 mm (clearance 9 mm).
  auto vehicle = Crh380();
  vehicle.yaw_damper_ns_per_m = 20e3;
  ThresholdOptions o;
  o.direction = Direction::kLateral;
  o.simulation.flexible_track = false;
  o.speeds_ms = {units::KmhToMs(350)};
  o.wavelengths_m = {60, 80, 160};
  o.amplitudes_m = {1e-3, 2e-3};
  o.refine_evaluations = 0;
  o.prune_fraction = 0;
  o.waves = 4;
  const auto t = ComputeThresholds(vehicle, o);
  ASSERT_EQ(t.sweep.size(), 3u);
  // Each run is used exactly when, simulated on its own, its wheelsets stayed within the clearance.
  std::size_t unused = 0;
  for (const auto& p : t.sweep) {
    SimulationOptions so = o.simulation;
    so.speed_ms = p.speed_ms;
    so.record_every_s = 1.0;
    const auto r = SimulateSine(AssembledVehicle(vehicle), SineExcitation{p.wavelength_m, o.sweep_amplitude_m, o.waves, 0.0, o.direction}, so);
    const bool inside = r.max_wheelset_lateral_m < 0.6 * vehicle.flange_clearance_m;
    const bool outside = r.max_wheelset_lateral_m > 1.2 * vehicle.flange_clearance_m;
    ASSERT_TRUE(inside || outside) << p.wavelength_m << " m: " << r.max_wheelset_lateral_m
                                   << " m, too close to the clearance for this test";
    EXPECT_EQ(p.used(), inside) << p.wavelength_m << " m";
    EXPECT_EQ(r.status, inside ? vtsdm::RunStatus::kOk : vtsdm::RunStatus::kOutsideModel) << p.wavelength_m << " m: " << r.message;
    EXPECT_EQ(p.status, r.status) << p.wavelength_m << " m";  // the sweep point says why it is not used
    if (!p.used()) {
      EXPECT_TRUE(std::isnan(p.a_max_ms2));
    }
    unused += !p.used();
  }
  EXPECT_EQ(unused, 1u) << "the 160 m run leaves the flange clearance, the 60 m and 80 m runs do not";
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_NE(t.rows[0].sensitive_wavelength_m, 160.0);
  // The table says which run was left out and why.
  bool said = false;
  for (const auto& w : t.warnings)
    said |= w.find("160 m") != std::string::npos && w.find("beyond the flange clearance of 9.0 mm") != std::string::npos &&
            w.find("this run is not used") != std::string::npos;
  EXPECT_TRUE(said) << ::testing::PrintToString(t.warnings);
  // Next to the sensitive wavelength, the warning says the run left the model (it said "did
  // not converge").
  // (80 m is the sensitive wavelength here, so 160 m is its neighbour.)
  ASSERT_EQ(t.rows[0].sensitive_wavelength_m, 80.0);
  bool next = false;
  for (const auto& w : t.warnings) {
    EXPECT_EQ(w.find("did not converge"), std::string::npos) << w;
    next |= w.find("the run at 160 m, next to the sensitive wavelength, left the model's range of validity "
                   "(outside_model) and is not used") != std::string::npos;
  }
  EXPECT_TRUE(next) << ::testing::PrintToString(t.warnings);
  // With 10 waves every run builds up beyond the clearance: no row can be made, and the error
  // says why (before, the runs' absurd accelerations could be taken as a_max).
  o.waves = 10;
  try {
    ComputeThresholds(vehicle, o);
    ADD_FAILURE() << "a table from runs outside the model";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("350 km/h: no run of the wavelength sweep can be used: 3 left the model's "
                                         "range of validity (outside_model) (the warnings name each run)"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).find("converge"), std::string::npos) << e.what();
  }
}

TEST(Thresholds, RunsThatDoNotConvergeAreToldApartFromRunsOutsideTheModel) {
  // One Newton iteration per step cannot meet the 1e-9 tolerance on the nonlinear Hertz
  // contact: every run ends not_converged, inside the flange clearance (vertical input). The
  // sweep points and the error must say "did not converge", not "outside the model".
  ThresholdOptions o;
  o.direction = Direction::kVertical;
  o.simulation.flexible_track = false;
  o.simulation.newmark.max_iterations = 1;
  o.speeds_ms = {units::KmhToMs(300)};
  o.wavelengths_m = {80, 100, 120};
  o.amplitudes_m = {1e-3, 2e-3};
  o.refine_evaluations = 0;
  o.prune_fraction = 0;
  o.waves = 4;
  try {
    ComputeThresholds(Crh380(), o);
    ADD_FAILURE() << "a table from runs that did not converge";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("300 km/h: no run of the wavelength sweep can be used: 3 did not converge"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).find("outside_model"), std::string::npos) << e.what();
  }
}

TEST(Thresholds, AHuntingVehicleLeavesTheModelWhateverNewtonDoes) {
  // Without primary longitudinal stiffness the wheelsets have no yaw stiffness and hunt at
  // once. Before the flange-clearance check, a 4-wave run at 80 m ended "ok" with a wheelset
  // 1e11 mm off the track and a carbody acceleration of 3e9 m/s^2 (Newton converged on an
  // absurd state), while other builds called the same run "not converged". Now every run is
  // outside the model within half a second, in any build.
  auto text = Crh380Text();
  text.replace(text.find("longitudinal_stiffness_mn_per_m = 9.0"), 37, "longitudinal_stiffness_mn_per_m = 0.0");
  const auto vehicle = params::ParseVehicleToml(text, "hunting.toml");
  SimulationOptions so;
  so.speed_ms = units::KmhToMs(350);
  so.record_every_s = 1.0;
  for (double wavelength : {80.0, 160.0}) {
    const auto r = SimulateSine(AssembledVehicle(vehicle), SineExcitation{wavelength, 2e-3, 4, 0.0, Direction::kLateral}, so);
    EXPECT_EQ(r.status, vtsdm::RunStatus::kOutsideModel) << wavelength << " m: " << r.message;
    EXPECT_NE(r.message.find("beyond the flange clearance of 9.0 mm"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("the model has no flange contact"), std::string::npos) << r.message;
    EXPECT_FALSE(r.max_wheelset_lateral_m <= vehicle.flange_clearance_m);
  }
}

TEST(Thresholds, TheDefaultTableIsConservativeByTheModelsOwnTimeDomainRun) {
  // At 350 km/h the carbody bounce peaks at 105.4 m, between the 10 m grid's points: the
  // management amplitude is computed there (below 3.0 mm: [a]/k = 2.87 mm), not at 110 m (3.56).
  // A 10-wave sine of the row's amplitude at the row's wavelength, run in the time domain as
  // the protocol runs it, stays at or below [a]: the rounded amplitude is below [a]/k, and
  // a_max is linear in the amplitude to 1e-4 (docs/commands.md), so no tolerance is needed.
  ThresholdOptions o;
  o.speeds_ms = {units::KmhToMs(350)};
  for (double l = 40; l <= 200; l += 10) o.wavelengths_m.push_back(l);
  o.amplitudes_m = {1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3};
  const auto vehicle = Crh380();
  const auto t = ComputeThresholds(vehicle, o);
  ASSERT_EQ(t.rows.size(), 1u);
  const auto& row = t.rows[0];
  EXPECT_EQ(row.sensitive_wavelength_m, row.sensitive_wavelength_continuous_m);
  EXPECT_EQ(row.sensitive_wavelength_grid_m, 110.0);
  EXPECT_NEAR(row.sensitive_wavelength_m, 105.5, 0.5);
  EXPECT_LT(row.management_amplitude_m, 3.0e-3);
  EXPECT_LT(row.management_amplitude_rounded_m, 3.0e-3);
  SimulationOptions so;
  so.speed_ms = o.speeds_ms[0];
  so.record_every_s = 1.0;
  so.on_sample = [](const SimulationSample&) {};
  const auto run = SimulateSine(AssembledVehicle(vehicle), SineExcitation{row.sensitive_wavelength_m, row.management_amplitude_rounded_m, o.waves}, so);
  ASSERT_EQ(run.status, RunStatus::kOk) << run.message;
  EXPECT_LE(run.max_carbody_acc_ms2, o.allowable_acc_ms2);
  // The grid's amplitude is more than 5 % larger: both are given, and one line says why.
  EXPECT_NEAR(row.management_amplitude_grid_m, 3.56e-3, 0.05e-3);
  EXPECT_EQ(row.management_amplitude_continuous_m, row.management_amplitude_m);
  EXPECT_NE(row.search_difference.find("350 km/h: the response peaks at 105."), std::string::npos) << row.search_difference;
  EXPECT_NE(std::find(t.warnings.begin(), t.warnings.end(), row.search_difference), t.warnings.end());
  // The grid's 3.56 mm there would let the same run exceed [a]: what the continuous search is for.
  const auto grid_run =
      SimulateSine(AssembledVehicle(vehicle), SineExcitation{row.sensitive_wavelength_m, row.management_amplitude_grid_m, o.waves}, so);
  EXPECT_GT(grid_run.max_carbody_acc_ms2, 1.1 * o.allowable_acc_ms2);
}

TEST(Thresholds, TheGridSearchKeepsThePapersRowAndReportsThePeak) {
  // Steady protocol (fast): --search grid gives the grid point's row, and the continuous value
  // beside it; the continuous search gives the peak's row and the grid's beside it.
  auto o = Steady({350});
  o.search = Search::kGrid;
  const auto grid = ComputeThresholds(Crh380(), o);
  o.search = Search::kContinuous;
  const auto peak = ComputeThresholds(Crh380(), o);
  EXPECT_EQ(grid.rows[0].sensitive_wavelength_m, 110.0);
  EXPECT_EQ(peak.rows[0].sensitive_wavelength_m, peak.rows[0].sensitive_wavelength_continuous_m);
  // Steady response: linear exactly, so each search's value computed from one run equals the
  // other search's fit: at the grid point to rounding (1e-9 mm); at the peak within 1e-3 of it,
  // as the grid search takes the parabola's vertex value and the continuous one the response at
  // the vertex rounded to 0.1 m (flat there to second order: (0.05 m / 6 m)^2 ~ 1e-4).
  EXPECT_NEAR(grid.rows[0].management_amplitude_continuous_m, peak.rows[0].management_amplitude_m,
              1e-3 * peak.rows[0].management_amplitude_m);
  EXPECT_NEAR(peak.rows[0].management_amplitude_grid_m, grid.rows[0].management_amplitude_m, 1e-9);
  EXPECT_LT(peak.rows[0].management_amplitude_m, 0.8 * grid.rows[0].management_amplitude_m);  // 2.6 against 3.9 mm
  EXPECT_NE(grid.rows[0].search_difference.find("the table uses the grid point, as the paper"), std::string::npos);
}

}  // namespace
}  // namespace trackwave::vtsdm
