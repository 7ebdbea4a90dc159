// SPDX-License-Identifier: GPL-3.0-or-later
// The flexible track: closed-form beam on elastic foundation, window boundaries, rigid limit.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "sample_vehicle.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/vtsdm/simulation.hpp"
#include "trackwave/vtsdm/track.hpp"

namespace trackwave::vtsdm {
namespace {

using testing::Crh380;
using testing::Crh380Text;


double SineAmax(bool flexible, const TrackParameters& track, double lambda = 110, int waves = 10) {
  SimulationOptions so;
  so.speed_ms = units::KmhToMs(350);
  so.flexible_track = flexible;
  so.track = track;
  so.record_every_s = 1.0;
  const auto r = SimulateSine(AssembledVehicle(Crh380()), SineExcitation{lambda, 2e-3, waves, 0.0}, so);
  EXPECT_EQ(r.status, vtsdm::RunStatus::kOk) << r.message;
  return r.max_carbody_acc_ms2;
}

TEST(Track, StaticDeflectionMatchesBeamOnElasticFoundation) {
  // With an (almost) rigid slab support, the rail on discrete fasteners approaches Winkler's
  // beam on an elastic foundation of modulus k = K_p / a: w0 = P beta / (2 k), beta =
  // (k / 4EI)^(1/4). For beta a = 0.87 the discreteness changes the deflection by a few per
  // cent: above a fastener it is smaller than Winkler's, at mid-span larger, and their mean is
  // within 2 % of it (Timoshenko's discrete-support correction, of order (beta a)^4 / 48).
  TrackParameters t;
  t.foundation_stiffness_n_per_m2 = 1e14;
  const double p = 68.67e3, k = t.fastener_stiffness_n_per_m / t.fastener_spacing_m;
  const double ei = t.rail_youngs_modulus_pa * t.rail_vertical_inertia_m4;
  const double beta = std::pow(k / (4 * ei), 0.25);
  const double winkler = p * beta / (2 * k);
  const double over = StaticRailDeflection(t, p, 0.0), mid = StaticRailDeflection(t, p, t.fastener_spacing_m / 2);
  EXPECT_LT(over, winkler);
  EXPECT_GT(mid, winkler);
  EXPECT_NEAR((over + mid) / 2 / winkler, 1.0, 0.02);
  // On the real slab and foundation the rail deflects more: the slab sinks too (0.1-0.3 mm).
  const TrackParameters real;
  EXPECT_GT(StaticRailDeflection(real, p, 0.0), over + 1e-5);
  EXPECT_LT(StaticRailDeflection(real, p, 0.0), 1.5e-3);
}

TEST(Track, LateralRailIsABeamOnElasticFoundation) {
  // Laterally the rail bends on the fasteners' lateral springs to the held slab: Winkler's
  // beam with k = K_lat / a and the lateral inertia, the discrete supports bracketing it as
  // vertically (beta a = 0.90 here).
  const TrackParameters t;
  const double p = 20e3, k = t.fastener_lateral_stiffness_n_per_m / t.fastener_spacing_m;
  const double beta = std::pow(k / (4 * t.rail_youngs_modulus_pa * t.rail_lateral_inertia_m4), 0.25);
  const double winkler = p * beta / (2 * k);
  const double over = StaticRailDeflection(t, p, 0.0, true), mid = StaticRailDeflection(t, p, t.fastener_spacing_m / 2, true);
  EXPECT_LT(over, winkler);
  EXPECT_GT(mid, winkler);
  EXPECT_NEAR((over + mid) / 2 / winkler, 1.0, 0.02);
}

TEST(Track, LateralFlexibilityChangesLongWaveResponseOnlySlightly) {
  // Alignment sine, 150 m at 350 km/h: the rails' lateral flexibility changes the carbody's
  // lateral acceleration by well under 1 % (the creep forces are small at long wavelengths).
  SimulationOptions so;
  so.speed_ms = units::KmhToMs(350);
  so.record_every_s = 1.0;
  SineExcitation s{150.0, 2e-3, 10, 0.0, Direction::kLateral};
  const double rigid = SimulateSine(AssembledVehicle(Crh380()), s, so).max_carbody_acc_ms2;
  so.flexible_track = true;
  const auto r = SimulateSine(AssembledVehicle(Crh380()), s, so);
  ASSERT_EQ(r.status, vtsdm::RunStatus::kOk) << r.message;
  EXPECT_NEAR(r.max_carbody_acc_ms2 / rigid, 1.0, 0.01);
}

TEST(Track, WindowBoundariesDoNotDisturb) {
  // 7 slabs (40 m, the default) against 12 slabs (68 m): the same carbody response to 1e-4.
  TrackParameters longer;
  longer.window_slabs = 12;
  const double a7 = SineAmax(true, TrackParameters{}), a12 = SineAmax(true, longer);
  EXPECT_NEAR(a7 / a12, 1.0, 1e-4);
}

TEST(Track, FlexibleTrackChangesLongWaveResponseOnlySlightly) {
  // The paper's point that the track matters little for long wavelengths: within 2 % here
  // (measured +0.8 % at 110 m, 350 km/h).
  const double rigid = SineAmax(false, TrackParameters{}), flexible = SineAmax(true, TrackParameters{});
  EXPECT_NEAR(flexible / rigid, 1.0, 0.02);
  // A track stiffened a thousandfold tends to the rigid result.
  TrackParameters stiff;
  stiff.fastener_stiffness_n_per_m *= 1000;
  stiff.foundation_stiffness_n_per_m2 *= 1000;
  EXPECT_NEAR(SineAmax(true, stiff) / rigid, 1.0, 1e-3);
}

TEST(Track, LevelTrackStaysQuietAcrossWindowShifts) {
  // No irregularity: the moving window must not kick the vehicle when it advances (>100
  // shifts). What remains is physical: the start from the static deflection shape (up to 5 %
  // wheel-load change in the first 0.3 s at 350 km/h) and the fastener passing at 154 Hz
  // (about 2 %, measured); the carbody does not feel either.
  SimulationOptions so;
  so.speed_ms = units::KmhToMs(350);
  so.flexible_track = true;
  so.record_every_s = 1e-3;
  const auto r = SimulateSine(AssembledVehicle(Crh380()), SineExcitation{200.0, 0.0, 4, 0.0}, so);
  EXPECT_EQ(r.status, vtsdm::RunStatus::kOk);
  EXPECT_GT(r.window_shifts, 100);
  EXPECT_LT(r.max_carbody_acc_ms2, 1e-3);
  double late = 0;
  for (const auto& s : r.history)
    if (s.time_s > 0.3) late = std::max(late, s.max_unloading_ratio);
  EXPECT_LT(late, 0.03);
  EXPECT_LT(r.max_unloading_ratio, 0.07);
}

// A threshold table factorises the track once and shares it: a run on the prepared track is
// the same run, bit for bit, and a prepared track of other parameters is refused.
TEST(Track, PreparedTrackGivesTheSameRunAndRefusesAnotherTrack) {
  SimulationOptions o;
  o.flexible_track = true;
  o.record_every_s = 1.0;
  const SineExcitation sine{110, 2e-3, 4, 0.0};
  const auto own = SimulateSine(AssembledVehicle(Crh380()), sine, o);
  o.prepared_track = PrepareTrack(o.track, o.newmark);
  const auto shared = SimulateSine(AssembledVehicle(Crh380()), sine, o);
  ASSERT_EQ(own.status, vtsdm::RunStatus::kOk);
  EXPECT_EQ(shared.max_carbody_acc_ms2, own.max_carbody_acc_ms2);
  EXPECT_EQ(shared.min_wheel_load_n, own.min_wheel_load_n);
  EXPECT_EQ(shared.max_rail_deflection_m, own.max_rail_deflection_m);
  o.track.fastener_stiffness_n_per_m *= 2;
  EXPECT_THROW(SimulateSine(AssembledVehicle(Crh380()), sine, o), ConfigError);
  o.track = TrackParameters{};
  o.newmark.dt_s = 0.5e-3;
  EXPECT_THROW(SimulateSine(AssembledVehicle(Crh380()), sine, o), ConfigError);
}

TEST(Track, FileAndValidation) {
  std::ifstream f(std::string(TRACKWAVE_SOURCE_DIR) + "/sample_data/tracks/crts3.toml");
  std::stringstream ss;
  ss << f.rdbuf();
  const auto t = params::ParseTrackToml(ss.str(), "crts3.toml");
  EXPECT_DOUBLE_EQ(t.fastener_stiffness_n_per_m, 60e6);
  EXPECT_NEAR(t.rail_vertical_inertia_m4, 3217e-8, 1e-15);
  EXPECT_THROW(params::ParseTrackToml("[mesh]\nrail_elements_per_span = 3\n", "bad.toml"), ConfigError);
  EXPECT_THROW(params::ParseTrackToml("[fastener]\nstiffness_mn_per_m = -1\n", "bad.toml"), ConfigError);
}

}  // namespace
}  // namespace trackwave::vtsdm
