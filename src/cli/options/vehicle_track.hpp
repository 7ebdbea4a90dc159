// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Options shared by the vehicle-track commands (modal, response, simulate, thresholds): number
// lists, vehicle and track files, direction.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common.hpp"
#include "trackwave/params/parameter_files.hpp"
#include "trackwave/vtsdm/simulation.hpp"

namespace trackwave::cli {

/// A list of numbers: items separated by commas, each a number or a range MIN:MAX:STEP
/// (inclusive within a millionth of a step): "5,10,20", "40:200:10", "200:300:10,350". Every
/// value must be > 0 (or >= 0 with `allow_zero`); a bad item is a UsageError naming `option`.
std::vector<double> ParseNumberList(const std::string& spec, const char* option, bool allow_zero = false);

/// A vehicle file; what a JSON output records of it: file, SHA-256 and the effective values.
params::LoadedVehicle LoadVehicle(const std::string& path);
nlohmann::json VehicleJson(const params::LoadedVehicle& vehicle);

/// What --track selected, for the outputs.
struct TrackChoice {
  std::string label;   ///< "rigid", "flexible (CRTS III defaults)", "flexible (FILE)"
  nlohmann::json json;  ///< {"type", "file", "sha256", "parameters"}
};
/// --track rigid | flexible | FILE.toml into the simulation options.
TrackChoice ApplyTrack(const std::string& track, vtsdm::SimulationOptions& so);

vtsdm::Direction ParseDirection(const std::string& direction);

}  // namespace trackwave::cli
