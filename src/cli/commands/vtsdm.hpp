// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The vehicle-track commands' parsed options: modal, response, simulate, thresholds. Each
// ParseX checks the command line and opens no file (a test calls it without a database or a
// vehicle file); RunX then loads the inputs, calls one use case in app/ and presents its result.
// Private to the CLI.
#include <optional>
#include <string>
#include <vector>

#include "common.hpp"
#include "present/format.hpp"
#include "trackwave/io/profile.hpp"
#include "trackwave/response/input.hpp"
#include "trackwave/vtsdm/simulation.hpp"
#include "trackwave/vtsdm/thresholds.hpp"

namespace trackwave::cli {

struct ModalOptions {
  std::string vehicle_file;
  present::Format format = present::Format::kTable;  ///< table or json
};
ModalOptions ParseModal(const std::vector<std::string>& args, Context& ctx);

struct ResponseOptions {
  std::string vehicle_file;
  std::vector<double> speeds_ms;
  std::vector<double> wavelengths_m;
  vtsdm::Direction direction = vtsdm::Direction::kVertical;
  std::string track = "rigid";  ///< rigid, flexible or a track file
  vtsdm::CarbodyPoint point{"point", 0, 0, 0};
  present::Format format = present::Format::kCsv;  ///< csv or json
};
ResponseOptions ParseResponse(const std::vector<std::string>& args, Context& ctx);

enum class SimulateInput { kSine, kFile, kRun };

struct SimulateOptions {
  std::string vehicle_file;
  std::string track;  ///< rigid, flexible or a track file (the default resolved: flexible for a sine, else rigid)
  double speed_kmh = 0;
  SimulateInput input = SimulateInput::kSine;
  /// --sine: the excitation (amplitude in metres) and the text the JSON echoes.
  vtsdm::SineExcitation sine;
  double sine_amplitude_mm = 0;
  std::string direction = "vertical";
  /// --input FILE: its reader profile (a built-in one, or --profile-file, read when the input is).
  std::string input_file;
  io::ReaderProfile reader_profile;
  std::optional<std::string> profile_file;
  bool recognise_profile = false;
  /// --run ID --db DB
  long long run_id = 0;
  std::string db;
  response::InputOptions input_options;  ///< --response-band, --travel
  double section_m = 200;
  double dt_s = 0.001;
  double record_every_s = 0.005;
  std::optional<std::string> out;  ///< --out: time histories (CSV)
  present::Format format = present::Format::kTable;  ///< table or json
};
SimulateOptions ParseSimulate(const std::vector<std::string>& args, Context& ctx);

struct ThresholdsOptions {
  std::vector<std::string> vehicle_files;
  vtsdm::ThresholdOptions thresholds;  ///< without the track (read when the vehicles are)
  std::string track = "flexible";
  std::string protocol = "paper", search = "continuous", rounding = "floor", direction = "vertical";
  std::string speeds_text, wavelengths_text, amplitudes_text;  ///< as given (the outputs echo them)
  double amplitude_mm = 2, round_mm = 1;
  bool monotone = false;
  std::optional<std::string> db;
  present::Format format = present::Format::kJson;  ///< json, csv, markdown or table
};
ThresholdsOptions ParseThresholds(const std::vector<std::string>& args, Context& ctx);

/// The --format choices of simulate's summary and of the threshold tables (the first the default).
present::OutputKind SimulateSummary();
present::OutputKind ThresholdTablesOutput();

}  // namespace trackwave::cli
