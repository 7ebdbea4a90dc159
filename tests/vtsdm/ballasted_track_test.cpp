// SPDX-License-Identifier: GPL-3.0-or-later
// The ballasted track (Zhai and Sun's model): static deflection against the closed form, the
// receptance against the published trends, the moving window, the track file.
#include <gtest/gtest.h>

#include <cmath>

#include "sample_vehicle.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/io/file_bytes.hpp"
#include "trackwave/vtsdm/frequency_response.hpp"
#include "trackwave/vtsdm/simulation.hpp"
#include "trackwave/vtsdm/track.hpp"

namespace trackwave::vtsdm {
namespace {

TrackParameters WithoutShear() {
  auto t = TrackParameters::BallastedZhai();
  t.ballast_shear_stiffness_n_per_m = 0;
  t.ballast_shear_damping_ns_per_m = 0;
  return t;
}

TEST(BallastedTrack, StaticDeflectionMatchesBeamOnElasticFoundation) {
  // Without shear coupling each rail seat is the pad, the ballast and the subgrade in series
  // (the sleeper is rigid, and its seats are right under the rails, so a load on one rail does
  // not load the other seat): Winkler's beam with k = K_eq / a, K_eq = 1 / (1/K_p + 1/K_b +
  // 1/K_f). As for the slab track, the discrete supports bracket it and their mean is within 2 %.
  const auto t = WithoutShear();
  const double p = 70e3;
  const double keq = 1 / (1 / t.fastener_stiffness_n_per_m + 1 / t.ballast_stiffness_n_per_m + 1 / t.subgrade_stiffness_n_per_m);
  const double k = keq / t.fastener_spacing_m, ei = t.rail_youngs_modulus_pa * t.rail_vertical_inertia_m4;
  const double beta = std::pow(k / (4 * ei), 0.25), winkler = p * beta / (2 * k);
  const double over = StaticRailDeflection(t, p, 0.0), mid = StaticRailDeflection(t, p, t.fastener_spacing_m / 2);
  EXPECT_LT(over, winkler * 1.001);
  EXPECT_GT(mid, winkler);
  EXPECT_NEAR((over + mid) / 2 / winkler, 1.0, 0.02);
  // The shear springs spread the load over more sleepers: less deflection, by a few per cent
  // (measured 5 %), still near 0.8 mm under 70 kN as measured on such tracks.
  const auto zhai = TrackParameters::BallastedZhai();
  const double with_shear = StaticRailDeflection(zhai, p, 0.0);
  EXPECT_LT(with_shear, over);
  EXPECT_GT(with_shear, 0.85 * over);
  EXPECT_NEAR(with_shear, 0.81e-3, 0.05e-3);
}

TEST(BallastedTrack, ReceptanceFollowsThePublishedTrends) {
  // Knothe and Grassie (Vehicle System Dynamics 22, 1993) and Zhai et al. (2004): at low
  // frequency the receptance is the static compliance; the first resonance, the track mass
  // (rail, sleeper, ballast) on the ballast and subgrade, lies at some tens of hertz (estimate
  // sqrt(K_f / (a m_rail + m_sleeper / 2 + m_ballast)) / 2 pi = 53 Hz); above a few hundred
  // hertz the track is mass-controlled: the receptance falls and lags by more than 90 degrees.
  // A ballasted track is more compliant than the slab track at low frequency.
  const auto t = TrackParameters::BallastedZhai();
  const double compliance = StaticRailDeflection(t, 1.0, 0.0);
  EXPECT_NEAR(std::abs(RailReceptance(t, 0.5)) / compliance, 1.0, 0.005);
  std::vector<double> freqs;
  for (double f = 2; f <= 500; f += 2) freqs.push_back(f);
  const auto r = RailReceptance(t, freqs);
  double peak = 0, peak_hz = 0;
  for (std::size_t i = 0; i < freqs.size(); ++i)
    if (std::abs(r[i]) > peak) peak = std::abs(r[i]), peak_hz = freqs[i];
  EXPECT_GT(peak_hz, 30);
  EXPECT_LT(peak_hz, 80);
  EXPECT_GT(peak, 1.2 * compliance);
  const auto high = RailReceptance(t, 1000), mid = RailReceptance(t, 300);
  EXPECT_LT(std::abs(high), 0.3 * std::abs(mid));
  EXPECT_LT(std::arg(high), -units::kPi / 2);
  EXPECT_GT(compliance, StaticRailDeflection(TrackParameters{}, 1.0, 0.0));
}

TEST(BallastedTrack, LevelTrackStaysQuietAcrossWindowShifts) {
  SimulationOptions so;
  so.speed_ms = units::KmhToMs(300);
  so.flexible_track = true;
  so.track = TrackParameters::BallastedZhai();
  so.record_every_s = 1.0;
  const auto r = SimulateSine(AssembledVehicle(testing::Crh380()), SineExcitation{100.0, 0.0, 4, 0.0}, so);
  EXPECT_EQ(r.status, vtsdm::RunStatus::kOk) << r.message;
  EXPECT_GT(r.window_shifts, 50);
  EXPECT_LT(r.max_carbody_acc_ms2, 1e-3);
  // The static wheel load (68.7 kN) on this track: about 0.8 mm, as StaticRailDeflection says
  // for one wheel (the neighbouring wheel, 2.5 m away, adds a little).
  EXPECT_NEAR(r.max_rail_deflection_m, 0.8e-3, 0.1e-3);
}

TEST(BallastedTrack, TrackFile) {
  const auto t = params::ParseTrackToml(
      io::ReadFileBytes(std::string(TRACKWAVE_SOURCE_DIR) + "/sample_data/tracks/ballasted_zhai.toml"), "zhai.toml");
  const auto z = TrackParameters::BallastedZhai();
  EXPECT_EQ(t.type, TrackType::kBallasted);
  EXPECT_DOUBLE_EQ(t.ballast_mass_kg, z.ballast_mass_kg);
  EXPECT_DOUBLE_EQ(t.ballast_shear_stiffness_n_per_m, z.ballast_shear_stiffness_n_per_m);
  EXPECT_DOUBLE_EQ(t.subgrade_stiffness_n_per_m, z.subgrade_stiffness_n_per_m);
  EXPECT_DOUBLE_EQ(t.fastener_spacing_m, 0.6);
  EXPECT_EQ(t.fasteners_per_slab, 10);
  // A slab key in a ballasted file, and a misspelt type, are errors.
  EXPECT_THROW(params::ParseTrackToml("type = \"ballasted\"\n[slab]\nwidth_m = 2.5\n", "t.toml"), ConfigError);
  EXPECT_THROW(params::ParseTrackToml("type = \"balasted\"\n", "t.toml"), ConfigError);
  EXPECT_THROW(params::ParseTrackToml("type = \"ballasted\"\n[subgrade]\nstiffness_mn_per_m = 0\n", "t.toml"), ConfigError);
  EXPECT_NO_THROW(params::ParseTrackToml("type = \"ballasted\"\n[ballast]\nshear_stiffness_mn_per_m = 0\n", "t.toml"));
}

TEST(BallastedTrack, FrequencyResponseOnTheTrackAgreesWithTheTimeDomain) {
  // The coupled frequency response (Hertz spring in series with the rail receptance under each
  // wheel) against the time domain on the flexible track, as ratios to rigid rails at the
  // CRH380's sensitive wavelength (110 m, 350 km/h): the track adds about 1 % (time domain
  // +0.76 %, frequency response +1.06 %: the time domain's 10-wave window and the neglected
  // cross-receptances make the difference); agreement within half a percentage point.
  const auto v = testing::Crh380();
  const double speed = units::KmhToMs(350), lambda = 110;
  const double f = units::ExcitationFrequencyHz(speed, lambda);
  const double rigid = VerticalAccelerationPerAmplitude(AssembledVehicle(v), speed, lambda);
  const double slab = VerticalAccelerationPerAmplitude(AssembledVehicle(v), speed, lambda, {}, RailReceptance(TrackParameters{}, f));
  const double ballast =
      VerticalAccelerationPerAmplitude(AssembledVehicle(v), speed, lambda, {}, RailReceptance(TrackParameters::BallastedZhai(), f));
  SimulationOptions so;
  so.speed_ms = speed;
  so.record_every_s = 1.0;
  const double td_rigid = SimulateSine(AssembledVehicle(v), SineExcitation{lambda, 1e-3, 10, 0.0}, so).max_carbody_acc_ms2;
  so.flexible_track = true;
  const double td_slab = SimulateSine(AssembledVehicle(v), SineExcitation{lambda, 1e-3, 10, 0.0}, so).max_carbody_acc_ms2;
  EXPECT_GT(slab / rigid, 1.0);
  EXPECT_NEAR(slab / rigid, td_slab / td_rigid, 0.005);
  // The more compliant ballasted track adds a little more.
  EXPECT_GT(ballast, slab);
  EXPECT_LT(ballast / rigid, 1.03);
}

}  // namespace
}  // namespace trackwave::vtsdm
