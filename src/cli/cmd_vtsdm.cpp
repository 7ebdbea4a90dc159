// SPDX-License-Identifier: GPL-3.0-or-later
// The vehicle-track dynamics commands: modal, response, simulate (thresholds: cmd_thresholds.cpp).
#include <fmt/format.h>

#include <optional>

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common.hpp"
#include "vtsdm_options.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/core/version.hpp"
#include "trackwave/io/builtin_profiles.hpp"
#include "trackwave/io/reader.hpp"
#include "trackwave/response/simulate.hpp"
#include "trackwave/scoring/analysis.hpp"
#include "trackwave/store/database.hpp"
#include "trackwave/vtsdm/frequency_response.hpp"
#include "trackwave/vtsdm/modal.hpp"
#include "trackwave/vtsdm/thresholds.hpp"

namespace trackwave::cli {

using units::KmhToMs;
using units::MmToM;
using units::MToMm;

int RunModal(const std::vector<std::string>& args, Context& ctx) {
  const CommandSpec spec{"modal", "natural frequencies, damping ratios and mode labels of the vehicle",
                         "trackwave modal --vehicle V [--format table|json]",
                         "trackwave modal --vehicle sample_data/vehicles/crh380.toml --format json"};
  po::options_description opts("Options");
  opts.add_options()("vehicle", po::value<std::string>()->required(), "vehicle file (TOML)")(
      "format", po::value<std::string>()->default_value("table"), "output: table or json");
  auto vm = ParseArgs(spec, args, opts, nullptr, ctx);
  const auto format = CheckFormat(vm["format"].as<std::string>(), {"table", "json"});
  const auto vehicle = LoadVehicle(vm["vehicle"].as<std::string>());
  const auto modes = vtsdm::ModalAnalysis(vtsdm::AssembledVehicle(vehicle.params));
  if (format == "json") {
    nlohmann::json arr = nlohmann::json::array();
    for (const auto& m : modes)
      arr.push_back({{"label", m.label}, {"frequency_hz", m.frequency_hz}, {"damping_ratio", m.damping_ratio},
                     {"dominant_dof", m.dominant_dof}, {"dominant_energy_fraction", m.dominant_energy_fraction}});
    ctx.out << nlohmann::json{{"vehicle", vehicle.params.name}, {"inputs", {{"vehicle", VehicleJson(vehicle)}}}, {"modes", arr}}
                   .dump(2)
            << "\n";
  } else {
    ctx.out << fmt::format("{}: {} modes (rigid track, contact linearised at the static wheel load)\n",
                           vehicle.params.name, modes.size());
    std::size_t width = 0;
    for (const auto& m : modes) width = std::max(width, m.label.size());
    for (const auto& m : modes)
      ctx.out << fmt::format("  {:<{}} {:8.3f} Hz  damping {:5.3f}  ({} {:.0f} %)\n", m.label, width, m.frequency_hz,
                             m.damping_ratio, m.dominant_dof, 100 * m.dominant_energy_fraction);
  }
  return 0;
}

int RunResponse(const std::vector<std::string>& args, Context& ctx) {
  const CommandSpec spec{"response",
                         "steady-state carbody acceleration per mm of a sinusoidal irregularity (linearised vehicle; rigid "
                         "rails by default, or the track's receptance under each wheel with --track; lateral: rigid only)",
                         "trackwave response --vehicle V --speeds 250,350 [--wavelengths 40:200:10] [--direction vertical|lateral] "
                         "[--track rigid|flexible|FILE] [--point-x-m 0] [--format csv|json]",
                         "trackwave response --vehicle sample_data/vehicles/crh380.toml --speeds 350 --wavelengths 70:200:10"};
  po::options_description opts("Options");
  opts.add_options()("vehicle", po::value<std::string>()->required(), "vehicle file (TOML)")(
      "speeds", po::value<std::string>()->required(), "speeds [km/h]: a list 250,350 or MIN:MAX:STEP")(
      "wavelengths", po::value<std::string>()->default_value("40:200:10"), "wavelengths [m]: MIN:MAX:STEP or a list 5,10,20")(
      "direction", po::value<std::string>()->default_value("vertical"), "vertical (longitudinal level) or lateral (alignment)")(
      "track", po::value<std::string>()->default_value("rigid"),
      "rigid, flexible (CRTS III defaults) or a track file: vertical only, the Hertz spring in series with the rail "
      "receptance under each wheel (cross-receptances between wheels neglected)")(
      "point-x-m", po::value<double>()->default_value(0.0), "carbody point, forward of the centre [m] (e.g. 8.6875 above bogie 1)")(
      "point-z-m", po::value<double>()->default_value(0.0), "carbody point, above the centre of gravity [m]")(
      "format", po::value<std::string>()->default_value("csv"), "output: csv or json");
  auto vm = ParseArgs(spec, args, opts, nullptr, ctx);
  const auto format = CheckFormat(vm["format"].as<std::string>(), {"csv", "json"});
  const auto direction = ParseDirection(vm["direction"].as<std::string>());
  const auto speeds = ParseNumberList(vm["speeds"].as<std::string>(), "--speeds");
  const auto grid = ParseNumberList(vm["wavelengths"].as<std::string>(), "--wavelengths");
  vtsdm::SimulationOptions so;
  const TrackChoice track = ApplyTrack(vm["track"].as<std::string>(), so);
  if (so.flexible_track && direction == vtsdm::Direction::kLateral)
    throw UsageError("--track: the lateral frequency response is on rigid rails only; use simulate --track for the "
                     "flexible track laterally");
  const auto vehicle = LoadVehicle(vm["vehicle"].as<std::string>());
  vtsdm::CarbodyPoint point{"point", vm["point-x-m"].as<double>(), 0.0, vm["point-z-m"].as<double>()};
  // The track's receptance at every excitation frequency, from one assembled window.
  std::vector<double> frequencies;
  for (double v : speeds)
    for (double l : grid) frequencies.push_back(units::ExcitationFrequencyHz(KmhToMs(v), l));
  const std::vector<std::complex<double>> receptance =
      so.flexible_track ? vtsdm::RailReceptance(so.track, frequencies)
                        : std::vector<std::complex<double>>(frequencies.size(), std::complex<double>(0, 0));
  const vtsdm::AssembledVehicle assembled(vehicle.params);  // once for every speed and wavelength
  nlohmann::json arr = nlohmann::json::array();
  if (format == "csv") ctx.out << "speed_kmh,wavelength_m,frequency_hz,acc_ms2_per_mm\n";
  std::size_t n = 0;
  for (double v : speeds)
    for (double l : grid) {
      const double h = (direction == vtsdm::Direction::kLateral
                            ? vtsdm::LateralAccelerationPerAmplitude(assembled, KmhToMs(v), l, point)
                            : vtsdm::VerticalAccelerationPerAmplitude(assembled, KmhToMs(v), l, point, receptance[n])) *
                       1e-3;
      const double f = frequencies[n++];
      if (format == "csv") ctx.out << fmt::format("{:g},{:g},{:.6g},{:.6g}\n", v, l, f, h);
      else arr.push_back({{"speed_kmh", v}, {"wavelength_m", l}, {"frequency_hz", f}, {"acc_ms2_per_mm", h}});
    }
  if (format == "json")
    ctx.out << nlohmann::json{{"vehicle", vehicle.params.name},
                              {"inputs", {{"vehicle", VehicleJson(vehicle)}, {"track", track.json}}},
                              {"response", arr}}
                   .dump(2)
            << "\n";
  return 0;
}

namespace {

// Options simulate had before issue 7, each refused with what replaced it (before Boost would
// only say "unrecognised option").
void RefuseRemovedSimulateOptions(const std::vector<std::string>& args) {
  for (const auto& a : args) {
    const std::string name = a.substr(0, a.find('='));
    if (name == "--reader-profile")
      throw UsageError("simulate: --reader-profile was removed: give the reader profile with --profile NAME or "
                       "--profile-file F (as ingest does) and the irregularity file with --input FILE");
    if (name == "--channel")
      throw UsageError("simulate: --channel was removed: a measured input drives each rail by its own longitudinal "
                       "level (ll_left, ll_right) and the lateral by the mean alignment; give the file with --input FILE");
  }
}

// The measured input's reader profile; `--profile FILE` (the option's meaning before issue 7)
// is answered with the option that now takes the file.
io::ReaderProfile SimulateReaderProfile(const po::variables_map& vm) {
  if (vm.count("profile") && !vm.count("profile-file")) {
    const auto name = vm["profile"].as<std::string>();
    const auto names = BuiltinProfileNames();
    if (std::find(names.begin(), names.end(), name) == names.end() &&
        (name.find('/') != std::string::npos || name.find('.') != std::string::npos))
      throw UsageError(fmt::format("--profile {}: --profile names a reader profile ({}); give the irregularity file "
                                   "with --input FILE", name, fmt::join(names, ", ")));
  }
  return ResolveProfile(vm);
}

struct SineSpec {
  double wavelength_m = 0, amplitude_mm = 0;
  int waves = 0;
  vtsdm::Direction direction = vtsdm::Direction::kVertical;
};

SineSpec ParseSine(const std::string& text, const std::string& direction) {
  SineSpec sine;
  sine.direction = ParseDirection(direction);
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> sine.wavelength_m >> c1 >> sine.amplitude_mm >> c2 >> sine.waves) || c1 != ':' || c2 != ':' || !in.eof() ||
      !(sine.wavelength_m > 0) || !(sine.amplitude_mm >= 0) || sine.waves < 3)
    throw UsageError(
        fmt::format("--sine {}: expected WAVELENGTH_M:AMPLITUDE_MM:WAVES, e.g. 110:2:10 (3 waves or more)", text));
  return sine;
}

