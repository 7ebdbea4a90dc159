// SPDX-License-Identifier: GPL-3.0-or-later
#include "options/vehicle_track.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "trackwave/core/numbers.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/io/file_bytes.hpp"

namespace trackwave::cli {

namespace {

double ParseNumber(const std::string& item, const std::string& spec, const char* option) {
  if (const auto v = ParseReal(item)) return *v;
  throw UsageError(fmt::format("{} {}: \"{}\" is not a number (expected numbers separated by commas, or MIN:MAX:STEP)",
                               option, spec, item));
}

}  // namespace

std::vector<double> ParseNumberList(const std::string& spec, const char* option, bool allow_zero) {
  std::vector<double> out;
  std::stringstream items(spec);
  std::string item;
  while (std::getline(items, item, ',')) {
    if (item.find(':') == std::string::npos) {
      out.push_back(ParseNumber(item, spec, option));
      continue;
    }
    std::vector<double> parts;
    std::stringstream fields(item);
    std::string field;
    while (std::getline(fields, field, ':')) parts.push_back(ParseNumber(field, spec, option));
    if (parts.size() != 3 || !(parts[2] > 0) || !(parts[1] >= parts[0]))
      throw UsageError(fmt::format("{} {}: \"{}\": expected MIN:MAX:STEP with MIN <= MAX and STEP > 0", option, spec, item));
    const double count = std::floor((parts[1] - parts[0]) / parts[2] + 1e-6) + 1;
    if (count + static_cast<double>(out.size()) > 10000)
      throw UsageError(fmt::format("{} {}: more than 10000 values", option, spec));
    for (int i = 0; i < static_cast<int>(count); ++i) out.push_back(std::round((parts[0] + i * parts[2]) * 1e9) / 1e9);
  }
  if (out.empty()) throw UsageError(fmt::format("{}: empty list", option));
  for (double v : out)
    if (!(allow_zero ? v >= 0 : v > 0))
      throw UsageError(fmt::format("{} {}: {} is not a {} number", option, spec, v, allow_zero ? "non-negative" : "positive"));
  return out;
}

params::LoadedVehicle LoadVehicle(const std::string& path) { return params::LoadVehicleFile(path); }

nlohmann::json VehicleJson(const params::LoadedVehicle& vehicle) {
  return {{"name", vehicle.params.name},
          {"file", vehicle.path},
          {"sha256", vehicle.sha256},
          {"parameters", params::EffectiveVehicle(vehicle.params)}};
}

TrackChoice ApplyTrack(const std::string& track, vtsdm::SimulationOptions& so) {
  if (track == "rigid") {
    so.flexible_track = false;
    return {"rigid", {{"type", "rigid"}}};
  }
  so.flexible_track = true;
  if (track == "flexible") {
    so.track = vtsdm::TrackParameters{};
    return {"flexible (CRTS III defaults)",
            {{"type", "flexible"}, {"file", nullptr}, {"parameters", params::EffectiveTrack(so.track)}}};
  }
  std::string bytes;
  try {
    bytes = io::ReadFileBytes(track);
  } catch (const InputError& e) {
    throw UsageError(fmt::format("--track {}: expected rigid, flexible or a track file ({})", track, e.what()));
  }
  so.track = params::ParseTrackToml(bytes, track);
  return {"flexible (" + track + ")",
          {{"type", "flexible"},
           {"file", track},
           {"sha256", io::Sha256Hex(bytes)},
           {"parameters", params::EffectiveTrack(so.track)}}};
}

vtsdm::Direction ParseDirection(const std::string& direction) {
  if (direction == "vertical") return vtsdm::Direction::kVertical;
  if (direction == "lateral") return vtsdm::Direction::kLateral;
  throw UsageError(fmt::format("--direction {}: expected vertical or lateral", direction));
}

}  // namespace trackwave::cli
