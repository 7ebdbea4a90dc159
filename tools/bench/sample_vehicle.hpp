// SPDX-License-Identifier: GPL-3.0-or-later
// The bundled CRH380, read once, for the benchmarks.
#pragma once
#include <string>

#include "trackwave/io/file_bytes.hpp"
#include "trackwave/params/parameter_files.hpp"

namespace bench {

inline const trackwave::vtsdm::VehicleParameters& Crh380() {
  static const auto p = trackwave::params::ParseVehicleToml(
      trackwave::io::ReadFileBytes(std::string(TRACKWAVE_SOURCE_DIR) + "/sample_data/vehicles/crh380.toml"), "crh380");
  return p;
}

}  // namespace bench
