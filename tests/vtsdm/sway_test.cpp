// SPDX-License-Identifier: GPL-3.0-or-later
// The carbody sway modes against an independent hand-assembled model: carbody and bogies in
// lateral and roll only, wheelsets held (rigid track), every spring and damper written out with
// its lever arms. It checks how the secondary lateral dampers are assembled (one per air spring:
// 2 per bogie, at the air-spring height) and explains the lightly damped lower sway (0.31 Hz,
// 0.9 %): its roll centre lies 0.6 m below the secondary suspension and the bogies follow part
// of the motion, so the lateral dampers barely stroke (docs/model.md, "Carbody sway").
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>

#include "sample_vehicle.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/vtsdm/modal.hpp"
#include "trackwave/vtsdm/response_model.hpp"

namespace trackwave::vtsdm {
namespace {

using testing::Crh380;

// DOFs: 0 carbody y, 1 carbody roll, 2/3 bogie 1 y/roll, 4/5 bogie 2 y/roll (y left, z up,
// roll positive about the forward x axis). A point at height z above a body's centre of gravity
// moves laterally by y - z phi; a point at lateral offset s moves vertically by s phi.
struct SwayModel {
  Eigen::Matrix<double, 6, 6> m, k, c;
};

SwayModel Build(const VehicleParameters& p) {
  SwayModel s;
  s.m.setZero();
  s.k.setZero();
  s.c.setZero();
  s.m.diagonal() << p.carbody.mass_kg, p.carbody.roll_inertia_kgm2, p.bogie.mass_kg, p.bogie.roll_inertia_kgm2,
      p.bogie.mass_kg, p.bogie.roll_inertia_kgm2;
  using Row = Eigen::Matrix<double, 6, 1>;
  auto add = [](Eigen::Matrix<double, 6, 6>& mat, const Row& d, double value) { mat += value * d * d.transpose(); };
  const double h1 = p.carbody_cg_above_secondary_m, h2 = p.secondary_above_bogie_cg_m, h3 = p.bogie_cg_above_primary_m;
  for (int b = 0; b < 2; ++b) {
    const int yb = 2 + 2 * b, rb = 3 + 2 * b;
    // Two air springs (and two lateral dampers) per bogie: lateral stroke between the carbody
    // 1.70 m below its centre and the bogie frame 0.14 m above its centre.
    Row lat = Row::Zero();
    lat(0) = 1, lat(1) = h1, lat(yb) = -1, lat(rb) = h2;
    add(s.k, lat, 2 * p.secondary.lateral_stiffness_n_per_m);
    add(s.c, lat, 2 * p.secondary.lateral_damping_ns_per_m);
    // Their vertical strokes +-d2 (roll - bogie roll): 2 d2^2 per bogie in roll.
    Row roll = Row::Zero();
    roll(1) = 1, roll(rb) = -1;
    const double d2 = p.secondary_half_spacing_m;
    add(s.k, roll, 2 * d2 * d2 * p.secondary.vertical_stiffness_n_per_m + p.anti_roll_stiffness_nm_per_rad);
    add(s.c, roll, 2 * d2 * d2 * p.secondary.vertical_damping_ns_per_m);
    // Four primary springs per bogie to held wheelsets: lateral at 0.28 m below the frame's
    // centre, vertical at +-d1.
    Row plat = Row::Zero();
    plat(yb) = 1, plat(rb) = h3;
    add(s.k, plat, 4 * p.primary.lateral_stiffness_n_per_m);
    add(s.c, plat, 4 * p.primary.lateral_damping_ns_per_m);
    const double d1 = p.primary_half_spacing_m;
    Row proll = Row::Zero();
    proll(rb) = 1;
    add(s.k, proll, 4 * d1 * d1 * p.primary.vertical_stiffness_n_per_m);
    add(s.c, proll, 4 * d1 * d1 * p.primary.vertical_damping_ns_per_m);
  }
  return s;
}

struct Pole {
  double frequency_hz, decay_per_s;
};

// The two carbody sway poles (lowest two complex pairs) of the state-space system.
std::array<Pole, 2> SwayPoles(const SwayModel& s) {
  Eigen::Matrix<double, 12, 12> a = Eigen::Matrix<double, 12, 12>::Zero();
  a.topRightCorner<6, 6>().setIdentity();
  a.bottomLeftCorner<6, 6>() = -s.m.inverse() * s.k;
  a.bottomRightCorner<6, 6>() = -s.m.inverse() * s.c;
  const Eigen::VectorXcd l = Eigen::EigenSolver<Eigen::MatrixXd>(a).eigenvalues();
  std::vector<Pole> poles;
  for (int i = 0; i < l.size(); ++i)
    if (l(i).imag() > 0) poles.push_back({std::abs(l(i)) / (2 * units::kPi), -l(i).real()});
  std::sort(poles.begin(), poles.end(), [](const Pole& x, const Pole& y) { return x.frequency_hz < y.frequency_hz; });
  return {poles.at(0), poles.at(1)};
}

// Undamped modes and the projected damping ratio phi' C phi / (2 w phi' M phi), as `modal` does.
std::array<Mode, 2> SwayModes(const SwayModel& s) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(s.k, s.m);
  std::array<Mode, 2> out;
  for (int i = 0; i < 2; ++i) {
    const Eigen::VectorXd phi = solver.eigenvectors().col(i);
    const double w = std::sqrt(solver.eigenvalues()(i));
    out[i].frequency_hz = w / (2 * units::kPi);
    out[i].damping_ratio = phi.dot(s.c * phi) / (2 * w * phi.dot(s.m * phi));
  }
  return out;
}

const Mode& Find(const std::vector<Mode>& modes, const std::string& label) {
  for (const auto& m : modes)
    if (m.label == label) return m;
  ADD_FAILURE() << "no mode " << label;
  return modes.front();
}

TEST(CarbodySway, ModalMatchesTheHandAssembledModel) {
  // The wheelsets of `modal` are held by the contact stiffness (Hertz, restraint), not rigidly:
  // frequencies within 0.5 %, damping ratios within 2 %.
  for (double lateral_damping : {30e3, 60e3}) {
    auto p = Crh380();
    p.secondary.lateral_damping_ns_per_m = lateral_damping;
    const auto modes = ModalAnalysis(AssembledVehicle(p));
    const auto ref = SwayModes(Build(p));
    const Mode& lower = Find(modes, "carbody lower sway");
    const Mode& upper = Find(modes, "carbody upper sway");
    EXPECT_NEAR(lower.frequency_hz / ref[0].frequency_hz, 1.0, 0.005);
    EXPECT_NEAR(upper.frequency_hz / ref[1].frequency_hz, 1.0, 0.005);
    EXPECT_NEAR(lower.damping_ratio / ref[0].damping_ratio, 1.0, 0.02) << lateral_damping;
    EXPECT_NEAR(upper.damping_ratio / ref[1].damping_ratio, 1.0, 0.02) << lateral_damping;
  }
}

TEST(CarbodySway, LowerSwayIsLightlyDampedByTheseParameters) {
  const auto p = Crh380();
  const auto ref = SwayPoles(Build(p));
  // The hand model: 0.307 Hz decaying at 0.0173 /s (0.9 %), upper sway 0.885 Hz at 1.75 /s (31 %).
  EXPECT_NEAR(ref[0].frequency_hz, 0.307, 0.002);
  EXPECT_NEAR(ref[0].decay_per_s / (2 * units::kPi * ref[0].frequency_hz), 0.0089, 0.0005);
  EXPECT_NEAR(ref[1].decay_per_s / (2 * units::kPi * ref[1].frequency_hz), 0.315, 0.005);
  // The linearised full model at speed (wheelsets on their creep forces instead of held) has the
  // same slow pole: the 0.31 Hz mode is carbody sway, not a creep or kinematic mode. Frequency
  // within 1 %, decay within 5 % (the creep-held wheelsets move a little).
  for (double kmh : {250.0, 350.0}) {
    const LinearisedVehicle lin(AssembledVehicle(p), kmh / 3.6);
    int found = 0;
    for (const auto& mode : lin.ModesSlowerThan(0.1)) {
      const double f = std::abs(mode.lambda) / (2 * units::kPi);
      if (std::abs(f - ref[0].frequency_hz) > 0.01) continue;
      ++found;
      EXPECT_NEAR(f / ref[0].frequency_hz, 1.0, 0.01) << kmh;
      EXPECT_NEAR(-mode.lambda.real() / ref[0].decay_per_s, 1.0, 0.05) << kmh;
    }
    EXPECT_EQ(found, 1) << kmh;
  }
}

}  // namespace
}  // namespace trackwave::vtsdm
