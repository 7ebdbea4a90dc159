// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Use case of `trackwave thresholds`: the sensitive wavelength and management amplitude tables
/// of one or more vehicles (vtsdm::ComputeThresholds), their envelope, their JSON (the output
/// and the stored provenance), and their conversion to stored threshold tables for analyze.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "trackwave/params/parameter_files.hpp"
#include "trackwave/scoring/tables.hpp"
#include "trackwave/store/database.hpp"
#include "trackwave/vtsdm/thresholds.hpp"

namespace trackwave::app {

struct ThresholdTables {
  std::vector<vtsdm::ThresholdResult> results;      ///< one per vehicle, in the order given
  std::vector<vtsdm::ThresholdRowResult> envelope;  ///< over the vehicles; empty for one vehicle
};

/// What a caller sees of a long computation (each may be empty): a vehicle's computation
/// starts, advances (runs done of planned), ends.
struct ThresholdObserver {
  std::function<void(std::size_t vehicle)> begin;
  std::function<void(std::size_t done, std::size_t planned)> progress;
  std::function<void(std::size_t vehicle)> end;
};

/// The tables of every vehicle with `options` (options.on_progress is replaced by the observer's).
/// Throws what vtsdm::ComputeThresholds throws.
ThresholdTables ComputeThresholdTables(const std::vector<params::LoadedVehicle>& vehicles,
                                       vtsdm::ThresholdOptions options, const ThresholdObserver& observer = {});

/// The amplitude a stored table uses from a computed row: the rounded management amplitude, or,
/// with `monotone`, the conservative one that never increases with speed.
double TableAmplitude(const vtsdm::ThresholdRowResult& row, bool monotone);
/// A computed row as a stored table's row: speed, sensitive wavelength, TableAmplitude.
scoring::ThresholdRow TableRow(const vtsdm::ThresholdRowResult& row, bool monotone);
scoring::ThresholdDirection TableDirection(vtsdm::Direction direction);

/// JSON of a row and of a vehicle's result (docs/commands.md "thresholds"), in the paper's units
/// (km/h, mm, m/s^2 per mm); NaN (a point not simulated) as null.
nlohmann::json ThresholdRowJson(const vtsdm::ThresholdRowResult& row, bool monotone);
nlohmann::json ThresholdResultJson(const vtsdm::ThresholdResult& result, bool monotone);

/// How the tables are stored: their labels, the options they were computed with (`grids`) and
/// the inputs (each vehicle's and the track's JSON) for the provenance.
struct ThresholdStoreRequest {
  std::string protocol;     ///< "paper" or "steady": in the table names
  std::string search;       ///< "continuous" or "grid"
  std::string track_label;  ///< as the output names the track
  vtsdm::Direction direction = vtsdm::Direction::kVertical;
  bool monotone = false;    ///< store the monotone amplitudes
  nlohmann::json grids;
  nlohmann::json track_json;
  std::vector<nlohmann::json> vehicle_json;  ///< one per vehicle
};
struct StoredThresholdTable {
  long long id = 0;
  std::string name;
};
/// Stores one table per vehicle ("NAME PROTOCOL") and, for several vehicles, their envelope
/// ("envelope PROTOCOL"), each unless a table of the same content is stored; all or none (one
/// transaction). Returns the tables in that order.
std::vector<StoredThresholdTable> StoreThresholdTables(store::Database& db,
                                                       const std::vector<params::LoadedVehicle>& vehicles,
                                                       const ThresholdTables& tables,
                                                       const ThresholdStoreRequest& request);

}  // namespace trackwave::app
