// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/app/thresholds.hpp"

#include <fmt/format.h>

#include <cmath>

#include "trackwave/app/model_response.hpp"
#include "trackwave/app/tables.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/core/version.hpp"

namespace trackwave::app {

namespace {

using units::MToMm;

// NaN (a point not simulated, a run not used) as null.
nlohmann::json Number(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }

nlohmann::json SweepJson(const vtsdm::SweepPoint& s) {
  return {{"speed_kmh", SpeedKmh(s.speed_ms)}, {"wavelength_m", s.wavelength_m}, {"a_max_ms2", Number(s.a_max_ms2)},
          {"steady_a_max_ms2", s.steady_a_max_ms2}, {"simulated", s.simulated},
          // `converged` (docs/commands.md): true for a run that ended ok, false for one whose
          // steps did not converge, null for a run that left the model (its steps converged on a
          // state the model does not describe) or was not simulated; `status` says which (null
          // when not simulated).
          {"converged", !s.simulated || s.status == vtsdm::RunStatus::kOutsideModel
                            ? nlohmann::json()
                            : nlohmann::json(s.status == vtsdm::RunStatus::kOk)},
          {"status", s.simulated ? nlohmann::json(ToString(s.status)) : nlohmann::json()}};
}

scoring::ThresholdTable MakeTable(const std::string& name, const std::string& source, vtsdm::Direction direction,
                                  const std::vector<vtsdm::ThresholdRowResult>& rows, bool monotone) {
  scoring::ThresholdTable t;
  t.name = name;
  t.source = source;
  t.direction = TableDirection(direction);
  for (const auto& r : rows) t.rows.push_back(TableRow(r, monotone));
  return t;
}

}  // namespace

ThresholdTables ComputeThresholdTables(const std::vector<params::LoadedVehicle>& vehicles,
                                       vtsdm::ThresholdOptions options, const ThresholdObserver& observer) {
  ThresholdTables tables;
  options.on_progress = observer.progress;
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    if (observer.begin) observer.begin(i);
    tables.results.push_back(vtsdm::ComputeThresholds(vehicles[i].params, options));
    if (observer.end) observer.end(i);
  }
  if (tables.results.size() > 1) tables.envelope = vtsdm::Envelope(tables.results);
  return tables;
}

double TableAmplitude(const vtsdm::ThresholdRowResult& row, bool monotone) {
  return monotone ? row.management_amplitude_monotone_m : row.management_amplitude_rounded_m;
}

scoring::ThresholdRow TableRow(const vtsdm::ThresholdRowResult& row, bool monotone) {
  return {row.speed_ms, row.sensitive_wavelength_m, TableAmplitude(row, monotone)};
}

scoring::ThresholdDirection TableDirection(vtsdm::Direction direction) {
  return direction == vtsdm::Direction::kLateral ? scoring::ThresholdDirection::kLateral
                                                 : scoring::ThresholdDirection::kVertical;
}

nlohmann::json ThresholdRowJson(const vtsdm::ThresholdRowResult& r, bool monotone) {
  nlohmann::json j{{"speed_kmh", SpeedKmh(r.speed_ms)},
                   {"sensitive_wavelength_m", r.sensitive_wavelength_m},
                   {"sensitive_wavelength_continuous_m", r.sensitive_wavelength_continuous_m},
                   {"sensitive_wavelength_grid_m", r.sensitive_wavelength_grid_m},
                   {"a_max_ms2", r.a_max_ms2},
                   {"linear_factor_ms2_per_mm", r.linear_factor_per_s2 * 1e-3},
                   {"linearity_r2", r.linearity_r2},
                   {"management_amplitude_mm", MToMm(r.management_amplitude_m)},
                   {"management_amplitude_rounded_mm", MToMm(r.management_amplitude_rounded_m)},
                   {"a_max_at_rounded_ms2", r.a_max_at_rounded_ms2},
                   {"management_amplitude_grid_mm", Number(MToMm(r.management_amplitude_grid_m))},
                   {"management_amplitude_continuous_mm", Number(MToMm(r.management_amplitude_continuous_m))},
                   {"search_difference", r.search_difference.empty() ? nlohmann::json() : nlohmann::json(r.search_difference)}};
  if (monotone) j["management_amplitude_monotone_mm"] = MToMm(r.management_amplitude_monotone_m);
  return j;
}

nlohmann::json ThresholdResultJson(const vtsdm::ThresholdResult& t, bool monotone) {
  nlohmann::json rows = nlohmann::json::array(), sweep = nlohmann::json::array();
  for (const auto& r : t.rows) rows.push_back(ThresholdRowJson(r, monotone));
  for (const auto& s : t.sweep) sweep.push_back(SweepJson(s));
  const auto& g = t.regression;
  // Equation 7 in the paper's units: k [m/s^2 per mm] against v' [km/h].
  nlohmann::json reg{{"a_max_per_wavelength", g.a_max_per_wavelength},
                     {"a_max_r2", g.a_max_r2},
                     {"k_slope", g.k_slope * 1e-3 / units::kKmhPerMetresPerSecond},
                     {"k_intercept", g.k_intercept * 1e-3},
                     {"k_r2", g.k_r2}};
  return {{"vehicle", t.vehicle}, {"rows", rows}, {"regression", reg}, {"sweep", sweep}, {"warnings", t.warnings}};
}

std::vector<StoredThresholdTable> StoreThresholdTables(store::Database& db,
                                                       const std::vector<params::LoadedVehicle>& vehicles,
                                                       const ThresholdTables& tables,
                                                       const ThresholdStoreRequest& request) {
  const std::string source = fmt::format("trackwave {} thresholds ({} protocol, {} search, {} track)", Version(),
                                         request.protocol, request.search, request.track_label);
  std::vector<StoredThresholdTable> stored;
  auto store = [&](const std::string& name, const std::vector<vtsdm::ThresholdRowResult>& rows,
                   const nlohmann::json& provenance) {
    const auto table = MakeTable(name, source, request.direction, rows, request.monotone);
    stored.push_back({StoreThresholdTableOnce(db, table, provenance.dump()), name});
  };
  store::WriteTransaction transaction(db);
  nlohmann::json all_vehicles = nlohmann::json::array();
  for (std::size_t i = 0; i < tables.results.size(); ++i) {
    const auto& v = vehicles.at(i);
    nlohmann::json provenance{{"vehicle", v.params.name},
                              {"vehicle_file", v.params.source},
                              {"vehicle_sha256", v.sha256},
                              {"grids", request.grids},
                              {"result", ThresholdResultJson(tables.results[i], request.monotone)},
                              {"inputs", {{"vehicle", request.vehicle_json.at(i)}, {"track", request.track_json}}}};
    all_vehicles.push_back({{"vehicle", v.params.name}, {"vehicle_sha256", v.sha256}});
    store(fmt::format("{} {}", v.params.name, request.protocol), tables.results[i].rows, provenance);
  }
  if (!tables.envelope.empty()) {
    nlohmann::json inputs{{"vehicles", request.vehicle_json}, {"track", request.track_json}};
    store(fmt::format("envelope {}", request.protocol), tables.envelope,
          {{"vehicles", all_vehicles}, {"grids", request.grids}, {"inputs", inputs}});
  }
  transaction.Commit();
  return stored;
}

}  // namespace trackwave::app
