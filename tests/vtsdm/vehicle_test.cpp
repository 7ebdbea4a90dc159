// SPDX-License-Identifier: GPL-3.0-or-later
// The vehicle model against closed forms and against the reference paper's numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "sample_vehicle.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/vtsdm/contact.hpp"
#include "trackwave/vtsdm/modal.hpp"
#include "trackwave/vtsdm/frequency_response.hpp"
#include "trackwave/vtsdm/simulation.hpp"
#include "trackwave/vtsdm/thresholds.hpp"
#include "trackwave/vtsdm/vehicle_model.hpp"

namespace trackwave::vtsdm {
namespace {

using testing::Crh380;
using testing::Crh380Text;


const Mode& Find(const std::vector<Mode>& modes, const std::string& label) {
  for (const auto& m : modes)
    if (m.label == label) return m;
  ADD_FAILURE() << "no mode " << label;
  return modes.front();
}

TEST(Vehicle, FileErrorsNameKeyAndValue) {
  std::string text = Crh380Text();
  const auto pos = text.find("mass_kg = 3200");
  text.replace(pos, 14, "mass_kg = -3200");
  try {
    params::ParseVehicleToml(text, "bad.toml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml: bogie.mass_kg = -3200"), std::string::npos) << e.what();
  }
}

TEST(Vehicle, HertzClosedForm) {
  const auto p = Crh380();
  const double g = p.HertzConstant();
  EXPECT_NEAR(g, 4.57e-8 * std::pow(0.457, -0.149), 1e-20);
  const double p0 = p.TotalMassKg() * kGravity / 8;  // 68.67 kN
  const double delta = HertzDeflection(p0, g);
  EXPECT_NEAR(HertzForce(delta, g), p0, 1e-9 * p0);
  EXPECT_NEAR(delta, g * std::pow(p0, 2.0 / 3.0), 1e-18);
  // The tangent is the derivative of the force law: central difference within 1e-6.
  const double h = 1e-9;
  EXPECT_NEAR(HertzTangent(delta, g), (HertzForce(delta + h, g) - HertzForce(delta - h, g)) / (2 * h), 1e-6 * HertzTangent(delta, g));
  EXPECT_NEAR(HertzStiffnessAt(p0, g), HertzTangent(delta, g), 1e-9 * HertzTangent(delta, g));
  EXPECT_EQ(HertzForce(-1e-6, g), 0.0);  // loss of contact
}

TEST(Vehicle, CarbodyBounceIs092HzAsInThePaper) {
  const auto modes = ModalAnalysis(AssembledVehicle(Crh380()));
  // The paper: 0.92 Hz. Tolerance 0.01 Hz (the issue's).
  EXPECT_NEAR(Find(modes, "carbody bounce").frequency_hz, 0.92, 0.01);
  for (const char* label : {"carbody pitch", "carbody lower sway", "carbody upper sway", "carbody yaw"}) Find(modes, label);
  // Closed form for the bounce: carbody on 4 secondary springs in series with 8 primary
  // springs, bogie masses neglected: f = sqrt(k/m) / 2 pi. Coupling with the bogies lowers it
  // slightly; within 1 %.
  const auto p = Crh380();
  const double ks = 4 * p.secondary.vertical_stiffness_n_per_m, kp = 8 * p.primary.vertical_stiffness_n_per_m;
  const double f_series = std::sqrt(1 / (1 / ks + 1 / kp) / p.carbody.mass_kg) / (2 * units::kPi);
  EXPECT_NEAR(Find(modes, "carbody bounce").frequency_hz / f_series, 1.0, 0.01);
  EXPECT_NEAR(Find(modes, "carbody bounce").damping_ratio, 0.04, 0.01);
}

TEST(Vehicle, Table1IsPerSpring) {
  // Read per bogie (secondary) and per wheelset (primary), the same numbers would halve the
  // per-spring stiffness and give 0.65 Hz, not the paper's 0.92 Hz.
  auto p = Crh380();
  p.secondary.vertical_stiffness_n_per_m /= 2;
  p.primary.vertical_stiffness_n_per_m /= 2;
  EXPECT_NEAR(Find(ModalAnalysis(AssembledVehicle(p)), "carbody bounce").frequency_hz, 0.92 / std::sqrt(2.0), 0.01);
}

TEST(Vehicle, StaticRunStaysStatic) {
  // No irregularity: the vehicle must stay at its static equilibrium (round-off only).
  EXPECT_LT(StaticRunDrift(AssembledVehicle(Crh380()), units::KmhToMs(350), 2.0), 1e-12);
}

TEST(Vehicle, TimeDomainSteadyStateEqualsFrequencyResponse) {
  // 40 waves of 150 m at 350 km/h (62 s): the start transient decays as exp(-zeta w t) =
  // exp(-13); a_max over the last 3 waves must equal the linearised steady amplitude. The
  // Hertz law is nonlinear (wheel load varies by < 1 % here) and dt = 1 ms: 1 %.
  const auto p = Crh380();
  const double v = units::KmhToMs(350), amp = 2e-3;
  SimulationOptions so;
  so.speed_ms = v;
  so.record_every_s = 1.0;
  const auto r = SimulateSine(AssembledVehicle(p), SineExcitation{150.0, amp, 40, 0.0}, so);
  ASSERT_EQ(r.status, vtsdm::RunStatus::kOk) << r.message;
  EXPECT_NEAR(r.max_carbody_acc_ms2 / (amp * VerticalAccelerationPerAmplitude(AssembledVehicle(p), v, 150.0)), 1.0, 0.01);
}

TEST(Vehicle, PaperSensitiveWavelengthsSteady) {
  // Steady-state sweep on the paper's 40-200 m grid: 80 / 110 / 150 m at 250 / 350 / 500 km/h.
  const auto p = Crh380();
  const double expected[] = {80, 110, 150};
  int i = 0;
  for (double kmh : {250.0, 350.0, 500.0}) {
    double best = 0, best_l = 0;
    for (double l = 40; l <= 200; l += 10) {
      const double a = VerticalAccelerationPerAmplitude(AssembledVehicle(p), units::KmhToMs(kmh), l);
      if (a > best) {
        best = a;
        best_l = l;
      }
    }
    EXPECT_EQ(best_l, expected[i++]) << kmh << " km/h";
  }
}

TEST(Vehicle, PaperTable3WithThePaperProtocol) {
  // The paper's Table 3 and equations 6-7, with its protocol (10-wave sine, time domain) and
  // nearest-mm rounding: 80/110/150 m, 5/4/3 mm; a_max ~ 0.0051 lambda_s; k ~ 0.00068 v' + 0.0384.
  // Tolerances: 5 % on the regression slopes (the paper reads them off plots), 10 % on the
  // intercept (a small number fitted from three points).
  ThresholdOptions o;
  o.speeds_ms = {units::KmhToMs(250), units::KmhToMs(350), units::KmhToMs(500)};
  for (double l = 40; l <= 200; l += 10) o.wavelengths_m.push_back(l);
  o.amplitudes_m = {1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3};
  o.rounding = Rounding::kNearest;
  o.search = Search::kGrid;  // the paper's: the management amplitude at the best grid point
  const auto t = ComputeThresholds(Crh380(), o);
  ASSERT_EQ(t.rows.size(), 3u);
  const double wavelengths[] = {80, 110, 150}, amplitudes[] = {5e-3, 4e-3, 3e-3};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(t.rows[i].sensitive_wavelength_m, wavelengths[i]);
    EXPECT_NEAR(t.rows[i].management_amplitude_rounded_m, amplitudes[i], 1e-12);
    EXPECT_GT(t.rows[i].linearity_r2, 0.9999);
  }
  EXPECT_NEAR(t.regression.a_max_per_wavelength, 0.0051, 0.05 * 0.0051);
  EXPECT_NEAR(t.regression.k_slope * 1e-3 / 3.6, 0.00068, 0.05 * 0.00068);
  EXPECT_NEAR(t.regression.k_intercept * 1e-3, 0.0384, 0.1 * 0.0384);
  // At 350 km/h [a]/k = 3.6 mm: nearest rounding to 4 mm lets a_max exceed [a]; floor does not.
  EXPECT_GT(t.rows[1].a_max_at_rounded_ms2, 1.0);
  EXPECT_EQ(RoundAmplitude(t.rows[1].management_amplitude_m, Rounding::kFloor, 1e-3), 3e-3);
}

}  // namespace
}  // namespace trackwave::vtsdm