// A run that did not converge has no meaningful maxima (they can reach 1e19): null.
nlohmann::json PeakJson(const response::Peak& p, bool ok, double scale = 1) {
  if (!ok || !std::isfinite(p.value)) return nullptr;  // not usable, or not computed (Q/P without alignment)
  return {{"value", p.value * scale}, {"chainage_m", p.chainage_m}};
}

// The measured-input run: JSON of every segment and the largest values over all of them.
nlohmann::json MeasuredJson(const response::MeasuredSimulation& m, const std::vector<std::string>& warnings,
                            vtsdm::RunStatus status, const std::string& message) {
  nlohmann::json segs = nlohmann::json::array();
  const response::SegmentRun* worst[6] = {nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
  double wheel_lift_s = 0;  // over the segments that ended ok
  bool any_ok = false;
  auto larger = [](const response::SegmentRun*& w, const response::SegmentRun& s, double (*f)(const response::SegmentRun&)) {
    if (!w || f(s) > f(*w)) w = &s;
  };
  for (const auto& s : m.segments) {
    const bool ok = vtsdm::Usable(s.status);
    nlohmann::json j{{"segment", s.segment_index + 1},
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
                     {"max_acc_y_ms2", m.has_lateral ? PeakJson(s.acc_y[0], ok) : nlohmann::json(nullptr)},
                     {"max_acc_y_above_bogie_1_ms2", m.has_lateral ? PeakJson(s.acc_y[1], ok) : nlohmann::json(nullptr)},
                     {"max_acc_y_above_bogie_2_ms2", m.has_lateral ? PeakJson(s.acc_y[2], ok) : nlohmann::json(nullptr)},
                     {"max_unloading_ratio", PeakJson(s.unloading_ratio, ok)},
                     {"max_q_over_p", PeakJson(s.q_over_p, ok)},
                     {"min_wheel_load_kn", PeakJson(s.min_wheel_load_n, ok, 1e-3)},
                     {"max_rail_deflection_mm", PeakJson(s.rail_deflection_m, ok, 1e3)},
                     {"wheel_lift_s", ok ? nlohmann::json(s.wheel_lift_s) : nlohmann::json()},
                     {"wheel_lift_first_m", ok && s.wheel_lift_s > 0 ? nlohmann::json(s.wheel_lift_first_m)
                                                                     : nlohmann::json()}};
    segs.push_back(j);
    if (!ok) continue;  // the run-wide maxima are over the segments that converged
    wheel_lift_s += s.wheel_lift_s;
    any_ok = true;
    larger(worst[0], s, [](const response::SegmentRun& x) { return x.acc_z[0].value; });
    larger(worst[1], s, [](const response::SegmentRun& x) { return x.acc_y[0].value; });
    larger(worst[2], s, [](const response::SegmentRun& x) { return x.unloading_ratio.value; });
    larger(worst[3], s, [](const response::SegmentRun& x) { return x.q_over_p.value; });
    larger(worst[4], s, [](const response::SegmentRun& x) { return -x.min_wheel_load_n.value; });
    larger(worst[5], s, [](const response::SegmentRun& x) { return x.rail_deflection_m.value; });
  }
  // Each run-wide maximum with the segment and window it was taken over (null if no segment
  // converged).
  using R = response::SegmentRun;
  auto where = [](const R* s, const response::Peak& (*peak)(const R&), double scale) {
    if (!s) return nlohmann::json(nullptr);
    const response::Peak& x = peak(*s);
    return nlohmann::json{{"value", x.value * scale},
                          {"segment", s->segment_index + 1},
                          {"chainage_m", x.chainage_m},
                          {"window_m", {s->window_from_m, s->window_to_m}},
                          {"window_s", {s->window_from_s, s->window_to_s}}};
  };
  auto value = [](const nlohmann::json& w) { return w.is_null() ? w : w["value"]; };
  const nlohmann::json az = where(worst[0], [](const R& x) -> const response::Peak& { return x.acc_z[0]; }, 1);
  const nlohmann::json ay = m.has_lateral ? where(worst[1], [](const R& x) -> const response::Peak& { return x.acc_y[0]; }, 1)
                                          : nlohmann::json(nullptr);
  const nlohmann::json un = where(worst[2], [](const R& x) -> const response::Peak& { return x.unloading_ratio; }, 1);
  const nlohmann::json qp = m.has_lateral ? where(worst[3], [](const R& x) -> const response::Peak& { return x.q_over_p; }, 1)
                                          : nlohmann::json(nullptr);
  const nlohmann::json wl = where(worst[4], [](const R& x) -> const response::Peak& { return x.min_wheel_load_n; }, 1e-3);
  const nlohmann::json rd = where(worst[5], [](const R& x) -> const response::Peak& { return x.rail_deflection_m; }, 1e3);
  nlohmann::json maxima{{"max_acc_z_ms2", az},          {"max_acc_y_ms2", ay},     {"max_unloading_ratio", un},
                        {"max_q_over_p", qp},           {"min_wheel_load_kn", wl}, {"max_rail_deflection_mm", rd}};
  return {{"status", ToString(status)},
          {"message", message},
          {"warnings", warnings},
          {"band_m", {m.band.min_wavelength_m, m.band.max_wavelength_m}},
          {"wheel_band_m", {m.wheel_band.min_wavelength_m, m.wheel_band.max_wavelength_m}},
          {"travel", ToString(m.travel)},
          {"max_carbody_acc_ms2", value(az)},
          {"max_carbody_acc_y_ms2", value(ay)},
          {"max_unloading_ratio", value(un)},
          {"max_q_over_p", value(qp)},
          {"min_wheel_load_kn", value(wl)},
          {"max_rail_deflection_mm", value(rd)},
          {"wheel_lift_s", any_ok ? nlohmann::json(wheel_lift_s) : nlohmann::json()},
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
    auto v = [ok](double value, double scale = 1) {
      return ok && std::isfinite(value) ? nlohmann::json(value * scale) : nlohmann::json();
    };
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

// --out for a measured input: one row per recorded sample of every segment, in travel order.
void WriteMeasuredHistory(std::ostream& out, const response::MeasuredSimulation& m, double speed_ms, double record_every_s) {
  out << "segment,chainage_m,time_s,in_window,bridged,carbody_acc_z_ms2,carbody_acc_y_ms2,acc_z_above_bogie_1_ms2,"
         "acc_z_above_bogie_2_ms2,min_wheel_load_kn,max_q_over_p,max_unloading_ratio,rail_deflection_mm\n";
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
      out << fmt::format("{},{:.3f},{:.4f},{},{},{:.6f},{},{:.6f},{:.6f},{:.4f},{},{:.5f},{:.4f}\n",
                         s.segment_index + 1, c, s.spacing_m * static_cast<double>(k) / speed_ms,
                         c >= lo - 1e-9 && c <= hi + 1e-9 ? 1 : 0, bridged ? 1 : 0, r.acc_z[0][k],
                         lat ? fmt::format("{:.6f}", s.direction * r.acc_y[0][k]) : std::string(), r.acc_z[1][k],
                         r.acc_z[2][k], r.min_wheel_load_n[k] * 1e-3,
                         lat ? fmt::format("{:.5f}", r.q_over_p[k]) : std::string(), r.unloading_ratio[k],
                         MToMm(r.rail_deflection_m[k]));
    }
  }
}

}  // namespace

