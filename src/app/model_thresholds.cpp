// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/app/model_thresholds.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "trackwave/app/builtin_data.hpp"
#include "trackwave/app/thresholds.hpp"
#include "trackwave/app/tables.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/core/version.hpp"
#include "trackwave/io/file_bytes.hpp"
#include "trackwave/vtsdm/thresholds.hpp"

namespace trackwave::app {

namespace {

// The `thresholds` command's defaults (docs/commands.md): paper protocol on the flexible track
// (CRTS III defaults), 40-200 m every 10 m at 2 mm, amplitudes 1-6 mm, the continuous search,
// floor rounding to 1 mm.
vtsdm::ThresholdOptions DefaultOptions(scoring::ThresholdDirection direction, double allowable_ms2) {
  vtsdm::ThresholdOptions o;
  for (double l = 40; l <= 200 + 1e-9; l += 10) o.wavelengths_m.push_back(l);
  for (double a = 1; a <= 6 + 1e-9; a += 1) o.amplitudes_m.push_back(units::MmToM(a));
  o.sweep_amplitude_m = units::MmToM(2);
  o.allowable_acc_ms2 = allowable_ms2;
  o.protocol = vtsdm::Protocol::kPaper;
  o.search = vtsdm::Search::kContinuous;
  o.rounding = vtsdm::Rounding::kFloor;
  o.round_step_m = units::MmToM(1);
  o.direction = direction == scoring::ThresholdDirection::kLateral ? vtsdm::Direction::kLateral : vtsdm::Direction::kVertical;
  o.simulation.flexible_track = true;
  o.simulation.track = vtsdm::TrackParameters{};
  return o;
}

const char* kComputation =
    "paper protocol, flexible track (CRTS III defaults), wavelengths 40-200 m every 10 m at 2 mm, amplitudes 1-6 mm, "
    "continuous search, floor rounding to 1 mm";

long long SpeedKey(double speed_ms) { return std::llround(units::MsToKmh(speed_ms) * 10); }

// A model row is computed at the section speed rounded to 5 km/h.
double RoundedSpeed(double speed_ms) { return units::KmhToMs(5 * std::round(units::MsToKmh(speed_ms) / 5)); }

// The row of `options` at one speed, with the computation's warnings.
ModelRow ComputeRow(const vtsdm::VehicleParameters& vehicle, vtsdm::ThresholdOptions options, double speed_ms,
                    std::vector<std::string>* warnings = nullptr) {
  options.speeds_ms = {speed_ms};
  const auto result = vtsdm::ComputeThresholds(vehicle, options);
  const auto& r = result.rows.at(0);
  ModelRow m;
  m.row = TableRow(r, false);
  m.amplitude_m = r.management_amplitude_m;
  m.linear_factor_per_s2 = r.linear_factor_per_s2;
  m.grid_wavelength_m = r.sensitive_wavelength_grid_m;
  m.grid_amplitude_m = r.management_amplitude_grid_m;
  if (warnings) *warnings = result.warnings;
  return m;
}

}  // namespace

params::LoadedVehicle BundledVehicle() {
  const auto& text = BuiltinVehicles().at(0).text;
  params::LoadedVehicle v;
  v.path = "bundled " + BuiltinVehicles().at(0).name;
  v.params = params::ParseVehicleToml(text, v.path);
  v.sha256 = io::Sha256Hex(text);
  return v;
}

bool IsPaperTable(const scoring::ThresholdTable& table) {
  static const std::string paper =
      ThresholdContentSha256(scoring::ParseThresholdCsv(BuiltinThresholdTables().at(0).text, "the paper's Table 3"));
  return ThresholdContentSha256(table) == paper;
}

ModelThresholds::ModelThresholds(params::LoadedVehicle vehicle, scoring::ThresholdDirection direction,
                                 double allowable_ms2)
    : vehicle_(std::move(vehicle)), direction_(direction), allowable_ms2_(allowable_ms2) {
  key_ = io::Sha256Hex(fmt::format("trackwave model threshold row 1\nvehicle {}\ndirection {}\n[a] {:.12g}\n{}\n",
                                   vehicle_.sha256, direction_ == scoring::ThresholdDirection::kLateral ? "lateral" : "vertical",
                                   allowable_ms2_, kComputation));
}

void ModelThresholds::Load(const store::Database& db) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [table, provenance] : db.LoadModelThresholdTables(key_)) {
    const auto p = nlohmann::json::parse(provenance, nullptr, false);
    if (table.rows.size() != 1 || !p.is_object() || !p.contains("management_amplitude_mm") ||
        !p.contains("linear_factor_ms2_per_mm"))
      continue;  // not a row this build made: computed again
    ModelRow m;
    m.row = table.rows[0];
    m.amplitude_m = units::MmToM(p["management_amplitude_mm"].get<double>());
    m.linear_factor_per_s2 = p["linear_factor_ms2_per_mm"].get<double>() * 1e3;
    m.table = table;
    m.provenance_json = provenance;
    rows_[SpeedKey(m.row.speed_ms)] = std::move(m);
  }
}

