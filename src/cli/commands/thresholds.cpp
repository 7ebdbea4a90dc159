// SPDX-License-Identifier: GPL-3.0-or-later
// trackwave thresholds: sensitive wavelengths and management amplitudes per vehicle and speed.
#include <fmt/format.h>

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands/vtsdm.hpp"
#include "common.hpp"
#include "options/speed.hpp"
#include "options/vehicle_track.hpp"
#include "present/thresholds.hpp"
#include "trackwave/app/lock.hpp"
#include "trackwave/app/thresholds.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/trace.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/store/database.hpp"

namespace trackwave::cli {

namespace {

using units::KmhToMs;
using units::MmToM;

// "[1/2] CRH380: 37/120 runs, 12 s, about 28 s left" on a terminal, at most 5 times a second.
class ThresholdProgress {
 public:
  ThresholdProgress(const Context& ctx, std::size_t vehicle, std::size_t vehicles, std::string name)
      : ctx_(ctx), label_(fmt::format("[{}/{}] {}", vehicle, vehicles, std::move(name))),
        start_(std::chrono::steady_clock::now()) {}
  void operator()(std::size_t done, std::size_t planned) {
    const auto now = std::chrono::steady_clock::now();
    if (done < planned && now - shown_ < std::chrono::milliseconds(200)) return;
    shown_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::string left = "estimating";
    if (done > 0) left = fmt::format("about {:.0f} s left", elapsed / static_cast<double>(done) * static_cast<double>(planned - std::min(done, planned)));
    ctx_.Progress(fmt::format("{}: {}/{} runs, {:.0f} s, {}", label_, done, planned, elapsed, left));
  }

