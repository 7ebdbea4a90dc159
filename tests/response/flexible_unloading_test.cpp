// SPDX-License-Identifier: GPL-3.0-or-later
// Wheel unloading on the flexible (CRTS III) track: the wheelset bouncing on the track's
// stiffness (the P2 resonance, about 45 Hz) against an independent frequency-domain model of one
// wheel on the track's own receptance, and the time engine's result independent of the time step
// and of the rail element length (docs/model.md, "Wheel unloading on the flexible track").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>

#include "generated_track.hpp"
#include "sample_vehicle.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/dsp/spectra.hpp"
#include "trackwave/vtsdm/contact.hpp"
#include "trackwave/vtsdm/simulation.hpp"
#include "trackwave/vtsdm/response_model.hpp"
#include "trackwave/vtsdm/track.hpp"

namespace trackwave::response {
namespace {

using Complex = std::complex<double>;
constexpr double kSpeedKmh = 350;

// One wheel (half the wheelset's mass, the primary suspension left out: 1 MN/m against the
// track's 107 MN/m) on the rail's point receptance a_r with linearised Hertz contact, driven by
// a rail irregularity r: F / r = 1 / (1 / k_H + a_r - 1 / (M w^2)).
struct WheelOnTrack {
  vtsdm::TrackParameters track;
  double mass_kg, kh, p0;
  explicit WheelOnTrack(const vtsdm::VehicleParameters& v) {
    const vtsdm::LinearisedVehicle lv(vtsdm::AssembledVehicle(v), units::KmhToMs(kSpeedKmh));
    p0 = lv.static_wheel_load_n();
    kh = vtsdm::HertzStiffnessAt(p0, v.HertzConstant());
    mass_kg = 0.5 * v.wheelset.mass_kg;
  }
  std::vector<double> ForcePerIrregularity(const std::vector<double>& f_hz) const {
    const auto a = vtsdm::RailReceptance(track, f_hz, 0.25 * track.fastener_spacing_m);  // between over and mid-span
    std::vector<double> h(f_hz.size());
    for (std::size_t i = 0; i < f_hz.size(); ++i) {
      const double w = 2 * units::kPi * f_hz[i];
      h[i] = 1 / std::abs(1 / kh + a[i] - 1 / (mass_kg * w * w));
    }
    return h;
  }
};

double RailInputTaper(double u, double length) {
  return u >= length ? 1.0 : 0.5 * (1 - std::cos(units::kPi * u / length));
}

TEST(FlexibleTrack, P2ResonanceMatchesTheWheelOnTheTrackReceptance) {
  const auto veh = vtsdm::testing::Crh380();
  const WheelOnTrack wheel(veh);
  const double v = units::KmhToMs(kSpeedKmh);
  // The resonance: the peak of |F / r| over 30-70 Hz.
  std::vector<double> f;
  for (double x = 30; x <= 70; x += 0.25) f.push_back(x);
  const auto h = wheel.ForcePerIrregularity(f);
  const auto peak = static_cast<std::size_t>(std::max_element(h.begin(), h.end()) - h.begin());
  EXPECT_NEAR(f[peak], 45, 3);  // seen 45.3 Hz: 1200 kg on 107 MN/m (track and contact in series)
  // A 0.01 mm sine on both rails at that frequency (2.1 m at 350 km/h), the vehicle driven
  // steadily over 250 m.
  const double lambda = v / f[peak], amplitude = 0.01e-3;
  vtsdm::RailInput in;
  in.spacing_m = 0.05;
  const auto n = static_cast<std::size_t>(300 / in.spacing_m);
  for (std::size_t k = 0; k < n; ++k) {
    const double u = in.spacing_m * static_cast<double>(k);
    in.left_m.push_back(amplitude * RailInputTaper(u, 20) * std::sin(2 * units::kPi * u / lambda));
  }
  in.right_m = in.left_m;
  vtsdm::SimulationOptions o;
  o.speed_ms = v;
  o.flexible_track = true;
  const auto r = vtsdm::SimulateTrackInput(vtsdm::AssembledVehicle(veh), in, o);
  ASSERT_EQ(r.status, vtsdm::RunStatus::kOk) << r.message;
  // Over the last 100 m: the largest unloading is the dynamic load's amplitude (plus the
  // fastener-passing ripple of about 0.02 P0, test below) over P0.
  const double unloading = *std::max_element(r.unloading_ratio.begin() + static_cast<long>(n - 2000), r.unloading_ratio.end());
  const double predicted = h[peak] * amplitude / wheel.p0;
  // The frequency-domain wheel leaves out the primary suspension, the other wheel's influence
  // through the rail (2.5 m away), the moving support and the fastener ripple: seen 0.157
  // against 0.153 (2.4 %).
  EXPECT_NEAR(unloading / predicted, 1.0, 0.2) << unloading << " vs " << predicted;
}

TEST(FlexibleTrack, UnloadingOnTbt3352IsIndependentOfTimeStepAndRailElements) {
  const auto veh = vtsdm::testing::Crh380();
  const auto in = testing::GeneratedTrack(1600, 0.25, 3352);  // 1.5-200 m
  const std::size_t i0 = 800, i1 = in.size() - 800;        // outside the 200 m tapers
  auto unloading = [&](double dt_s, int elements) {
    vtsdm::SimulationOptions o;
    o.speed_ms = units::KmhToMs(kSpeedKmh);
    o.flexible_track = true;
    o.newmark.dt_s = dt_s;
    o.track.rail_elements_per_span = elements;
    const auto r = vtsdm::SimulateTrackInput(vtsdm::AssembledVehicle(veh), in, o);
    EXPECT_EQ(r.status, vtsdm::RunStatus::kOk) << r.message;
    double max = 0, sq = 0;
    for (std::size_t k = i0; k < i1; ++k) {
      max = std::max(max, r.unloading_ratio[k]);
      sq += r.unloading_ratio[k] * r.unloading_ratio[k];
    }
    return std::make_pair(max, std::sqrt(sq / static_cast<double>(i1 - i0)));
  };
  const auto base = unloading(1e-3, 2), fine_dt = unloading(0.5e-3, 2), fine_mesh = unloading(1e-3, 4);
  // Seen: max 0.781 / 0.791 / 0.781, rms 0.315 / 0.317 / 0.316 (dt 1 ms, 2 elements per fastener
  // span; dt 0.5 ms; 4 elements).
  EXPECT_NEAR(fine_dt.first / base.first, 1.0, 0.03);
  EXPECT_NEAR(fine_mesh.first / base.first, 1.0, 0.03);
  EXPECT_NEAR(fine_dt.second / base.second, 1.0, 0.02);
  EXPECT_NEAR(fine_mesh.second / base.second, 1.0, 0.02);

  // The plausible range, from the wheel-on-track model: the dynamic load of one wheel is a
  // narrow-band process around the resonance with sigma^2 = int |F / r|^2 S(kappa) dkappa
  // (TB/T 3352 level over 1.5-200 m); over the N ~ f0 T resonance cycles of the scored 1200 m
  // its largest excursion is about sigma sqrt(2 ln N).
  const WheelOnTrack wheel(veh);
  const double v = units::KmhToMs(kSpeedKmh);
  const auto& level = dsp::FindSpectrumModel("cn-ballastless-level");
  std::vector<double> f;
  for (double kappa = 1 / 200.0; kappa <= 1 / 1.5; kappa += 1e-4) f.push_back(kappa * v);
  const auto h = wheel.ForcePerIrregularity(f);
  double var = 0;
  for (std::size_t i = 0; i < f.size(); ++i) var += h[i] * h[i] * level.Density(f[i] / v) * 1e-4;
  const double sigma = std::sqrt(var) / wheel.p0;  // seen 0.276
  const double expected_max = sigma * std::sqrt(2 * std::log(45.0 * 1200 / v));
  EXPECT_GT(base.second, 0.8 * sigma);  // the max over 8 wheels: above one wheel's sigma
  // Seen 0.78 against 0.98: a statistical estimate of one sample's extreme, hence 30 %.
  EXPECT_NEAR(base.first / expected_max, 1.0, 0.3) << base.first << " vs " << expected_max;
}

// Small time steps converge: the Newton iterate is the step's increment, not the absolute
// displacement (vehicle_stepper.hpp). With absolute displacements the inertial force
// a0 M (q - q_n) carried their round-off times a0 M, about 3e-5 N at dt = 0.25 ms against the
// tolerance of 1e-9 P0 = 6.9e-5 N: 569 of 17077 steps of this run did not converge on the
// flexible track (and 574 on rigid rails), at 0.1 ms 35562 of 42693 on rigid rails; 1 and
// 0.5 ms were fine. And the small steps give the 1 ms answer.
TEST(FlexibleTrack, SmallTimeStepsConvergeAndAgree) {
  const auto veh = vtsdm::testing::Crh380();
  const auto in = testing::GeneratedTrack(400, 0.25, 3352);
  auto run = [&](bool flexible, double dt_s) {
    vtsdm::SimulationOptions o;
    o.speed_ms = units::KmhToMs(kSpeedKmh);
    o.flexible_track = flexible;
    o.newmark.dt_s = dt_s;
    const auto r = vtsdm::SimulateTrackInput(vtsdm::AssembledVehicle(veh), in, o);
    EXPECT_EQ(r.status, vtsdm::RunStatus::kOk) << (flexible ? "flexible" : "rigid") << " track, dt " << dt_s << " s: " << r.message;
    EXPECT_EQ(r.not_converged_steps, 0);
    return *std::max_element(r.acc_z[0].begin(), r.acc_z[0].end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
  };
  const double flexible = run(true, 1e-3), rigid = run(false, 1e-3);
  // The carbody responds below 10 Hz: 1 ms already resolves it (seen max 0.06873 and 0.06877 m/s^2
  // on the flexible track at 1 and 0.25 ms; 0.06774 m/s^2 on rigid rails at 1, 0.25 and 0.1 ms).
  EXPECT_NEAR(run(true, 0.25e-3) / flexible, 1.0, 0.01);
  EXPECT_NEAR(run(false, 0.25e-3) / rigid, 1.0, 0.01);
  EXPECT_NEAR(run(false, 0.1e-3) / rigid, 1.0, 0.01);
}

}  // namespace
}  // namespace trackwave::response
