// SPDX-License-Identifier: GPL-3.0-or-later
// Simulation entry points: option validation, the rigid-track run, the engine choice and the
// static-run check. The flexible-track run is in flexible_stepper.cpp.
#include <fmt/format.h>

#include <cmath>

#include "engines.hpp"
#include "vehicle_stepper.hpp"
#include "trackwave/core/error.hpp"

namespace trackwave::vtsdm {

namespace detail {

// The vehicle on rigid rails: the one Newmark/Newton loop (vehicle_stepper.hpp) with rails that
// do not move.
SimulationResult RunRigid(const VehicleModel& m, const RunSpec& spec, const SimulationOptions& o) {
  const CreepModel creep = LinearCreep(m, o.speed_ms);
  const double lead0 = spec.lead_start_m;
  auto wheel_x = [&](double lead, int j) { return lead - (m.wheelset_x_m[0] - m.wheelset_x_m[j / 2]); };
  WheelVector height;
  VehicleVector external;
  auto inputs = [&](double lead) {
    for (int j = 0; j < kWheels; ++j) {
      double l = 0, r = 0;
      spec.rail(wheel_x(lead, j), l, r);
      height(j) = j % 2 == 0 ? l : r;
    }
    external.setZero();
    if (spec.align)
      for (int w = 0; w < kWheelsets; ++w) external += creep.alignment_input[w] * spec.align(wheel_x(lead, 2 * w));
  };
  // Equilibrium on the level track before the excitation, then the acceleration that balances
  // the run's forces there.
  RigidTrackSystem level(m, [](double, double& l, double& r) { l = r = 0; }, o.speed_ms, lead0);
  const Eigen::VectorXd q0 = StaticEquilibrium(m, level);
  VehicleStepper stepper(m, creep, o.speed_ms, o.newmark, VehicleStepper::Contact::kCreep);
  stepper.SetState(q0, VehicleVector::Zero(), VehicleVector::Zero());
  inputs(lead0);
  stepper.SetEquilibriumAcceleration(height, external);
  const RailResponse rigid;
  Recorder rec(m, spec, o, creep, q0);
  const auto total_steps = static_cast<long long>(std::ceil((spec.lead_end_m - lead0) / o.speed_ms / o.newmark.dt_s));
  for (long long n = 1; n <= total_steps; ++n) {
    const double t = static_cast<double>(n) * o.newmark.dt_s;
    const double lead = lead0 + o.speed_ms * t;
    inputs(lead);
    const bool converged = stepper.Step(height, external, rigid);
    rec.Step(n, total_steps, t, lead, converged, stepper.q(), stepper.v(), stepper.a(), stepper.wheel_loads(), 0.0);
  }
  return rec.Finish(0);
}

SimulationResult Run(const VehicleModel& m, const RunSpec& spec, const SimulationOptions& o) {
  if (auto why = o.Validate(); !why.empty()) throw ConfigError("simulation: " + why);
  return o.flexible_track ? RunFlexible(m, spec, o) : RunRigid(m, spec, o);
}

}  // namespace detail

using detail::RigidTrackSystem;
using detail::StaticEquilibrium;

std::string SimulationOptions::Validate() const {
  if (!(speed_ms > 0 && speed_ms < 200)) return fmt::format("speed {} m/s: expected 0 < v < 200 m/s", speed_ms);
  if (!(lead_in_m >= 0)) return fmt::format("lead-in {} m: expected >= 0", lead_in_m);
  if (!(record_every_s > 0)) return fmt::format("record interval {} s: expected > 0", record_every_s);
  if (!(window_margin_m > 0)) return fmt::format("track window margin {} m: expected > 0", window_margin_m);
  if (flexible_track)
    if (auto why = track.Validate(); !why.empty()) return "track: " + why;
  return newmark.Validate();
}

double StaticRunDrift(const AssembledVehicle& vehicle, double speed_ms, double seconds) {
  const VehicleModel& m = vehicle.model();
  RigidTrackSystem sys(m, [](double, double& l, double& r) { l = r = 0; }, speed_ms, 0.0);
  const Eigen::VectorXd q0 = StaticEquilibrium(m, sys);
  // Level rigid rails, each contact restrained (no creep): the run must stay where it started.
  const CreepModel none = LinearCreep(m, speed_ms);
  detail::VehicleStepper stepper(m, none, speed_ms, NewmarkOptions{}, detail::VehicleStepper::Contact::kRestrained);
  stepper.SetState(q0, detail::VehicleVector::Zero(), detail::VehicleVector::Zero());
  const detail::WheelVector level = detail::WheelVector::Zero();
  const detail::VehicleVector no_force = detail::VehicleVector::Zero();
  stepper.SetEquilibriumAcceleration(level, no_force);
  const detail::RailResponse rigid;
  double drift = 0;
  for (double t = 0; t < seconds; t += NewmarkOptions{}.dt_s) {
    stepper.Step(level, no_force, rigid);
    drift = std::max(drift, (stepper.q() - q0).cwiseAbs().maxCoeff());
  }
  return drift;
}

}  // namespace trackwave::vtsdm
