// SPDX-License-Identifier: GPL-3.0-or-later
// Tangential contact: Kalker's table, the Hertz ellipse, and the lateral dynamics it drives.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "sample_vehicle.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/vtsdm/contact.hpp"
#include "trackwave/vtsdm/frequency_response.hpp"
#include "trackwave/vtsdm/simulation.hpp"

namespace trackwave::vtsdm {
namespace {

using testing::Crh380;
using testing::Crh380Text;


TEST(Kalker, PublishedTableValues) {
  // Kalker's table for nu = 0.25 (Kalker 1990, table E3): a/b = 1 and the two ends.
  auto c = KalkerTable(1.0);
  EXPECT_DOUBLE_EQ(c.c11, 4.12);
  EXPECT_DOUBLE_EQ(c.c22, 3.67);
  EXPECT_DOUBLE_EQ(c.c23, 1.47);
  c = KalkerTable(0.1);
  EXPECT_DOUBLE_EQ(c.c11, 3.31);
  EXPECT_DOUBLE_EQ(c.c22, 2.52);
  c = KalkerTable(10.0);
  EXPECT_DOUBLE_EQ(c.c11, 11.7);
  EXPECT_DOUBLE_EQ(c.c23, 14.6);
  c = KalkerTable(0.55);  // linear between 0.5 (3.62) and 0.6 (3.72)
  EXPECT_NEAR(c.c11, 3.67, 1e-12);
  EXPECT_THROW(KalkerTable(0.05), NumericalError);
  EXPECT_THROW(KalkerTable(12.0), NumericalError);
}

TEST(Kalker, HertzEllipseClosedForms) {
  // Equal curvatures: a circle of Hertz's sphere-on-plane radius, a^3 = 3 P R / (4 E*).
  const double e = 2.06e11, nu = 0.25, p = 1e4, r = 0.5;
  const auto circle = HertzEllipse(0.5 / r, 0.5 / r, p, e, nu);
  const double e_star = e / (2 * (1 - nu * nu));
  EXPECT_NEAR(circle.a_m, std::cbrt(3 * p * r / (4 * e_star)), 1e-9);
  EXPECT_NEAR(circle.b_m, circle.a_m, 1e-9);
  // The major axis lies along the smaller curvature; the area follows P^(2/3).
  const auto el = HertzEllipse(1.0, 2.0, p, e, nu), el8 = HertzEllipse(1.0, 2.0, 8 * p, e, nu);
  EXPECT_GT(el.a_m, el.b_m);
  EXPECT_NEAR(el8.a_m * el8.b_m / (el.a_m * el.b_m), 4.0, 1e-6);
  // Wheel (R 0.457 m) on a CHN60 crown (R 0.3 m) under 68.7 kN: an ellipse of 6.4 x 4.8 mm,
  // creep coefficients of about 1e7 N, as typical for high-speed wheelsets.
  const auto cc = LinearCreepCoefficients(0.457, 0, 0.3, 68.67e3, e, nu);
  EXPECT_NEAR(cc.ellipse.a_m, 6.4e-3, 0.2e-3);
  EXPECT_NEAR(cc.ellipse.b_m, 4.8e-3, 0.2e-3);
  EXPECT_GT(cc.f11_n, 0.8e7);
  EXPECT_LT(cc.f11_n, 1.5e7);
}

TEST(Lateral, YawDampersKeepTheVehicleStableAt350) {
  // With the default yaw dampers the linearised vehicle is stable at 350 km/h; without them it
  // hunts (a positive real part): a check of the creep forces' signs and of the steering they
  // give (a wrong sign would make the undamped vehicle stable or the damped one unstable).
  auto p = Crh380();
  EXPECT_LT(LateralStabilityMargin(AssembledVehicle(p), units::KmhToMs(350)), 0.0);
  p.yaw_damper_ns_per_m = 0;
  EXPECT_GT(LateralStabilityMargin(AssembledVehicle(p), units::KmhToMs(350)), 0.1);
}

TEST(Lateral, TimeDomainSteadyStateEqualsFrequencyResponse) {
  // 40 waves of 150 m alignment at 350 km/h: the transient of the lightly damped lower sway
  // (zeta 0.009) decays as exp(-0.017 t) = exp(-1.1) over 62 s, not yet negligible: 5 %.
  const auto p = Crh380();
  SimulationOptions so;
  so.speed_ms = units::KmhToMs(350);
  so.record_every_s = 1.0;
  SineExcitation s{150.0, 2e-3, 40, 0.0, Direction::kLateral};
  const auto r = SimulateSine(AssembledVehicle(p), s, so);
  ASSERT_EQ(r.status, vtsdm::RunStatus::kOk) << r.message;
  EXPECT_NEAR(r.max_carbody_acc_ms2 / (2e-3 * LateralAccelerationPerAmplitude(AssembledVehicle(p), so.speed_ms, 150.0)), 1.0, 0.05);
}

}  // namespace
}  // namespace trackwave::vtsdm
