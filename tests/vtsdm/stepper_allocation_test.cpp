// SPDX-License-Identifier: GPL-3.0-or-later
// The time-domain steppers allocate nothing per step: the global operator
// new of this test binary counts every heap allocation, and a stretch of steps on the flexible
// track (windows shifting as the vehicle advances) and on rigid rails must make none.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "flexible_stepper.hpp"
#include "sample_vehicle.hpp"
#include "trackwave/core/units.hpp"
#include "vehicle_stepper.hpp"

namespace {
std::atomic<long long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace trackwave::vtsdm::detail {
namespace {

// At most this many allocations over a stretch of steps. 0 is what the steppers do; the margin
// is for a library call that may allocate on first use (none seen).
constexpr long long kAllowedPerStretch = 2;

RunSpec SineSpec() {
  RunSpec spec;
  spec.rail = [](double x, double& l, double& r) { l = r = x > 0 ? 2e-3 * std::sin(2 * units::kPi * x / 60) : 0.0; };
  spec.align = [](double x) { return x > 0 ? 1e-3 * std::sin(2 * units::kPi * x / 80) : 0.0; };
  spec.lead_start_m = -5;
  spec.lead_end_m = 200;
  spec.window_start_m = 0;
  spec.window_end_m = 200;
  return spec;
}

TEST(StepperAllocations, FlexibleTrackStepAllocatesNothing) {
  const VehicleModel m = AssembleVehicle(testing::Crh380());
  SimulationOptions o;
  o.flexible_track = true;
  const CreepModel creep = LinearCreep(m, o.speed_ms);
  const RunSpec spec = SineSpec();
  FlexibleTrackStepper stepper(m, creep, o, spec.lead_start_m);
  auto lead = [&](int n) { return spec.lead_start_m + o.speed_ms * o.newmark.dt_s * n; };
  for (int n = 1; n <= 10; ++n) ASSERT_TRUE(stepper.Step(lead(n), spec));  // the first steps may size things
  const long long shifts = stepper.window_shifts();
  const long long before = g_allocations.load();
  constexpr int kSteps = 1000;  // 97 m at 350 km/h: the windows shift many times
  bool converged = true;
  for (int n = 11; n < 11 + kSteps; ++n) converged = stepper.Step(lead(n), spec) && converged;
  const long long made = g_allocations.load() - before;
  EXPECT_TRUE(converged);
  EXPECT_GT(stepper.window_shifts(), shifts + 10) << "the stretch must include window shifts";
  EXPECT_LE(made, kAllowedPerStretch) << made << " allocations in " << kSteps << " flexible-track steps";
  // The run is a real one: the rails deflect under the wheels and the carbody moves.
  EXPECT_GT(stepper.max_rail_deflection_m(), 0.3e-3);
  EXPECT_NE(stepper.vehicle().acceleration(kCarbody, DofKind::kVertical), 0.0);
}

TEST(StepperAllocations, RigidTrackStepAllocatesNothing) {
  const VehicleModel m = AssembleVehicle(testing::Crh380());
  const double v = units::KmhToMs(350);
  const CreepModel creep = LinearCreep(m, v);
  VehicleStepper stepper(m, creep, v, NewmarkOptions{}, VehicleStepper::Contact::kCreep);
  RigidTrackSystem level(m, [](double, double& l, double& r) { l = r = 0; }, v, 0.0);
  stepper.SetState(StaticEquilibrium(m, level), VehicleVector::Zero(), VehicleVector::Zero());
  const RailResponse rigid;
  WheelVector height;
  const VehicleVector external = VehicleVector::Zero();
  auto step = [&](int n) {
    for (int j = 0; j < kWheels; ++j) height(j) = 2e-3 * std::sin(2 * units::kPi * (v * 1e-3 * n - 2.5 * (j / 2)) / 60);
    return stepper.Step(height, external, rigid);
  };
  for (int n = 1; n <= 10; ++n) ASSERT_TRUE(step(n));
  const long long before = g_allocations.load();
  bool converged = true;
  for (int n = 11; n < 1011; ++n) converged = step(n) && converged;
  EXPECT_TRUE(converged);
  EXPECT_LE(g_allocations.load() - before, kAllowedPerStretch);
}

}  // namespace
}  // namespace trackwave::vtsdm::detail
