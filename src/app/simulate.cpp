// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/app/simulate.hpp"

#include <fmt/format.h>

#include <utility>

#include "trackwave/vtsdm/frequency_response.hpp"

namespace trackwave::app {

std::vector<vtsdm::CarbodyPoint> AboveBogieSensors(const vtsdm::VehicleParameters& vehicle) {
  const double lb = vehicle.bogie_spacing_m / 2;  // [m]
  return {{"above_bogie_1", +lb, 0, 0}, {"above_bogie_2", -lb, 0, 0}};
}

std::optional<std::string> ShortSineWarning(const vtsdm::VehicleParameters& vehicle, const vtsdm::SineExcitation& sine,
                                            double steady_acc_ms2, double simulated_acc_ms2) {
  const double length_m = vehicle.bogie_spacing_m + vehicle.wheelset_spacing_m;
  const double before_window_m = (sine.waves - 3) * sine.wavelength_m;
  if (before_window_m >= length_m) return std::nullopt;
  return fmt::format(
      "short sine: the {} waves before the a_max window cover {:.0f} m, less than the vehicle's {:.1f} m wheelbase, so "
      "the window holds the entry transient; steady state (rigid track, linearised) {:.4f} m/s^2 against {:.4f} ({:+.0f} %)",
      sine.waves - 3, before_window_m, length_m, steady_acc_ms2, simulated_acc_ms2,
      steady_acc_ms2 > 0 ? 100 * (simulated_acc_ms2 / steady_acc_ms2 - 1) : 0.0);
}

SineRun SimulateSineRun(const vtsdm::VehicleParameters& vehicle, SineRequest request) {
  auto& so = request.options;
  const auto& sine = request.excitation;
  so.sensors = AboveBogieSensors(vehicle);
  if (!so.on_sample) so.on_sample = [](const vtsdm::SimulationSample&) {};
  SineRun run;
  const vtsdm::AssembledVehicle assembled(vehicle);  // once for the run and its steady check
  run.result = vtsdm::SimulateSine(assembled, sine, so);
  const double per_amplitude =  // [m/s^2 per m]
      sine.direction == vtsdm::Direction::kLateral
          ? vtsdm::LateralAccelerationPerAmplitude(assembled, so.speed_ms, sine.wavelength_m)
          : vtsdm::VerticalAccelerationPerAmplitude(assembled, so.speed_ms, sine.wavelength_m);
  run.steady_acc_ms2 = sine.amplitude_m * per_amplitude;
  if (auto w = ShortSineWarning(vehicle, sine, run.steady_acc_ms2, run.result.max_carbody_acc_ms2))
    run.warnings.push_back(std::move(*w));
  run.run_from_m = -so.lead_in_m;
  run.run_to_m = sine.waves * sine.wavelength_m;
  return run;
}

CombinedStatus CombineSegmentStatus(const std::vector<response::SegmentRun>& segments) {
  long long outside = 0, not_converged = 0;
  for (const auto& s : segments) {
    outside += s.status == vtsdm::RunStatus::kOutsideModel;
    not_converged += s.status == vtsdm::RunStatus::kNotConverged;
  }
  CombinedStatus c;
  c.status = outside ? vtsdm::RunStatus::kOutsideModel
             : not_converged ? vtsdm::RunStatus::kNotConverged
                             : vtsdm::RunStatus::kOk;
  if (outside)
    c.message = fmt::format("{} of {} segments left the model's range of validity (outside_model)", outside,
                            segments.size());
  if (not_converged)
    c.message += fmt::format("{}{} of {} segments did not converge", c.message.empty() ? "" : "; ", not_converged,
                             segments.size());
  return c;
}

const response::Peak& PeakOf(const response::SegmentRun& s, Maximum m) {
  switch (m) {
    case Maximum::kAccZ: return s.acc_z[0];
    case Maximum::kAccY: return s.acc_y[0];
    case Maximum::kUnloadingRatio: return s.unloading_ratio;
    case Maximum::kQOverP: return s.q_over_p;
    case Maximum::kMinWheelLoad: return s.min_wheel_load_n;
    case Maximum::kRailDeflection: return s.rail_deflection_m;
  }
  return s.acc_z[0];
}

WorstSegments SelectWorstSegments(const response::MeasuredSimulation& run) {
  WorstSegments w;
  for (std::size_t i = 0; i < run.segments.size(); ++i) {
    const auto& s = run.segments[i];
    if (!vtsdm::Usable(s.status)) continue;  // the run-wide maxima are over the segments that converged
    w.wheel_lift_s += s.wheel_lift_s;
    w.any_usable = true;
    for (std::size_t q = 0; q < kMaxima; ++q) {
      const auto m = static_cast<Maximum>(q);
      // The smallest wheel load is the worst; every other quantity, the largest. The first
      // segment wins a tie.
      const double sign = m == Maximum::kMinWheelLoad ? -1 : 1;
      auto& best = w.segment[q];
      if (!best || sign * PeakOf(s, m).value > sign * PeakOf(run.segments[*best], m).value) best = i;
    }
  }
  return w;
}

MeasuredRun SimulateMeasuredRun(const vtsdm::VehicleParameters& vehicle, const TrackRecord& record,
                                const MeasuredRequest& request) {
  MeasuredRun run;
  run.simulation = response::SimulateRecord(vehicle, record, request.input, request.options);
  run.status = CombineSegmentStatus(run.simulation.segments);
  run.worst = SelectWorstSegments(run.simulation);
  run.sections = response::SimulatedSections(run.simulation, request.section_m, request.min_valid_fraction);
  return run;
}

}  // namespace trackwave::app