ModelRow ModelThresholds::Row(double speed_ms) {
  const double rounded_ms = RoundedSpeed(speed_ms);
  std::lock_guard<std::mutex> lock(mutex_);  // each speed computed once: the others wait for it
  const long long k = SpeedKey(rounded_ms);
  if (auto it = rows_.find(k); it != rows_.end()) return it->second;
  std::vector<std::string> warnings;
  ModelRow m = ComputeRow(vehicle_.params, DefaultOptions(direction_, allowable_ms2_), rounded_ms, &warnings);
  m.table.name = fmt::format("{} model {:g} km/h", vehicle_.params.name, units::MsToKmh(rounded_ms));
  m.table.source = fmt::format("trackwave {} vehicle model row: {} ({}, sha256 {}); {}; [a] = {:g} m/s^2", Version(),
                               vehicle_.params.name, vehicle_.path, vehicle_.sha256.substr(0, 12), kComputation, allowable_ms2_);
  m.table.direction = direction_;
  m.table.rows = {m.row};
  m.table.model_key = key_;
  m.provenance_json = nlohmann::json{{"model_key", key_},
                                     {"vehicle", vehicle_.params.name},
                                     {"vehicle_file", vehicle_.path},
                                     {"vehicle_sha256", vehicle_.sha256},
                                     {"computation", kComputation},
                                     {"allowable_ms2", allowable_ms2_},
                                     {"speed_kmh", units::MsToKmh(rounded_ms)},
                                     {"sensitive_wavelength_m", m.row.sensitive_wavelength_m},
                                     {"sensitive_wavelength_grid_m", m.grid_wavelength_m},
                                     {"management_amplitude_mm", units::MToMm(m.amplitude_m)},
                                     {"management_amplitude_grid_mm", units::MToMm(m.grid_amplitude_m)},
                                     {"linear_factor_ms2_per_mm", m.linear_factor_per_s2 * 1e-3},
                                     {"warnings", warnings}}
                          .dump();
  unstored_.push_back(k);
  ++computed_;
  return rows_[k] = std::move(m);
}

ModelRow ModelThresholds::CheckRow(double speed_ms) {
  const double rounded_ms = RoundedSpeed(speed_ms);
  std::lock_guard<std::mutex> lock(mutex_);
  const long long k = SpeedKey(rounded_ms);
  if (auto it = check_rows_.find(k); it != check_rows_.end()) return it->second;
  auto o = DefaultOptions(direction_, allowable_ms2_);
  o.protocol = vtsdm::Protocol::kSteady;
  o.simulation.flexible_track = false;
  return check_rows_[k] = ComputeRow(vehicle_.params, o, rounded_ms);
}

void ModelThresholds::StoreNew(store::Database& db) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (long long k : unstored_) StoreThresholdTableOnce(db, rows_.at(k).table, rows_.at(k).provenance_json);
  unstored_.clear();
}

}  // namespace trackwave::app
