// SPDX-License-Identifier: GPL-3.0-or-later
// The time engine over a prepared track input (response_model.hpp): the rails between samples
// by a natural cubic spline (C2: no kinks, no curvature steps), the full nonlinear model run by
// the rigid or flexible stepper, the outputs resampled onto the input's grid at the carbody
// centre.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "engines.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/vtsdm/response_model.hpp"

namespace trackwave::vtsdm {

namespace {

// Natural cubic spline through uniformly spaced samples y_k at u = k h; zero outside.
class UniformSpline {
 public:
  UniformSpline(const std::vector<double>& y, double h) : y_(y), h_(h), m_(y.size(), 0.0) {
    const std::size_t n = y.size();
    if (n < 3) return;
    // Second derivatives: m_{k-1} + 4 m_k + m_{k+1} = 6 (y_{k-1} - 2 y_k + y_{k+1}) / h^2, m_0 = m_{n-1} = 0
    // (Thomas algorithm).
    std::vector<double> c(n, 0.0), d(n, 0.0);
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const double rhs = 6 * (y[k - 1] - 2 * y[k] + y[k + 1]) / (h * h);
      const double denom = 4 - (k > 1 ? c[k - 1] : 0.0);
      c[k] = 1 / denom;
      d[k] = (rhs - (k > 1 ? d[k - 1] : 0.0)) / denom;
    }
    for (std::size_t k = n - 2; k >= 1; --k) {
      m_[k] = d[k] - c[k] * m_[k + 1];
      if (k == 1) break;
    }
  }
  double operator()(double u) const {
    const std::size_t n = y_.size();
    if (n == 0 || u < 0 || u > h_ * static_cast<double>(n - 1)) return 0.0;
    const auto k = std::min(static_cast<std::size_t>(u / h_), n - 2);
    const double t = u / h_ - static_cast<double>(k), s = 1 - t;
    return s * y_[k] + t * y_[k + 1] + h_ * h_ / 6 * ((s * s * s - s) * m_[k] + (t * t * t - t) * m_[k + 1]);
  }

 private:
  const std::vector<double>& y_;
  double h_;
  std::vector<double> m_;
};

}  // namespace

std::string RailInput::Validate() const {
  if (!(spacing_m > 0)) return fmt::format("spacing {} m: expected > 0", spacing_m);
  if (left_m.size() < 4) return fmt::format("{} samples: expected at least 4", left_m.size());
  if (right_m.size() != left_m.size() || (!lateral_m.empty() && lateral_m.size() != left_m.size()))
    return "the left, right and lateral inputs differ in length";
  for (const auto* v : {&left_m, &right_m, &lateral_m})
    for (std::size_t i = 0; i < v->size(); ++i)
      if (!std::isfinite((*v)[i])) return fmt::format("sample {} is not finite (bridge masked samples first)", i);
  return {};
}

ResponseSeries SimulateTrackInput(const AssembledVehicle& vehicle, const RailInput& in, const SimulationOptions& options) {
  if (auto why = in.Validate(); !why.empty()) throw ConfigError("track input: " + why);
  const VehicleModel& m = vehicle.model();
  const double h = in.spacing_m;
  const std::size_t n = in.size();
  const double x_lead = m.wheelset_x_m[0];  // leading wheelset ahead of the carbody centre
  const double xb = 0.5 * m.params.bogie_spacing_m;
  auto left = std::make_shared<UniformSpline>(in.left_m, h);
  auto right = std::make_shared<UniformSpline>(in.right_m, h);
  detail::RunSpec spec;
  spec.rail = [left, right](double u, double& l, double& r) {
    l = (*left)(u);
    r = (*right)(u);
  };
  if (!in.lateral_m.empty()) {
    auto lat = std::make_shared<UniformSpline>(in.lateral_m, h);
    spec.align = [lat](double u) { return (*lat)(u); };
  }
  spec.lateral = false;
  spec.lead_start_m = -options.lead_in_m;  // every wheel on the zero input before u = 0
  spec.lead_end_m = h * static_cast<double>(n - 1) + x_lead + 0.5 * h;
  spec.window_start_m = spec.lead_start_m;
  spec.window_end_m = spec.lead_end_m;

  ResponseSeries out;
  for (auto* v : {&out.acc_z[0], &out.acc_z[1], &out.acc_z[2], &out.acc_y[0], &out.acc_y[1], &out.acc_y[2],
                  &out.unloading_ratio, &out.q_over_p, &out.min_wheel_load_n, &out.rail_deflection_m})
    v->assign(n, 0.0);
  out.wheel_lift_s.assign(n, 0.0);
  double lift_pending_s = 0;  // wheel lift since the last grid point was passed
  // Resampled on the fly: between two recorded steps (u0, s0) and (u1, s1), every grid point
  // k h in (u0, u1] gets the linear interpolation.
  constexpr int kFields = 10;
  auto fields = [](const SimulationSample& s, std::array<double, kFields>& f) {
    f = {s.carbody_acc_z_ms2, s.sensor_acc_z_ms2[0], s.sensor_acc_z_ms2[1], s.carbody_acc_y_ms2,
         s.sensor_acc_y_ms2[0], s.sensor_acc_y_ms2[1], s.max_unloading_ratio, s.max_q_over_p, s.min_wheel_load_n,
         s.rail_deflection_m};
  };
  std::array<double, kFields> prev{}, cur{};
  double u_prev = spec.lead_start_m - x_lead;
  std::size_t next = 0;
  bool have_prev = false;
  SimulationOptions o = options;
  o.sensors = {{"bogie 1", xb, 0, 0}, {"bogie 2", -xb, 0, 0}};
  o.record_every_s = o.newmark.dt_s;
  o.on_sample = [&](const SimulationSample& s) {
    const double u = s.lead_position_m - x_lead;
    fields(s, cur);
    if (s.wheels_lifted > 0) lift_pending_s += o.newmark.dt_s;
    if (!have_prev) {
      prev = cur;
      u_prev = u;
      have_prev = true;
    }
    while (next < n && h * static_cast<double>(next) <= u) {
      const double uk = h * static_cast<double>(next);
      const double w = u > u_prev ? std::clamp((uk - u_prev) / (u - u_prev), 0.0, 1.0) : 1.0;
      std::array<std::vector<double>*, kFields> dst = {&out.acc_z[0], &out.acc_z[1], &out.acc_z[2],
                                                       &out.acc_y[0], &out.acc_y[1], &out.acc_y[2],
                                                       &out.unloading_ratio, &out.q_over_p,
                                                       &out.min_wheel_load_n, &out.rail_deflection_m};
      for (int f = 0; f < kFields; ++f) (*dst[f])[next] = prev[f] + w * (cur[f] - prev[f]);
      out.wheel_lift_s[next] = lift_pending_s;  // counted whole, not sampled: a lift between grid points is kept
      lift_pending_s = 0;
      ++next;
    }
    prev = cur;
    u_prev = u;
  };
  const SimulationResult r = detail::Run(m, spec, o);
  out.status = r.status;
  out.message = r.message;
  out.steps = r.steps;
  out.not_converged_steps = r.not_converged_steps;
  return out;
}

}  // namespace trackwave::vtsdm
