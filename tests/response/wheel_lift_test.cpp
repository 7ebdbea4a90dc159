// SPDX-License-Identifier: GPL-3.0-or-later
// Wheel lift (docs/model.md, "Wheel lift"): a short, deep dip makes the wheels leave the rails
// for a moment. The time engine must report it (time out of contact, zero wheel load) and keep
// Q/P over the wheels in contact, finite; against an independent one-wheel model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sample_vehicle.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/vtsdm/contact.hpp"
#include "trackwave/vtsdm/simulation.hpp"
#include "trackwave/vtsdm/response_model.hpp"

namespace trackwave::response {
namespace {

constexpr double kStart = 100, kLength = 8;  // the dip [m] on the carbody-centre grid

// An 8 m cosine dip of `depth` on both rails at u = 100 m, 300 m of track at 0.05 m.
vtsdm::RailInput Dip(double depth) {
  vtsdm::RailInput in;
  in.spacing_m = 0.05;
  for (int k = 0; k < 6000; ++k) {
    const double u = in.spacing_m * k, x = u - kStart;
    in.left_m.push_back(x > 0 && x < kLength ? -0.5 * depth * (1 - std::cos(2 * units::kPi * x / kLength)) : 0.0);
  }
  in.right_m = in.left_m;
  return in;
}

// One wheel (half the wheelset) under a fixed bogie: primary spring and damper, Hertz contact
// that opens (P = 0) on a rigid rail following the dip, integrated by RK4 at 2 us. It leaves out
// the bogie's own motion and the other wheelsets; over the first milliseconds of a dip they
// hardly matter. Returns the smallest contact force [N] and the time out of contact [s].
struct OneWheel {
  double p_min_n = 1e300, lift_s = 0;
};
OneWheel OneWheelOverDip(const vtsdm::VehicleParameters& veh, double depth, double speed_ms) {
  const double m = 0.5 * veh.wheelset.mass_kg, g = 9.81;
  const double p0 = 0.125 * veh.TotalMassKg() * g;
  const double G = veh.HertzConstant(), d0 = vtsdm::HertzDeflection(p0, G);
  const double kp = veh.primary.vertical_stiffness_n_per_m, cp = veh.primary.vertical_damping_ns_per_m;
  auto rail = [&](double t) {
    const double x = speed_ms * t;
    return x > 0 && x < kLength ? -0.5 * depth * (1 - std::cos(2 * units::kPi * x / kLength)) : 0.0;
  };
  OneWheel out;
  // z: the wheel from its static position; the spring preload and gravity together are P0.
  auto acc = [&](double t, double z, double zd, double& p) {
    p = vtsdm::HertzForce(d0 - (z - rail(t)), G);
    return (p - p0 - kp * z - cp * zd) / m;
  };
  const double dt = 2e-6;
  double z = 0, zd = 0, p = 0;
  for (double t = -0.01; t < kLength / speed_ms + 0.05; t += dt) {
    const double a1 = acc(t, z, zd, p);
    double q;
    const double a2 = acc(t + dt / 2, z + dt / 2 * zd, zd + dt / 2 * a1, q);
    const double a3 = acc(t + dt / 2, z + dt / 2 * (zd + dt / 2 * a1), zd + dt / 2 * a2, q);
    const double a4 = acc(t + dt, z + dt * (zd + dt / 2 * a2), zd + dt * a3, q);
    z += dt / 6 * (zd + 2 * (zd + dt / 2 * a1) + 2 * (zd + dt / 2 * a2) + (zd + dt * a3));
    zd += dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    out.p_min_n = std::min(out.p_min_n, p);
    if (!(p > 0)) out.lift_s += dt;
  }
  return out;
}

vtsdm::SimulationOptions Rigid350() {
  vtsdm::SimulationOptions o;
  o.speed_ms = units::KmhToMs(350);
  o.flexible_track = false;
  return o;
}

// Lift time summed over the grid, the first and last lifted grid points [m of carbody centre].
struct Lift {
  double total_s = 0, first_m = -1, last_m = -1;
};
Lift LiftOf(const vtsdm::ResponseSeries& r, double h) {
  Lift l;
  for (std::size_t k = 0; k < r.wheel_lift_s.size(); ++k) {
    if (!(r.wheel_lift_s[k] > 0)) continue;
    l.total_s += r.wheel_lift_s[k];
    if (l.first_m < 0) l.first_m = h * static_cast<double>(k);
    l.last_m = h * static_cast<double>(k);
  }
  return l;
}

// Q/P is over the wheels in contact: finite everywhere (it was Q/0 = inf, printed null, where a
// wheel lifted); the input is vertical and symmetric, so it stays small.
void ExpectFiniteSmallQOverP(const vtsdm::ResponseSeries& r) {
  for (std::size_t k = 0; k < r.q_over_p.size(); ++k) ASSERT_TRUE(std::isfinite(r.q_over_p[k])) << k;
  EXPECT_LT(*std::max_element(r.q_over_p.begin(), r.q_over_p.end()), 0.05);
}

constexpr double kLeadM = 10.0;  // the leading wheelset is 10 m ahead of the carbody centre

TEST(WheelLift, ADipTheWheelsCannotFollowIsReportedAsLiftNotAsQOverPOfZero) {
  const auto veh = vtsdm::testing::Crh380();
  auto o = Rigid350();
  const double p0 = 0.125 * veh.TotalMassKg() * 9.81;
  {
    // 6 mm: the one-wheel model keeps contact (its smallest load 0.57 P0), and so does the
    // vehicle; the loads agree to 0.1 P0 (the bogie's motion, the other wheelsets and the
    // spline between the 0.05 m samples, which rounds the dip's curvature step: seen 0.02 P0).
    const auto oracle = OneWheelOverDip(veh, 6e-3, o.speed_ms);
    const auto r = vtsdm::SimulateTrackInput(vtsdm::AssembledVehicle(veh), Dip(6e-3), o);
    ASSERT_EQ(r.status, vtsdm::RunStatus::kOk) << r.message;
    ASSERT_GT(oracle.p_min_n, 0.3 * p0);
    EXPECT_EQ(LiftOf(r, 0.05).total_s, 0);
    EXPECT_NEAR(*std::min_element(r.min_wheel_load_n.begin(), r.min_wheel_load_n.end()) / p0, oracle.p_min_n / p0, 0.1);
    ExpectFiniteSmallQOverP(r);
  }
  {
    // 16 mm: following the dip's entry needs 2.1 g downwards; the one-wheel model leaves the
    // rail for 31 ms. Each of the vehicle's four wheelsets meets the same dip: any wheel lifted
    // for between 1 and 4 times that (the two wheelsets of a bogie, 26 ms apart, overlap; the
    // bogie frame, pulled down after its wheelsets, shortens a lift): seen 54 ms, 1.7 times.
    const auto oracle = OneWheelOverDip(veh, 16e-3, o.speed_ms);
    const auto r = vtsdm::SimulateTrackInput(vtsdm::AssembledVehicle(veh), Dip(16e-3), o);
    ASSERT_EQ(r.status, vtsdm::RunStatus::kOk) << r.message;
    ASSERT_GT(oracle.lift_s, 0.02);
    const Lift l = LiftOf(r, 0.05);
    EXPECT_EQ(*std::min_element(r.min_wheel_load_n.begin(), r.min_wheel_load_n.end()), 0);
    EXPECT_GT(l.total_s, 1.0 * oracle.lift_s);
    EXPECT_LT(l.total_s, 4.0 * oracle.lift_s);
    // Where the leading wheelset enters the dip, within its first quarter.
    EXPECT_GT(l.first_m + kLeadM, kStart);
    EXPECT_LT(l.first_m + kLeadM, kStart + 0.25 * kLength);
    ExpectFiniteSmallQOverP(r);
  }
  {
    // 20 mm on the flexible track (where a lift is worth reading: on rigid rails the wheel
    // bounces on the undamped Hertz contact after it lands, docs/model.md "Wheel lift"): the
    // wheels lift, and the fasteners' damping ends it before the last wheelset (10 m behind the
    // centre) is 5 m past the dip: seen 79 ms, carbody centre from 90.6 to 115.6 m.
    o.flexible_track = true;
    const auto r = vtsdm::SimulateTrackInput(vtsdm::AssembledVehicle(veh), Dip(20e-3), o);
    ASSERT_EQ(r.status, vtsdm::RunStatus::kOk) << r.message;
    const Lift l = LiftOf(r, 0.05);
    EXPECT_EQ(*std::min_element(r.min_wheel_load_n.begin(), r.min_wheel_load_n.end()), 0);
    EXPECT_GT(l.total_s, 0.02);
    EXPECT_GT(l.first_m + kLeadM, kStart);
    EXPECT_LT(l.first_m + kLeadM, kStart + 0.25 * kLength);
    EXPECT_LT(l.last_m - kLeadM, kStart + kLength + 5);
    ExpectFiniteSmallQOverP(r);
  }
}

}  // namespace
}  // namespace trackwave::response
