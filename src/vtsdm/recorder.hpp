// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What a time-domain run is asked for (RunSpec) and what both steppers report after each step
// (Recorder). Private to vtsdm.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "rigid_system.hpp"
#include "trackwave/vtsdm/simulation.hpp"

namespace trackwave::vtsdm::detail {

// Largest derailment quotient Q/P over the wheels in contact (P > 0): Q the lateral creep
// force of a wheel, f22 |y'/v - psi| of its wheelset, P its normal load. A lifted wheel (P = 0)
// has no Q/P (no contact, no creep force): it is reported as wheel lift instead; 0 if no wheel
// is in contact.
using VectorRef = Eigen::Ref<const Eigen::VectorXd>;
double MaxQOverP(const CreepModel& creep, const VectorRef& q, const VectorRef& v, double speed_ms,
                 const std::array<double, kWheels>& loads);

struct RunSpec {
  RigidTrackSystem::RailFn rail;
  RigidTrackSystem::AlignFn align;  // alignment, mean of the two rails [m]; null = straight
  bool lateral = false;             // a_max of the carbody's lateral (else vertical) acceleration
  double lead_start_m;
  double lead_end_m;
  double window_start_m;  // a_max window on the lead wheelset position
  double window_end_m;
};

// What both steppers report after each step: wheel loads, unloading, Q/P, the a_max window,
// the sampled histories (to the callback or the result), the status: not converged, or outside
// the model (a wheelset beyond the flange clearance relative to the track).
class Recorder {
 public:
  Recorder(const VehicleModel& m, const RunSpec& spec, const SimulationOptions& o, const CreepModel& creep,
           const Eigen::VectorXd& q_static);

  void Step(long long step, long long total_steps, double t, double lead, bool converged, const VectorRef& q,
            const VectorRef& v, const VectorRef& a, const std::array<double, kWheels>& loads,
            double rail_deflection_m);

  SimulationResult Finish(long long window_shifts);

 private:
  const VehicleModel& m_;
  const RunSpec& spec_;
  const SimulationOptions& o_;
  const CreepModel& creep_;
  Eigen::VectorXd q_static_;
  long long record_every_;
  std::vector<PointJacobian> sensors_;
  SimulationResult r_;
  SimulationSample sample_{};  // reused: a recorded step allocates only to store into the history
  struct Excursion {            // the first step at which a wheelset left the flange clearance
    int wheelset = -1;          // -1: none did
    double t_s = 0, lead_m = 0, lateral_m = 0;
  } outside_;
};

}  // namespace trackwave::vtsdm::detail
