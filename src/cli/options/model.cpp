// SPDX-License-Identifier: GPL-3.0-or-later
#include "options/model.hpp"

#include <fmt/format.h>

#include "trackwave/core/error.hpp"
#include "trackwave/dsp/bandpass.hpp"
#include "usage_error.hpp"

namespace trackwave::cli {

std::string TravelOption(const std::string& travel) {
  if (travel != "increasing" && travel != "decreasing")
    throw UsageError(fmt::format("--travel {}: expected increasing or decreasing", travel));
  return travel;
}

std::string ResponseBandOption(const std::string& band) {
  try {
    dsp::ParseBand(band, Channel::kLlLeft);
  } catch (const ConfigError& e) {
    throw UsageError(std::string("--response-band: ") + e.what());
  }
  return band;
}

}  // namespace trackwave::cli
