// SPDX-License-Identifier: GPL-3.0-or-later
#include "recorder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "trackwave/core/units.hpp"

namespace trackwave::vtsdm::detail {

double MaxQOverP(const CreepModel& creep, const VectorRef& q, const VectorRef& v, double speed_ms,
                 const std::array<double, kWheels>& loads) {
  double worst = 0;
  for (int w = 0; w < kWheelsets; ++w) {
    const int o = BodyOffset(3 + w);
    const double lateral = creep.f22_n * std::abs(v(o) / speed_ms - q(o + 3));
    for (int side = 0; side < 2; ++side) {
      const double p = loads[2 * w + side];
      if (p > 0) worst = std::max(worst, lateral / p);
    }
  }
  return worst;
}

Recorder::Recorder(const VehicleModel& m, const RunSpec& spec, const SimulationOptions& o, const CreepModel& creep,
                   const Eigen::VectorXd& q_static)
    : m_(m), spec_(spec), o_(o), creep_(creep), q_static_(q_static),
      record_every_(std::max<long long>(1, std::llround(o.record_every_s / o.newmark.dt_s))) {
  r_.max_carbody_acc_window_start_m = spec.window_start_m;
  r_.max_carbody_acc_window_end_m = spec.window_end_m;
  r_.min_wheel_load_n = std::numeric_limits<double>::infinity();
  for (const auto& s : o.sensors) sensors_.push_back(m.CarbodyPoint(s.x_m, s.y_m, s.z_m));
}

void Recorder::Step(long long step, long long total_steps, double t, double lead, bool converged,
                    const VectorRef& q, const VectorRef& v, const VectorRef& a,
                    const std::array<double, kWheels>& loads, double rail_deflection_m) {
  ++r_.steps;
  if (!converged) ++r_.not_converged_steps;
  const double p0 = m_.static_wheel_load_n;
  const double pmin = *std::min_element(loads.begin(), loads.end());
  const double pmax = *std::max_element(loads.begin(), loads.end());
  r_.min_wheel_load_n = std::min(r_.min_wheel_load_n, pmin);
  const double unloading = (p0 - pmin) / p0;
  r_.max_unloading_ratio = std::max(r_.max_unloading_ratio, unloading);
  const double q_over_p = MaxQOverP(creep_, q, v, o_.speed_ms, loads);
  r_.max_q_over_p = std::max(r_.max_q_over_p, q_over_p);
  r_.max_rail_deflection_m = std::max(r_.max_rail_deflection_m, rail_deflection_m);
  // Wheel lift: the Hertz contact of some wheel open over this step (docs/model.md, "Wheel lift").
  const int lifted = static_cast<int>(std::count_if(loads.begin(), loads.end(), [](double p) { return !(p > 0); }));
  if (lifted > 0) {
    if (std::isnan(r_.wheel_lift_first_lead_m)) r_.wheel_lift_first_lead_m = lead;
    r_.wheel_lift_s += o_.newmark.dt_s;
  }
  // Range of validity (docs/model.md): each wheelset's lateral displacement relative to the
  // track's alignment at its own position must stay within the flange clearance. A non-finite
  // state is outside too (the comparison is written so that NaN fails it).
  for (int w = 0; w < kWheelsets; ++w) {
    const double x = lead - (m_.wheelset_x_m[0] - m_.wheelset_x_m[w]);
    const double u = std::abs(q(BodyOffset(3 + w)) - (spec_.align ? spec_.align(x) : 0.0));
    if (u > r_.max_wheelset_lateral_m || std::isnan(u)) r_.max_wheelset_lateral_m = u;
    if (outside_.wheelset < 0 && !(u <= m_.params.flange_clearance_m)) outside_ = {w, t, lead, u};
  }
  if (lead >= spec_.window_start_m && lead <= spec_.window_end_m)
    r_.max_carbody_acc_ms2 = std::max(r_.max_carbody_acc_ms2, std::abs(spec_.lateral ? a(0) : a(1)));
  if (step % record_every_ == 0 || step == total_steps) {
    SimulationSample& s = sample_;
    s.time_s = t;
    s.lead_position_m = lead;
    s.carbody_acc_z_ms2 = a(1);
    s.carbody_acc_y_ms2 = a(0);
    s.min_wheel_load_n = pmin;
    s.max_wheel_load_n = pmax;
    s.max_q_over_p = q_over_p;
    s.max_unloading_ratio = unloading;
    s.wheels_lifted = lifted;
    s.bogie1_z_m = q(6) - q_static_(6);
    s.wheelset1_z_m = q(16) - q_static_(16);
    s.rail_deflection_m = rail_deflection_m;
    s.sensor_acc_z_ms2.clear();
    s.sensor_acc_y_ms2.clear();
    for (const auto& j : sensors_) {
      s.sensor_acc_z_ms2.push_back(j.row(2).dot(a));
      s.sensor_acc_y_ms2.push_back(j.row(1).dot(a));
    }
    if (o_.on_sample) o_.on_sample(s);
    else r_.history.push_back(s);
  }
}

SimulationResult Recorder::Finish(long long window_shifts) {
  r_.window_shifts = window_shifts;
  std::string not_converged;
  if (r_.not_converged_steps > 0)
    not_converged = fmt::format("{} of {} steps did not converge within {} Newton iterations", r_.not_converged_steps,
                                r_.steps, o_.newmark.max_iterations);
  // Leaving the model's range is the cause when both happen (a hunting wheelset grows until
  // Newton fails); it is reported first.
  if (outside_.wheelset >= 0) {
    r_.status = RunStatus::kOutsideModel;
    r_.message = fmt::format(
        "wheelset {} moved {:.1f} mm laterally relative to the track at t = {:.3f} s (leading wheelset at {:.1f} m), "
        "beyond the flange clearance of {:.1f} mm: its flange would run against the rail, and the model has no flange "
        "contact, so the run is not valid from there on",
        outside_.wheelset + 1, units::MToMm(outside_.lateral_m), outside_.t_s, outside_.lead_m,
        units::MToMm(m_.params.flange_clearance_m));
    if (!not_converged.empty()) r_.message += "; then " + not_converged;
  } else if (!not_converged.empty()) {
    r_.status = RunStatus::kNotConverged;
    r_.message = not_converged;
  }
  return std::move(r_);
}

}  // namespace trackwave::vtsdm::detail
