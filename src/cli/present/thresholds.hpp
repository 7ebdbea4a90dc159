// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What `trackwave thresholds` prints: JSON, CSV, Markdown or an aligned table of each vehicle's
// rows, its regression and warnings, and the envelope. Private to the CLI.
#include <nlohmann/json.hpp>
#include <string>

#include "common.hpp"
#include "trackwave/app/thresholds.hpp"
#include "commands/vtsdm.hpp"

namespace trackwave::cli {

struct ThresholdReport {
  const ThresholdsOptions& options;
  std::string track_label;
  nlohmann::json grids;   ///< the options the tables were computed with
  nlohmann::json inputs;  ///< {"vehicles": [...], "track": ...}
};

/// The tables in options.format on ctx.out (JSON: the warnings on ctx's info stream).
void PresentThresholds(const app::ThresholdTables& tables, const ThresholdReport& report, const Context& ctx);

}  // namespace trackwave::cli
