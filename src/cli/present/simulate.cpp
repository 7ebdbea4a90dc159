// SPDX-License-Identifier: GPL-3.0-or-later
#include "present/simulate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "present/csv.hpp"
#include "present/json.hpp"
#include "present/numbers.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/response/input.hpp"

namespace trackwave::cli {

namespace {

using units::MToMm;
using app::Maximum;
using present::Fixed;

// A run that did not converge has no meaningful maxima (they can reach 1e19): null.
nlohmann::json PeakJson(const response::Peak& p, bool ok, double scale = 1) {
  if (!ok || !std::isfinite(p.value)) return nullptr;  // not usable, or not computed (Q/P without alignment)
  return {{"value", p.value * scale}, {"chainage_m", p.chainage_m}};
}

nlohmann::json SegmentJson(const response::SegmentRun& s, bool has_lateral) {
  const bool ok = vtsdm::Usable(s.status);
  auto lateral = [&](const response::Peak& p) { return has_lateral ? PeakJson(p, ok) : nlohmann::json(nullptr); };
  return {{"segment", s.segment_index + 1},
          {"from_m", s.from_m},
          {"to_m", s.to_m},
          {"samples", s.samples},
          {"bridged_samples", s.bridged_samples},
          {"bridged_samples_in_window", s.bridged_in_window},
          {"lead_in_m", s.lead_in_m},
          {"settle_m", s.settle_m},
          {"window", {{"from_m", s.window_from_m}, {"to_m", s.window_to_m}, {"from_s", s.window_from_s},
                      {"to_s", s.window_to_s}, {"excludes", "lead-in, settling length and lead-out"},
                      {"position", "carbody centre"}}},
          {"status", ToString(s.status)},
          {"message", s.message},
          {"steps", s.steps},
          {"not_converged_steps", s.not_converged_steps},
          {"max_acc_z_ms2", PeakJson(s.acc_z[0], ok)},
          {"max_acc_z_above_bogie_1_ms2", PeakJson(s.acc_z[1], ok)},
          {"max_acc_z_above_bogie_2_ms2", PeakJson(s.acc_z[2], ok)},
          {"max_acc_y_ms2", lateral(s.acc_y[0])},
          {"max_acc_y_above_bogie_1_ms2", lateral(s.acc_y[1])},
          {"max_acc_y_above_bogie_2_ms2", lateral(s.acc_y[2])},
          {"max_unloading_ratio", PeakJson(s.unloading_ratio, ok)},
          {"max_q_over_p", PeakJson(s.q_over_p, ok)},
          {"min_wheel_load_kn", PeakJson(s.min_wheel_load_n, ok, 1e-3)},
          {"max_rail_deflection_mm", PeakJson(s.rail_deflection_m, ok, 1e3)},
          {"wheel_lift_s", ok ? nlohmann::json(s.wheel_lift_s) : nlohmann::json()},
          {"wheel_lift_first_m", ok && s.wheel_lift_s > 0 ? nlohmann::json(s.wheel_lift_first_m) : nlohmann::json()}};
}

// A run-wide maximum with the segment and window it was taken over (null if no segment
// converged, or for a lateral quantity without a lateral input).
nlohmann::json MaximumJson(const app::MeasuredRun& run, Maximum m, double scale) {
  const auto& index = run.worst[m];
  const bool lateral = m == Maximum::kAccY || m == Maximum::kQOverP;
  if (!index || (lateral && !run.simulation.has_lateral)) return nullptr;
  const auto& s = run.simulation.segments[*index];
  const response::Peak& x = app::PeakOf(s, m);
  return {{"value", x.value * scale},
          {"segment", s.segment_index + 1},
          {"chainage_m", x.chainage_m},
          {"window_m", {s.window_from_m, s.window_to_m}},
          {"window_s", {s.window_from_s, s.window_to_s}}};
}

nlohmann::json MeasuredJson(const app::MeasuredRun& run) {
  const auto& m = run.simulation;
  nlohmann::json segs = nlohmann::json::array();
  for (const auto& s : m.segments) segs.push_back(SegmentJson(s, m.has_lateral));
  const nlohmann::json az = MaximumJson(run, Maximum::kAccZ, 1), ay = MaximumJson(run, Maximum::kAccY, 1),
                       un = MaximumJson(run, Maximum::kUnloadingRatio, 1), qp = MaximumJson(run, Maximum::kQOverP, 1),
                       wl = MaximumJson(run, Maximum::kMinWheelLoad, 1e-3),
                       rd = MaximumJson(run, Maximum::kRailDeflection, 1e3);
  auto value = [](const nlohmann::json& w) { return w.is_null() ? w : w["value"]; };
  nlohmann::json maxima{{"max_acc_z_ms2", az},          {"max_acc_y_ms2", ay},     {"max_unloading_ratio", un},
                        {"max_q_over_p", qp},           {"min_wheel_load_kn", wl}, {"max_rail_deflection_mm", rd}};
  return {{"status", ToString(run.status.status)},
          {"message", run.status.message},
          {"warnings", m.warnings},
          {"band_m", {m.band.min_wavelength_m, m.band.max_wavelength_m}},
          {"wheel_band_m", {m.wheel_band.min_wavelength_m, m.wheel_band.max_wavelength_m}},
          {"travel", ToString(m.travel)},
          {"max_carbody_acc_ms2", value(az)},
          {"max_carbody_acc_y_ms2", value(ay)},
          {"max_unloading_ratio", value(un)},
          {"max_q_over_p", value(qp)},
          {"min_wheel_load_kn", value(wl)},
          {"max_rail_deflection_mm", value(rd)},
          {"wheel_lift_s", run.worst.any_usable ? nlohmann::json(run.worst.wheel_lift_s) : nlohmann::json()},
          {"maxima", maxima},
          {"maxima_window", "each segment's samples from the end of its lead-in and settling length to the start "
                            "of its lead-out (position of the carbody centre); the lead-in, settling length and "
                            "lead-out are excluded"},
          {"settling", {{"time_s", m.settling.time_s}, {"mode", m.settling.mode},
                        {"frequency_hz", m.settling.frequency_hz}, {"damping_ratio", m.settling.damping_ratio},
                        {"tolerance", response::kSettleTolerance}}},
          {"segments", segs}};
}

// Per section: the values analyze --vehicle gives the same section (null where not computed, or
// where the segment's run is not usable).
nlohmann::json SectionsJson(const std::vector<response::SimulatedSection>& sections) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& x : sections) {
    const bool ok = vtsdm::Usable(x.status);
    auto v = [ok](double value, double scale = 1) { return ok ? present::Num(value * scale) : nlohmann::json(); };
    out.push_back({{"section_start_m", x.section_start_m},
                   {"section_end_m", x.section_end_m},
                   {"segment", x.segment_index + 1},
                   {"valid_fraction", x.valid_fraction},
                   {"status", ToString(x.status)},
                   {"max_acc_z_ms2", v(x.acc_z.value)},
                   {"max_acc_z_chainage_m", v(x.acc_z.chainage_m)},
                   {"max_acc_y_ms2", v(x.acc_y.value)},
                   {"max_unloading_ratio", v(x.unloading_ratio.value)},
                   {"max_q_over_p", v(x.q_over_p.value)},
                   {"min_wheel_load_kn", v(x.min_wheel_load_n.value, 1e-3)},
                   {"max_rail_deflection_mm", v(x.rail_deflection_m.value, 1e3)},
                   {"wheel_lift_s", v(x.wheel_lift_s)}});
  }
  return out;
}