int RunSimulate(const std::vector<std::string>& args, Context& ctx) {
  const CommandSpec spec{
      "simulate",
      "time-domain run of the full vehicle model (Newmark, Hertz contact with loss of contact, Kalker) over a sine or "
      "a measured run",
      "trackwave simulate --vehicle V [--track rigid|flexible|FILE] --speed KMH (--sine WAVELENGTH_M:AMPLITUDE_MM:WAVES "
      "[--direction vertical|lateral] | --input FILE [--profile NAME|--profile-file F] | --run ID --db DB) "
      "[--response-band MIN:MAX] [--travel increasing|decreasing] [--dt-ms 1] [--out F.csv] [--record-every-ms 5] "
      "[--format table|json]",
      "trackwave simulate --vehicle sample_data/vehicles/crh380.toml --speed 350 --sine 110:2:10 --format json"};
  po::options_description opts("Options");
  opts.add_options()("vehicle", po::value<std::string>()->required(), "vehicle file (TOML)")(
      "track", po::value<std::string>(),
      "rigid, flexible (CRTS III defaults) or a track file (default: flexible for --sine, rigid for a measured input, as "
      "analyze --vehicle)")(
      "speed", po::value<double>()->required(), "speed [km/h]")(
      "sine", po::value<std::string>(),
      "WAVELENGTH_M:AMPLITUDE_MM:WAVES on both rails; AMPLITUDE_MM is the semi-amplitude (peak, not peak to peak); "
      "the leading wheelset starts 5 m before the sine")(
      "direction", po::value<std::string>()->default_value("vertical"), "of the sine: vertical (both rails' level) or lateral (alignment)")(
      "input", po::value<std::string>(),
      "measured irregularity file (read with --profile / --profile-file, else the profile its header fits)")(
      "run", po::value<long long>(), "stored run id (with --db)")("db", po::value<std::string>(), "database (with --run)")(
      "response-band", po::value<std::string>(),
      "measured input: band MIN:MAX [m] of the model input, every output (default: the run's range within 1.5-200 m; the wheel-rail outputs from 3 m and from speed / 20 Hz, the wheel forces' low-pass of EN 14363)")(
      "travel", po::value<std::string>(), "measured input: direction the train runs, increasing or decreasing (default: the run's)")(
      "section-m", po::value<double>()->default_value(200, "200"),
      "measured input: section length [m] of the per-section maxima (sections on round chainage, as analyze)")(
      "dt-ms", po::value<double>()->default_value(1.0), "time step [ms]")(
      "out", po::value<std::string>(),
      "time histories (CSV); sine: lead_position_m from the sine's start; measured: chainage of the carbody centre")(
      "record-every-ms", po::value<double>()->default_value(5.0),
      "--out: one CSV row every this many ms (the summary's maxima use every time step)")(
      "format", po::value<std::string>()->default_value("table"), "summary: table or json");
  AddProfileOptions(opts, kRecognisedProfileText);
  RefuseRemovedSimulateOptions(args);
  auto vm = ParseArgs(spec, args, opts, nullptr, ctx);
  const auto format = CheckFormat(vm["format"].as<std::string>(), {"table", "json"});
  const bool is_sine = vm.count("sine") > 0, is_file = vm.count("input") > 0, is_run = vm.count("run") > 0;
  io::ReaderProfile reader_profile;
  if (!is_sine && !is_run) reader_profile = SimulateReaderProfile(vm);  // `--profile FILE` answered first
  if (int(is_sine) + int(is_file) + int(is_run) != 1)
    throw UsageError("simulate: give one input: --sine W:A:N, --input FILE or --run ID --db DB");
  if (is_run != (vm.count("db") > 0)) throw UsageError(is_run ? "--run needs --db" : "--db goes with --run ID");
  if (!is_file && (vm.count("profile") || vm.count("profile-file")))
    throw UsageError("--profile / --profile-file: reader profiles for --input FILE only");
  if (is_sine && (vm.count("response-band") || vm.count("travel") || !vm["section-m"].defaulted()))
    throw UsageError("--response-band / --travel / --section-m: for a measured input (--input or --run), not --sine");
  const double section_m = vm["section-m"].as<double>();
  if (!(section_m > 0 && section_m <= 10000))
    throw UsageError(fmt::format("--section-m {}: expected 0 < length <= 10000 m", section_m));
  if (!is_sine && !vm["direction"].defaulted())
    throw UsageError("--direction: for --sine only (a measured input drives both directions)");
  // Every option is checked before a file is read or written.
  const double speed_kmh = vm["speed"].as<double>();
  if (!(speed_kmh > 0 && speed_kmh < 1000)) throw UsageError(fmt::format("--speed {}: expected 0 < speed < 1000 km/h", speed_kmh));
  SineSpec sine;
  if (is_sine) sine = ParseSine(vm["sine"].as<std::string>(), vm["direction"].as<std::string>());
  response::InputOptions input_options;
  if (vm.count("response-band")) {
    try {
      input_options.band = dsp::ParseBand(vm["response-band"].as<std::string>(), Channel::kLlLeft);
    } catch (const ConfigError& e) {
      throw UsageError(std::string("--response-band: ") + e.what());
    }
  }
  if (vm.count("travel")) {
    const auto t = vm["travel"].as<std::string>();
    if (t != "increasing" && t != "decreasing") throw UsageError(fmt::format("--travel {}: expected increasing or decreasing", t));
    input_options.travel = response::ParseTravel(t);
  }
  const auto vehicle = LoadVehicle(vm["vehicle"].as<std::string>());
  vtsdm::SimulationOptions so;
  so.speed_ms = KmhToMs(speed_kmh);
  so.newmark.dt_s = vm["dt-ms"].as<double>() * 1e-3;
  const double record_ms = vm["record-every-ms"].as<double>();
  if (!(record_ms > 0)) throw UsageError(fmt::format("--record-every-ms {}: expected > 0", record_ms));
  so.record_every_s = record_ms * 1e-3;
  const double lb = vehicle.params.bogie_spacing_m / 2;
  so.sensors = {{"above_bogie_1", +lb, 0, 0}, {"above_bogie_2", -lb, 0, 0}};
  const TrackChoice track = ApplyTrack(
      vm.count("track") ? vm["track"].as<std::string>() : is_sine ? "flexible" : response::kDefaultMeasuredTrack, so);
  const std::string& track_label = track.label;
  if (auto why = so.Validate(); !why.empty()) throw UsageError("simulate: " + why);
  const nlohmann::json inputs{{"vehicle", VehicleJson(vehicle)}, {"track", track.json}};

  if (!is_sine) {
    // A measured run: prepared by response::PrepareInput, each segment on its own.
    std::optional<TrackRecord> record;
    nlohmann::json input;
    std::string named;  // the file's profile, when recognised from its header
    if (is_file) {
      const auto path = vm["input"].as<std::string>();
      FileProfile how;
      record = ReadRecordRecognised(path, reader_profile, RecognisesProfile(vm), &how);
      named = how.Named();
      input = {{"type", "file"}, {"file", path}, {"reader_profile", how.profile.name}};
    } else {
      store::Database db(vm["db"].as<std::string>(), store::OpenMode::kReadOnly);
      const long long id = vm["run"].as<long long>();
      if (!db.GetRun(id)) throw InputError(fmt::format("{}: no run with id {}", db.path(), id));
      record = db.LoadRecord(id);
      input = {{"type", "run"}, {"run_id", id}, {"db", db.path()}};
    }
    std::optional<OutputFile> history_file;
    if (vm.count("out")) history_file.emplace(vm["out"].as<std::string>());
    const std::string source = is_file ? vm["input"].as<std::string>() : fmt::format("run {}", vm["run"].as<long long>());
    response::MeasuredSimulation m;
    try {
      m = response::SimulateRecord(vehicle.params, *record, input_options, so);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", source, e.what()));
    } catch (const ConfigError& e) {
      throw ConfigError(fmt::format("{}: {}", source, e.what()));
    }
    if (history_file) {
      WriteMeasuredHistory(history_file->stream(), m, so.speed_ms, so.record_every_s);
      history_file->Commit();
    }
    for (const auto& w : m.warnings) ctx.Info("warning: " + w);
    // Leaving the model's range is named first (as a run's own status does): it is the cause
    // when both happen.
    long long outside = 0, not_converged = 0;
    for (const auto& s : m.segments) {
      outside += s.status == vtsdm::RunStatus::kOutsideModel;
      not_converged += s.status == vtsdm::RunStatus::kNotConverged;
    }
    const vtsdm::RunStatus status = outside         ? vtsdm::RunStatus::kOutsideModel
                                    : not_converged ? vtsdm::RunStatus::kNotConverged
                                                    : vtsdm::RunStatus::kOk;
    std::string message;
    if (outside)
      message = fmt::format("{} of {} segments left the model's range of validity (outside_model)", outside,
                            m.segments.size());
    if (not_converged)
      message += fmt::format("{}{} of {} segments did not converge", message.empty() ? "" : "; ", not_converged,
                             m.segments.size());
    input["band_m"] = {m.band.min_wavelength_m, m.band.max_wavelength_m};
    input["wheel_band_m"] = {m.wheel_band.min_wavelength_m, m.wheel_band.max_wavelength_m};
    input["wheel_processing"] = response::kWheelProcessing;
    input["filter"] = "zero-phase Butterworth magnitude, order 4 (as filter); masked samples bridged linearly";
    input["between_samples"] = "natural cubic spline (C2)";
    input["travel"] = ToString(m.travel);
    input["lead_in_m"] = m.segments.front().lead_in_m;
    input["settle_m"] = m.segments.front().settle_m;
    nlohmann::json j = MeasuredJson(m, m.warnings, status, message);
    j["sections"] = SectionsJson(response::SimulatedSections(m, section_m, scoring::AnalysisOptions{}.min_valid_fraction));
    j["section_m"] = section_m;
    j["vehicle"] = vehicle.params.name;
    j["track"] = track_label;
    j["speed_kmh"] = speed_kmh;
    j["input"] = input;
    j["inputs"] = inputs;
    if (format == "json") {
      ctx.out << j.dump(2) << "\n";
    } else {
      ctx.out << fmt::format("{} at {:g} km/h on {} track over {} ({:g}-{:g} m band, wheel-rail outputs {:g}-{:g} m, "
                             "travel {}; excluded: lead-in and lead-out {:g} m, {:.0f} m after the lead-in for the {} "
                             "to build up): status {}\n",
                             vehicle.params.name, speed_kmh, track_label, source + named, m.band.min_wavelength_m,
                             m.band.max_wavelength_m, m.wheel_band.min_wavelength_m, m.wheel_band.max_wavelength_m,
                             ToString(m.travel), m.segments.front().lead_in_m,
                             m.segments.front().settle_m, m.settling.mode, ToString(status));
      for (const auto& s : m.segments) {
        ctx.out << fmt::format("  segment {} ({:.1f}-{:.1f} m, window {:.1f}-{:.1f} m, {} bridged): ", s.segment_index + 1,
                               s.from_m, s.to_m, s.window_from_m, s.window_to_m, s.bridged_in_window);
        if (!vtsdm::Usable(s.status)) {
          ctx.out << "maxima - (" << ToString(s.status) << ")\n";  // a diverged run's values mean nothing
        } else {
          ctx.out << fmt::format("max carbody acceleration {:.4f} m/s^2 at {:.1f} m", s.acc_z[0].value,
                                 s.acc_z[0].chainage_m);
          if (m.has_lateral)
            ctx.out << fmt::format(", lateral {:.4f} at {:.1f} m", s.acc_y[0].value, s.acc_y[0].chainage_m);
          ctx.out << fmt::format("; max unloading ratio {:.3f}; max Q/P {}; min wheel load {:.1f} kN; max rail "
                                 "deflection {:.3f} mm",
                                 s.unloading_ratio.value,
                                 std::isfinite(s.q_over_p.value) ? fmt::format("{:.3f}", s.q_over_p.value) : "-",
                                 s.min_wheel_load_n.value * 1e-3,
                                 MToMm(s.rail_deflection_m.value));
          if (s.wheel_lift_s > 0)
            ctx.out << fmt::format("; wheel lift {:.1f} ms from {:.1f} m", 1e3 * s.wheel_lift_s, s.wheel_lift_first_m);
          ctx.out << "; " << ToString(s.status) << "\n";
        }
        if (!s.message.empty()) ctx.out << "    " << s.message << "\n";
      }
    }
    return vtsdm::Usable(status) ? 0 : 1;
  }

  // Time histories stream to the file as they are computed: memory does not grow with the run.
  std::optional<OutputFile> history_file;
  if (vm.count("out")) {
    history_file.emplace(vm["out"].as<std::string>());
    std::ostream& history = history_file->stream();
    history << "time_s,lead_position_m,carbody_acc_z_ms2,carbody_acc_y_ms2,acc_z_above_bogie_1_ms2,"
               "acc_z_above_bogie_2_ms2,min_wheel_load_kn,max_wheel_load_kn,max_q_over_p,max_unloading_ratio,"
               "bogie1_z_mm,wheelset1_z_mm,rail_deflection_mm\n";
    so.on_sample = [&history](const vtsdm::SimulationSample& s) {
      history << fmt::format("{:.4f},{:.3f},{:.6f},{:.6f},{:.6f},{:.6f},{:.4f},{:.4f},{:.5f},{:.5f},{:.4f},{:.4f},{:.4f}\n",
                             s.time_s, s.lead_position_m, s.carbody_acc_z_ms2, s.carbody_acc_y_ms2, s.sensor_acc_z_ms2[0],
                             s.sensor_acc_z_ms2[1], s.min_wheel_load_n * 1e-3, s.max_wheel_load_n * 1e-3, s.max_q_over_p,
                             s.max_unloading_ratio, MToMm(s.bogie1_z_m), MToMm(s.wheelset1_z_m), MToMm(s.rail_deflection_m));
    };
  } else {
    so.on_sample = [](const vtsdm::SimulationSample&) {};
  }
  const vtsdm::SineExcitation excitation{sine.wavelength_m, MmToM(sine.amplitude_mm), sine.waves, 0.0, sine.direction};
  const vtsdm::AssembledVehicle assembled(vehicle.params);  // once for the run and its steady check
  const vtsdm::SimulationResult r = vtsdm::SimulateSine(assembled, excitation, so);
  const nlohmann::json input{{"type", "sine"}, {"wavelength_m", sine.wavelength_m}, {"amplitude_mm", sine.amplitude_mm},
                             {"waves", sine.waves}, {"direction", vm["direction"].as<std::string>()}};
  if (history_file) history_file->Commit();
  // A short sine: the a_max window (the last 3 waves before the leading wheelset leaves the
  // sine) still holds the entry transient when the waves before it do not cover the vehicle.
  std::vector<std::string> warnings;
  const double a = MmToM(sine.amplitude_mm);
  const double steady = a * (sine.direction == vtsdm::Direction::kLateral
                                 ? vtsdm::LateralAccelerationPerAmplitude(assembled, so.speed_ms, sine.wavelength_m)
                                 : vtsdm::VerticalAccelerationPerAmplitude(assembled, so.speed_ms, sine.wavelength_m));
  const double length = vehicle.params.bogie_spacing_m + vehicle.params.wheelset_spacing_m;
  if ((sine.waves - 3) * sine.wavelength_m < length)
    warnings.push_back(fmt::format(
        "short sine: the {} waves before the a_max window cover {:.0f} m, less than the vehicle's {:.1f} m wheelbase, so "
        "the window holds the entry transient; steady state (rigid track, linearised) {:.4f} m/s^2 against {:.4f} ({:+.0f} %)",
        sine.waves - 3, (sine.waves - 3) * sine.wavelength_m, length, steady, r.max_carbody_acc_ms2,
        steady > 0 ? 100 * (r.max_carbody_acc_ms2 / steady - 1) : 0.0));
  for (const auto& w : warnings) ctx.Info("warning: " + w);
  const double run_from = -so.lead_in_m, run_to = sine.waves * sine.wavelength_m;
  // A run that did not converge has no meaningful maxima (they reach 1e19): null / "-".
  const bool ok = vtsdm::Usable(r.status);
  auto num = [ok](double v) { return ok ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j{{"status", ToString(r.status)},
                   {"steady_state_carbody_acc_ms2", steady},
                   {"warnings", warnings},
                   {"message", r.message},
                   {"vehicle", vehicle.params.name},
                   {"track", track_label},
                   {"speed_kmh", speed_kmh},
                   {"input", input},
                   {"inputs", inputs},
                   {"band_m", nullptr},
                   {"max_carbody_acc_ms2", num(r.max_carbody_acc_ms2)},
                   {"max_carbody_acc_window_m", {r.max_carbody_acc_window_start_m, r.max_carbody_acc_window_end_m}},
                   {"max_q_over_p", num(r.max_q_over_p)},
                   {"max_unloading_ratio", num(r.max_unloading_ratio)},
                   {"min_wheel_load_kn", num(r.min_wheel_load_n * 1e-3)},
                   {"max_rail_deflection_mm", num(MToMm(r.max_rail_deflection_m))},
                   {"max_wheelset_lateral_mm", MToMm(r.max_wheelset_lateral_m)},
                   {"wheel_lift_s", num(r.wheel_lift_s)},
                   {"wheel_lift_first_lead_m",
                    ok && r.wheel_lift_s > 0 ? nlohmann::json(r.wheel_lift_first_lead_m) : nlohmann::json()},
                   {"maxima_window",
                    {{"max_carbody_acc_ms2",
                      {{"lead_wheelset_m", {r.max_carbody_acc_window_start_m, r.max_carbody_acc_window_end_m}},
                       {"basis", "the last 3 waves before the leading wheelset leaves the sine (steady state; the "
                                 "entry transient is excluded)"}}},
                     {"wheel_and_rail",
                      {{"lead_wheelset_m", {run_from, run_to}},
                       {"basis", "the whole run: the vehicle starts in static equilibrium on level rails, so there is "
                                 "no lead-in transient to exclude"}}}}},
                   {"steps", r.steps},
                   {"window_shifts", r.window_shifts},
                   {"not_converged_steps", r.not_converged_steps}};
  if (format == "json") {
    ctx.out << j.dump(2) << "\n";
  } else {
    if (ok)
      ctx.out << fmt::format("{} at {:g} km/h on {} track: status {}; max carbody acceleration {:.4f} m/s^2 (lead "
                             "wheelset {:.1f}-{:.1f} m); max unloading ratio {:.3f}; min wheel load {:.1f} kN; max rail "
                             "deflection {:.3f} mm (whole run){}; {} steps\n",
                             vehicle.params.name, speed_kmh, track_label, ToString(r.status), r.max_carbody_acc_ms2,
                             r.max_carbody_acc_window_start_m, r.max_carbody_acc_window_end_m, r.max_unloading_ratio,
                             r.min_wheel_load_n * 1e-3, MToMm(r.max_rail_deflection_m),
                             r.wheel_lift_s > 0 ? fmt::format("; wheel lift {:.1f} ms from lead wheelset {:.1f} m",
                                                              1e3 * r.wheel_lift_s, r.wheel_lift_first_lead_m)
                                                : std::string(),
                             r.steps);
    else
      ctx.out << fmt::format("{} at {:g} km/h on {} track: status {}; maxima -; {} steps\n", vehicle.params.name,
                             speed_kmh, track_label, ToString(r.status), r.steps);
    if (!r.message.empty()) ctx.out << "  " << r.message << "\n";
    ctx.out << fmt::format("  steady state (rigid track, linearised): {:.4f} m/s^2\n", steady);
  }
  return vtsdm::Usable(r.status) ? 0 : 1;
}

}  // namespace trackwave::cli
