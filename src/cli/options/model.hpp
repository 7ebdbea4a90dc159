// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Options of the vehicle model shared by analyze, batch and the vehicle-track commands:
// --travel, --response-band; each checked in one place (errors name the option and the value).
#include <string>

namespace trackwave::cli {

/// --travel increasing|decreasing, returned as given; UsageError otherwise.
std::string TravelOption(const std::string& travel);
/// --response-band MIN:MAX (or a band name), returned as given once dsp::ParseBand accepts it;
/// UsageError "--response-band: ..." otherwise.
std::string ResponseBandOption(const std::string& band);

}  // namespace trackwave::cli