void PresentSegmentLine(const response::SegmentRun& s, bool has_lateral, std::ostream& out) {
  out << fmt::format("  segment {} ({:.1f}-{:.1f} m, window {:.1f}-{:.1f} m, {} bridged): ", s.segment_index + 1,
                     s.from_m, s.to_m, s.window_from_m, s.window_to_m, s.bridged_in_window);
  if (!vtsdm::Usable(s.status)) {
    out << "maxima - (" << ToString(s.status) << ")\n";  // a diverged run's values mean nothing
  } else {
    out << fmt::format("max carbody acceleration {:.4f} m/s^2 at {:.1f} m", s.acc_z[0].value, s.acc_z[0].chainage_m);
    if (has_lateral) out << fmt::format(", lateral {:.4f} at {:.1f} m", s.acc_y[0].value, s.acc_y[0].chainage_m);
    out << fmt::format("; max unloading ratio {:.3f}; max Q/P {}; min wheel load {:.1f} kN; max rail deflection {:.3f} mm",
                       s.unloading_ratio.value,
                       std::isfinite(s.q_over_p.value) ? fmt::format("{:.3f}", s.q_over_p.value) : "-",
                       s.min_wheel_load_n.value * 1e-3, MToMm(s.rail_deflection_m.value));
    if (s.wheel_lift_s > 0)
      out << fmt::format("; wheel lift {:.1f} ms from {:.1f} m", 1e3 * s.wheel_lift_s, s.wheel_lift_first_m);
    out << "; " << ToString(s.status) << "\n";
  }
  if (!s.message.empty()) out << "    " << s.message << "\n";
}