 private:
  const Context& ctx_;
  std::string label_;
  std::chrono::steady_clock::time_point start_, shown_{};
};

const CommandSpec kThresholdsSpec{
    "thresholds", "sensitive wavelengths and management amplitudes per vehicle and speed (the paper's method)",
    "trackwave thresholds --vehicle V [--vehicle V2 ...] --speeds 250,350,500 [--wavelengths 40:200:10] "
    "[--amplitude-mm 2] [--amplitudes-mm 1:6:1] [--allowable-ms2 1.0] [--protocol paper|steady] "
    "[--search continuous|grid] [--track rigid|flexible|FILE] [--direction vertical|lateral] [--rounding nearest|floor] [--round-mm 1] [--db DB] "
    "[--format json|csv|markdown|table]",
    "trackwave thresholds --vehicle sample_data/vehicles/crh380.toml --speeds 250,350,500 --rounding nearest --format markdown"};

void AddThresholdsOptions(po::options_description& opts) {
  opts.add_options()("vehicle", po::value<std::vector<std::string>>()->required(), "vehicle file (repeatable)")(
      "speeds", po::value<std::string>()->required(), "speeds [km/h], comma separated")(
      "wavelengths", po::value<std::string>()->default_value("40:200:10"), "sweep grid MIN:MAX:STEP [m]")(
      "amplitude-mm", po::value<double>()->default_value(2.0), "amplitude of the wavelength sweep [mm]")(
      "amplitudes-mm", po::value<std::string>()->default_value("1:6:1"), "amplitude grid for k, MIN:MAX:STEP [mm]")(
      "allowable-ms2", po::value<double>()->default_value(1.0), "allowable carbody acceleration [a] [m/s^2]")(
      "protocol", po::value<std::string>()->default_value("paper"), "paper (time domain) or steady (frequency response)")(
      "search", po::value<std::string>()->default_value("continuous"),
      "where the management amplitude is computed: continuous (the response maximum over wavelength) or grid (the "
      "best point of --wavelengths, as the paper)")(
      "track", po::value<std::string>()->default_value("flexible"), "paper protocol: rigid, flexible or a track file (steady: rigid)")(
      "direction", po::value<std::string>()->default_value("vertical"), "vertical (longitudinal level) or lateral (alignment)")(
      "rounding", po::value<std::string>()->default_value("floor"), "floor (safe) or nearest (as the paper)")(
      "round-mm", po::value<double>()->default_value(1.0), "rounding step [mm]")(
      "db", po::value<std::string>(), "store the tables in this database for analyze")(
      "monotone", po::bool_switch(), "also a conservative table whose amplitude never increases with speed (stored by --db)")(
      "full-sweep", po::bool_switch(), "paper protocol: simulate every grid point and every amplitude (default: those that can change the table)");
  present::AddFormatOption(opts, ThresholdTablesOutput());
}

// One of `choices` for `option`, else a UsageError naming them.
std::string Choice(const po::variables_map& vm, const char* option, const char* expected,
                   const std::vector<std::string>& choices, bool quote_value) {
  const auto value = vm[option].as<std::string>();
  if (std::find(choices.begin(), choices.end(), value) == choices.end())
    throw UsageError(quote_value ? fmt::format("--{} {}: expected {}", option, value, expected)
                                 : fmt::format("--{}: expected {}", option, expected));
  return value;
}

}  // namespace

present::OutputKind ThresholdTablesOutput() {
  using present::Format;
  return {{Format::kJson, Format::kCsv, Format::kMarkdown, Format::kTable}};
}

ThresholdsOptions ParseThresholds(const std::vector<std::string>& args, Context& ctx) {
  po::options_description opts("Options");
  AddThresholdsOptions(opts);
  auto vm = ParseArgs(kThresholdsSpec, args, opts, nullptr, ctx);
  ThresholdsOptions t;
  t.format = present::FormatFromArgs(vm, ThresholdTablesOutput());
  auto& o = t.thresholds;
  t.direction = vm["direction"].as<std::string>();
  o.direction = ParseDirection(t.direction);
  t.speeds_text = vm["speeds"].as<std::string>();
  for (double v : ParseNumberList(t.speeds_text, "--speeds")) o.speeds_ms.push_back(KmhToMs(CheckSpeedKmh(v, "--speeds")));
  t.wavelengths_text = vm["wavelengths"].as<std::string>();
  o.wavelengths_m = ParseNumberList(t.wavelengths_text, "--wavelengths");
  t.amplitude_mm = vm["amplitude-mm"].as<double>();
  o.sweep_amplitude_m = MmToM(t.amplitude_mm);
  t.amplitudes_text = vm["amplitudes-mm"].as<std::string>();
  for (double a : ParseNumberList(t.amplitudes_text, "--amplitudes-mm")) o.amplitudes_m.push_back(MmToM(a));
  o.allowable_acc_ms2 = vm["allowable-ms2"].as<double>();
  t.protocol = Choice(vm, "protocol", "paper or steady", {"paper", "steady"}, false);
  o.protocol = t.protocol == "paper" ? vtsdm::Protocol::kPaper : vtsdm::Protocol::kSteady;
  t.rounding = Choice(vm, "rounding", "floor or nearest", {"floor", "nearest"}, false);
  o.rounding = t.rounding == "floor" ? vtsdm::Rounding::kFloor : vtsdm::Rounding::kNearest;
  t.round_mm = vm["round-mm"].as<double>();
  o.round_step_m = MmToM(t.round_mm);
  t.search = Choice(vm, "search", "continuous or grid", {"continuous", "grid"}, true);
  o.search = t.search == "grid" ? vtsdm::Search::kGrid : vtsdm::Search::kContinuous;
  t.monotone = vm["monotone"].as<bool>();
  if (vm["full-sweep"].as<bool>()) o.prune_fraction = o.amplitude_tolerance = 0;
  t.track = vm["track"].as<std::string>();
  o.simulation.flexible_track = t.track != "rigid";  // a track file's own values are checked when it is read
  if (auto why = o.Validate(); !why.empty()) throw UsageError("thresholds: " + why);
  t.vehicle_files = vm["vehicle"].as<std::vector<std::string>>();
  if (vm.count("db")) t.db = vm["db"].as<std::string>();
  return t;
}

namespace {

// The options each output and stored table records.
nlohmann::json GridsJson(const ThresholdsOptions& t, const std::string& track_label) {
  const auto& o = t.thresholds;
  return {{"speeds_kmh", t.speeds_text}, {"wavelengths_m", t.wavelengths_text},
          {"amplitude_mm", t.amplitude_mm}, {"amplitudes_mm", t.amplitudes_text},
          {"allowable_ms2", o.allowable_acc_ms2}, {"protocol", t.protocol}, {"search", t.search},
          {"rounding", t.rounding}, {"round_mm", t.round_mm}, {"track", track_label}, {"waves", o.waves},
          {"direction", t.direction}, {"dt_s", o.simulation.newmark.dt_s}, {"prune_fraction", o.prune_fraction},
          {"transient_bound", o.transient_bound}, {"amplitude_tolerance", o.amplitude_tolerance},
          {"refine_evaluations", o.refine_evaluations}, {"monotone", t.monotone}};
}

app::ThresholdTables Compute(const std::vector<params::LoadedVehicle>& vehicles, const vtsdm::ThresholdOptions& options,
                             const Context& ctx) {
  std::unique_ptr<ThresholdProgress> show;
  app::ThresholdObserver observer;
  observer.begin = [&](std::size_t i) {
    show = std::make_unique<ThresholdProgress>(ctx, i + 1, vehicles.size(), vehicles[i].params.name);
  };
  observer.progress = [&](std::size_t done, std::size_t planned) { (*show)(done, planned); };
  observer.end = [&](std::size_t) { ctx.ProgressDone(); };
  return app::ComputeThresholdTables(vehicles, options, observer);
}

}  // namespace

int RunThresholds(const std::vector<std::string>& args, Context& ctx) {
  ThresholdsOptions t = ParseThresholds(args, ctx);
  auto& o = t.thresholds;
  const TrackChoice track = ApplyTrack(t.track, o.simulation);
  const std::string track_label = o.protocol == vtsdm::Protocol::kSteady ? "rigid (steady protocol)" : track.label;
  if (auto why = o.Validate(); !why.empty()) throw UsageError("thresholds: " + why);
  std::vector<params::LoadedVehicle> vehicles;
  for (const auto& path : t.vehicle_files) vehicles.push_back(LoadVehicle(path));
  if (t.db) {  // a database that cannot be written is named now, not after a sweep of minutes
    const app::BatchLock lock = app::BatchLock::ForWriter(*t.db, "thresholds");
    const store::Database check(*t.db);
  }

  trace::Mark("thresholds: sweep begun");
  const app::ThresholdTables tables = Compute(vehicles, o, ctx);
  ThresholdReport report{t, track_label, GridsJson(t, track_label), {{"vehicles", nlohmann::json::array()}, {"track", track.json}}};
  std::vector<nlohmann::json> vehicle_json;
  for (const auto& v : vehicles) vehicle_json.push_back(VehicleJson(v));
  for (const auto& v : vehicle_json) report.inputs["vehicles"].push_back(v);
  if (t.db) {
    const app::BatchLock lock = app::BatchLock::ForWriter(*t.db, "thresholds");  // one writer at a time
    store::Database db(*t.db);
    const app::ThresholdStoreRequest request{t.protocol, t.search, track_label, o.direction, t.monotone,
                                             report.grids, track.json, vehicle_json};
    for (const auto& s : app::StoreThresholdTables(db, vehicles, tables, request))
      ctx.Info(fmt::format("stored threshold table {} (\"{}\") in {}", s.id, s.name, db.path()));
  }
  PresentThresholds(tables, report, ctx);
  return 0;
}

}  // namespace trackwave::cli
