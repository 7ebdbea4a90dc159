// SPDX-License-Identifier: GPL-3.0-or-later
#include "flexible_stepper.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engines.hpp"
#include "trackwave/core/error.hpp"

namespace trackwave::vtsdm::detail {

namespace {

// The windows of a run: copies of the prepared ones (sharing their factorisation), or new.
TrackWindow Window(const SimulationOptions& o, TrackWindow::Plane plane) {
  if (!o.prepared_track) return TrackWindow(o.track, o.newmark, plane);
  const TrackWindow& w = plane == TrackWindow::Plane::kVertical ? o.prepared_track->vertical : o.prepared_track->lateral;
  if (!w.Matches(o.track, o.newmark, plane))
    throw ConfigError("simulation: the prepared track was built for other track parameters or another time step");
  return w;
}

}  // namespace

FlexibleTrackStepper::FlexibleTrackStepper(const VehicleModel& m, const CreepModel& creep, const SimulationOptions& o,
                                           double lead_m)
    : m_(m), creep_(creep), vertical_(Window(o, TrackWindow::Plane::kVertical)),
      lateral_(Window(o, TrackWindow::Plane::kLateral)),
      vehicle_(m, creep, o.speed_ms, o.newmark, VehicleStepper::Contact::kCreep), margin_m_(o.window_margin_m) {
  const double slab = o.track.SlabLength(), window = vertical_.length_m(), margin = margin_m_;
  const double span = m.wheelset_x_m[0] - m.wheelset_x_m[kWheelsets - 1];
  if (window < span + 2 * margin + slab)
    throw ConfigError(fmt::format("track window of {:.1f} m is too short for a {:.1f} m vehicle with {:g} m margins and "
                                  "{:.2f} m segments: set {} to at least {}", window, span, margin, slab,
                                  o.track.type == TrackType::kBallasted ? "mesh.window_segments" : "mesh.window_slabs",
                                  static_cast<int>(std::ceil((span + 2 * margin + slab) / slab - 1e-9))));
  const double start = std::ceil((lead_m + margin - window) / slab) * slab;
  vertical_.SetStart(start);
  lateral_.SetStart(start);
  rail_height_.setZero();
  external_.setZero();

  // Static equilibrium on the level track (no excitation before the start), from the rigid one.
  RigidTrackSystem level(m, [](double, double& l, double& r) { l = r = 0; }, o.speed_ms, lead_m);
  vehicle_.SetState(StaticEquilibrium(m, level), VehicleVector::Zero(), VehicleVector::Zero());
  PointsAt(lead_m);
  RailMatrix cs;
  Compliance(false, cs);
  if (!vehicle_.SolveStatic(cs, 100))
    throw NumericalError("static equilibrium on the flexible track did not converge in 100 Newton iterations");
  const auto& p = vehicle_.wheel_loads();
  vertical_.SolveStatic(std::vector<TrackWindow::Point>(pv_.begin(), pv_.end()), std::vector<double>(p.begin(), p.end()));
  rails_.rigid = false;
}

double FlexibleTrackStepper::WheelX(double lead_m, int wheel) const {
  return lead_m - (m_.wheelset_x_m[0] - m_.wheelset_x_m[wheel / 2]);
}

void FlexibleTrackStepper::PointsAt(double lead_m) {
  for (int j = 0; j < kWheels; ++j) {
    pv_[j] = vertical_.At(WheelX(lead_m, j), j % 2);
    pl_[j] = lateral_.At(WheelX(lead_m, j), j % 2);
  }
}

void FlexibleTrackStepper::Compliance(bool dynamic, RailMatrix& c) const {
  // Symmetric (Maxwell-Betti); laterally the rails are independent beams, so a wheel's load does
  // not move the other rail.
  c.setZero();
  for (int j = 0; j < kWheels; ++j)
    for (int i = 0; i <= j; ++i) {
      c(j, i) = c(i, j) = dynamic ? vertical_.DynamicCompliance(pv_[j], pv_[i]) : vertical_.StaticCompliance(pv_[j], pv_[i]);
      if (i % 2 == j % 2)
        c(kWheels + j, kWheels + i) = c(kWheels + i, kWheels + j) =
            dynamic ? lateral_.DynamicCompliance(pl_[j], pl_[i]) : lateral_.StaticCompliance(pl_[j], pl_[i]);
    }
}

bool FlexibleTrackStepper::Step(double lead_m, const RunSpec& spec) {
  while (lead_m > vertical_.start_m() + vertical_.length_m() - margin_m_) {
    vertical_.Shift();
    lateral_.Shift();
    ++shifts_;
  }
  vertical_.Predict();
  lateral_.Predict();
  PointsAt(lead_m);
  for (int j = 0; j < kWheels; ++j) {
    rails_.predicted(j) = vertical_.PredictedDeflection(pv_[j]);
    rails_.predicted(kWheels + j) = lateral_.PredictedDeflection(pl_[j]);
    rails_.lateral_velocity_offset(j) = lateral_.VelocityAffine(pl_[j]).second;
    double l = 0, r = 0;
    spec.rail(WheelX(lead_m, j), l, r);
    rail_height_(j) = j % 2 == 0 ? l : r;
  }
  Compliance(true, rails_.compliance);
  external_.setZero();
  if (spec.align)
    for (int w = 0; w < kWheelsets; ++w) external_ += creep_.alignment_input[w] * spec.align(WheelX(lead_m, 2 * w));
  const bool converged = vehicle_.Step(rail_height_, external_, rails_);
  vertical_.Correct(pv_.data(), vehicle_.wheel_loads().data(), kWheels);
  lateral_.Correct(pl_.data(), vehicle_.lateral_rail_forces().data(), kWheels);  // Correct() takes loads in -y
  return converged;
}

double FlexibleTrackStepper::max_rail_deflection_m() const {
  double down = 0;
  for (int j = 0; j < kWheels; ++j) down = std::max(down, -vehicle_.rail_vertical(j));
  return down;
}

SimulationResult RunFlexible(const VehicleModel& m, const RunSpec& spec, const SimulationOptions& o) {
  const CreepModel creep = LinearCreep(m, o.speed_ms);
  const double lead0 = spec.lead_start_m;
  FlexibleTrackStepper stepper(m, creep, o, lead0);
  Recorder rec(m, spec, o, creep, stepper.vehicle().q());
  const auto total_steps = static_cast<long long>(std::ceil((spec.lead_end_m - lead0) / o.speed_ms / o.newmark.dt_s));
  for (long long step = 1; step <= total_steps; ++step) {
    const double t = static_cast<double>(step) * o.newmark.dt_s;
    const double lead = lead0 + o.speed_ms * t;
    const bool converged = stepper.Step(lead, spec);
    const auto& v = stepper.vehicle();
    rec.Step(step, total_steps, t, lead, converged, v.q(), v.v(), v.a(), v.wheel_loads(), stepper.max_rail_deflection_m());
  }
  return rec.Finish(stepper.window_shifts());
}

}  // namespace trackwave::vtsdm::detail

namespace trackwave::vtsdm {

std::shared_ptr<const PreparedTrack> PrepareTrack(const TrackParameters& track, const NewmarkOptions& newmark) {
  return std::make_shared<const PreparedTrack>(
      PreparedTrack{TrackWindow(track, newmark), TrackWindow(track, newmark, TrackWindow::Plane::kLateral)});
}

}  // namespace trackwave::vtsdm