void PresentMeasuredTable(const app::MeasuredRun& run, const SimulateLabels& labels, const std::string& source,
                          std::ostream& out) {
  const auto& m = run.simulation;
  out << fmt::format("{} at {:g} km/h on {} track over {} ({:g}-{:g} m band, wheel-rail outputs {:g}-{:g} m, "
                     "travel {}; excluded: lead-in and lead-out {:g} m, {:.0f} m after the lead-in for the {} "
                     "to build up): status {}\n",
                     labels.vehicle, labels.speed_kmh, labels.track, source, m.band.min_wavelength_m,
                     m.band.max_wavelength_m, m.wheel_band.min_wavelength_m, m.wheel_band.max_wavelength_m,
                     ToString(m.travel), m.segments.front().lead_in_m, m.segments.front().settle_m, m.settling.mode,
                     ToString(run.status.status));
  for (const auto& s : m.segments) PresentSegmentLine(s, m.has_lateral, out);
}

nlohmann::json SineJson(const app::SineRun& run, const SimulateLabels& labels, const nlohmann::json& input) {
  const auto& r = run.result;
  // A run that did not converge has no meaningful maxima (they reach 1e19): null.
  const bool ok = vtsdm::Usable(r.status);
  auto num = [ok](double v) { return ok ? nlohmann::json(v) : nlohmann::json(nullptr); };
  const nlohmann::json window{r.max_carbody_acc_window_start_m, r.max_carbody_acc_window_end_m};
  return {{"status", ToString(r.status)},
          {"steady_state_carbody_acc_ms2", run.steady_acc_ms2},
          {"warnings", run.warnings},
          {"message", r.message},
          {"vehicle", labels.vehicle},
          {"track", labels.track},
          {"speed_kmh", labels.speed_kmh},
          {"input", input},
          {"inputs", labels.inputs},
          {"band_m", nullptr},
          {"max_carbody_acc_ms2", num(r.max_carbody_acc_ms2)},
          {"max_carbody_acc_window_m", window},
          {"max_q_over_p", num(r.max_q_over_p)},
          {"max_unloading_ratio", num(r.max_unloading_ratio)},
          {"min_wheel_load_kn", num(r.min_wheel_load_n * 1e-3)},
          {"max_rail_deflection_mm", num(MToMm(r.max_rail_deflection_m))},
          {"max_wheelset_lateral_mm", MToMm(r.max_wheelset_lateral_m)},
          {"wheel_lift_s", num(r.wheel_lift_s)},
          {"wheel_lift_first_lead_m", ok && r.wheel_lift_s > 0 ? nlohmann::json(r.wheel_lift_first_lead_m) : nlohmann::json()},
          {"maxima_window",
           {{"max_carbody_acc_ms2",
             {{"lead_wheelset_m", window},
              {"basis", "the last 3 waves before the leading wheelset leaves the sine (steady state; the entry "
                        "transient is excluded)"}}},
            {"wheel_and_rail",
             {{"lead_wheelset_m", {run.run_from_m, run.run_to_m}},
              {"basis", "the whole run: the vehicle starts in static equilibrium on level rails, so there is no "
                        "lead-in transient to exclude"}}}}},
          {"steps", r.steps},
          {"window_shifts", r.window_shifts},
          {"not_converged_steps", r.not_converged_steps}};
}

