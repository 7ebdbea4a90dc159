// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What `trackwave simulate` prints: the summary (table or JSON) of a sine run or of a measured
// run, and the time histories of --out (CSV). Private to the CLI.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "present/format.hpp"
#include "trackwave/app/simulate.hpp"

namespace trackwave::cli {

/// What every summary names: the vehicle, the speed, the track and the input files' JSON.
struct SimulateLabels {
  std::string vehicle;
  double speed_kmh = 0;
  std::string track;
  nlohmann::json inputs;  ///< {"vehicle", "track"}
};

/// --out of a sine run: the header, then one row per recorded sample.
void WriteSineHistoryHeader(std::ostream& out);
void WriteSineHistoryRow(std::ostream& out, const vtsdm::SimulationSample& s);
/// --out of a measured run: one row per recorded sample of every segment, in travel order.
void WriteMeasuredHistory(std::ostream& out, const response::MeasuredSimulation& m, double speed_ms, double record_every_s);

/// `input`: {"type": "sine", ...}.
void PresentSine(const app::SineRun& run, const SimulateLabels& labels, const nlohmann::json& input,
                 present::Format format, std::ostream& out);
/// `input`: {"type": "file" | "run", ...}; `source`: the file or "run ID", as the table names it.
void PresentMeasured(const app::MeasuredRun& run, const SimulateLabels& labels, nlohmann::json input, double section_m,
                     const std::string& source, present::Format format, std::ostream& out);

}  // namespace trackwave::cli