void PresentSineTable(const app::SineRun& run, const SimulateLabels& labels, std::ostream& out) {
  const auto& r = run.result;
  if (vtsdm::Usable(r.status))
    out << fmt::format("{} at {:g} km/h on {} track: status {}; max carbody acceleration {:.4f} m/s^2 (lead "
                       "wheelset {:.1f}-{:.1f} m); max unloading ratio {:.3f}; min wheel load {:.1f} kN; max rail "
                       "deflection {:.3f} mm (whole run){}; {} steps\n",
                       labels.vehicle, labels.speed_kmh, labels.track, ToString(r.status), r.max_carbody_acc_ms2,
                       r.max_carbody_acc_window_start_m, r.max_carbody_acc_window_end_m, r.max_unloading_ratio,
                       r.min_wheel_load_n * 1e-3, MToMm(r.max_rail_deflection_m),
                       r.wheel_lift_s > 0 ? fmt::format("; wheel lift {:.1f} ms from lead wheelset {:.1f} m",
                                                        1e3 * r.wheel_lift_s, r.wheel_lift_first_lead_m)
                                          : std::string(),
                       r.steps);
  else
    out << fmt::format("{} at {:g} km/h on {} track: status {}; maxima -; {} steps\n", labels.vehicle, labels.speed_kmh,
                       labels.track, ToString(r.status), r.steps);
  if (!r.message.empty()) out << "  " << r.message << "\n";
  out << fmt::format("  steady state (rigid track, linearised): {:.4f} m/s^2\n", run.steady_acc_ms2);
}

}  // namespace

void WriteSineHistoryHeader(std::ostream& out) {
  present::CsvWriter(out).Row({"time_s", "lead_position_m", "carbody_acc_z_ms2", "carbody_acc_y_ms2",
                               "acc_z_above_bogie_1_ms2", "acc_z_above_bogie_2_ms2", "min_wheel_load_kn",
                               "max_wheel_load_kn", "max_q_over_p", "max_unloading_ratio", "bogie1_z_mm",
                               "wheelset1_z_mm", "rail_deflection_mm"});
}

void WriteSineHistoryRow(std::ostream& out, const vtsdm::SimulationSample& s) {
  present::CsvWriter(out).Row({Fixed(s.time_s, 4), Fixed(s.lead_position_m, 3), Fixed(s.carbody_acc_z_ms2, 6),
                               Fixed(s.carbody_acc_y_ms2, 6), Fixed(s.sensor_acc_z_ms2[0], 6),
                               Fixed(s.sensor_acc_z_ms2[1], 6), Fixed(s.min_wheel_load_n * 1e-3, 4),
                               Fixed(s.max_wheel_load_n * 1e-3, 4), Fixed(s.max_q_over_p, 5),
                               Fixed(s.max_unloading_ratio, 5), Fixed(MToMm(s.bogie1_z_m), 4),
                               Fixed(MToMm(s.wheelset1_z_m), 4), Fixed(MToMm(s.rail_deflection_m), 4)});
}

void WriteMeasuredHistory(std::ostream& out, const response::MeasuredSimulation& m, double speed_ms, double record_every_s) {
  present::CsvWriter csv(out);
  csv.Row({"segment", "chainage_m", "time_s", "in_window", "bridged", "carbody_acc_z_ms2", "carbody_acc_y_ms2",
           "acc_z_above_bogie_1_ms2", "acc_z_above_bogie_2_ms2", "min_wheel_load_kn", "max_q_over_p",
           "max_unloading_ratio", "rail_deflection_mm"});
  for (const auto& s : m.segments) {
    const auto stride = static_cast<std::size_t>(std::max(1.0, std::round(record_every_s * speed_ms / s.spacing_m)));
    const auto& r = s.series;
    const double lo = std::min(s.window_from_m, s.window_to_m), hi = std::max(s.window_from_m, s.window_to_m);
    for (std::size_t k = 0; k < r.acc_z[0].size(); k += stride) {
      const double c = s.from_m + s.direction * s.spacing_m * static_cast<double>(k);
      // bridged: 1 if a masked sample was bridged at this row or since the previous one, so that
      // no bridged stretch falls between the rows.
      bool bridged = false;
      for (std::size_t i = k >= stride ? k - stride + 1 : 0; i <= k && i < s.bridged.size(); ++i) bridged |= s.bridged[i] != 0;
      // Without alignment the lateral acceleration and Q/P are not computed: empty fields.
      const bool lat = m.has_lateral && !r.acc_y[0].empty();
      csv.Row({std::to_string(s.segment_index + 1), Fixed(c, 3), Fixed(s.spacing_m * static_cast<double>(k) / speed_ms, 4),
               c >= lo - 1e-9 && c <= hi + 1e-9 ? "1" : "0", bridged ? "1" : "0", Fixed(r.acc_z[0][k], 6),
               lat ? Fixed(s.direction * r.acc_y[0][k], 6) : std::string(), Fixed(r.acc_z[1][k], 6),
               Fixed(r.acc_z[2][k], 6), Fixed(r.min_wheel_load_n[k] * 1e-3, 4),
               lat ? Fixed(r.q_over_p[k], 5) : std::string(), Fixed(r.unloading_ratio[k], 5),
               Fixed(MToMm(r.rail_deflection_m[k]), 4)});
    }
  }
}

void PresentSine(const app::SineRun& run, const SimulateLabels& labels, const nlohmann::json& input,
                 present::Format format, std::ostream& out) {
  if (format == present::Format::kJson) present::PrintJson(out, SineJson(run, labels, input));
  else PresentSineTable(run, labels, out);
}

void PresentMeasured(const app::MeasuredRun& run, const SimulateLabels& labels, nlohmann::json input, double section_m,
                     const std::string& source, present::Format format, std::ostream& out) {
  if (format != present::Format::kJson) return PresentMeasuredTable(run, labels, source, out);
  const auto& m = run.simulation;
  input["band_m"] = {m.band.min_wavelength_m, m.band.max_wavelength_m};
  input["wheel_band_m"] = {m.wheel_band.min_wavelength_m, m.wheel_band.max_wavelength_m};
  input["wheel_processing"] = response::kWheelProcessing;
  input["filter"] = "zero-phase Butterworth magnitude, order 4 (as filter); masked samples bridged linearly";
  input["between_samples"] = "natural cubic spline (C2)";
  input["travel"] = ToString(m.travel);
  input["lead_in_m"] = m.segments.front().lead_in_m;
  input["settle_m"] = m.segments.front().settle_m;
  nlohmann::json j = MeasuredJson(run);
  j["sections"] = SectionsJson(run.sections);
  j["section_m"] = section_m;
  j["vehicle"] = labels.vehicle;
  j["track"] = labels.track;
  j["speed_kmh"] = labels.speed_kmh;
  j["input"] = input;
  j["inputs"] = labels.inputs;
  present::PrintJson(out, j);
}

}  // namespace trackwave::cli
