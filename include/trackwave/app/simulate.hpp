// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Use case of `trackwave simulate`: a time-domain run of the full vehicle model over a sine
/// (vtsdm::SimulateSine) or over a measured record, segment by segment (response::SimulateRecord),
/// and the rules that turn the runs into the command's summary: where the carbody sensors sit,
/// the short-sine check, which status wins across segments and which segment holds each
/// run-wide maximum. Pure: the caller loads the vehicle, the track and the record.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "trackwave/core/record.hpp"
#include "trackwave/response/simulate.hpp"
#include "trackwave/vtsdm/simulation.hpp"
#include "trackwave/vtsdm/run_status.hpp"

namespace trackwave::app {

/// The carbody points a sine run records besides the centre: above each bogie centre, at
/// +-l_b (half the bogie spacing) forward of the centre of gravity, on the centre line.
std::vector<vtsdm::CarbodyPoint> AboveBogieSensors(const vtsdm::VehicleParameters& vehicle);

/// `trackwave simulate --sine`: the excitation and the run's options (the sensors are set by
/// SimulateSineRun; `options.on_sample` receives the recorded samples, if set).
struct SineRequest {
  vtsdm::SineExcitation excitation;   ///< amplitude in metres
  vtsdm::SimulationOptions options;
};

struct SineRun {
  vtsdm::SimulationResult result;
  /// The steady-state carbody acceleration of the linearised vehicle on rigid rails [m/s^2].
  double steady_acc_ms2 = 0;
  std::vector<std::string> warnings;  ///< the short-sine check
  double run_from_m = 0, run_to_m = 0;  ///< lead wheelset positions of the whole run (wheel and rail maxima)
};

/// The short-sine check: the a_max window (the last 3 waves before the leading wheelset leaves
/// the sine) still holds the entry transient when the waves before it do not cover the vehicle
/// (bogie spacing + wheelset spacing). The warning, or nothing.
std::optional<std::string> ShortSineWarning(const vtsdm::VehicleParameters& vehicle, const vtsdm::SineExcitation& sine,
                                            double steady_acc_ms2, double simulated_acc_ms2);

/// Runs the sine with the sensors above the bogies. Throws what vtsdm::SimulateSine throws.
SineRun SimulateSineRun(const vtsdm::VehicleParameters& vehicle, SineRequest request);

/// Which status wins across the segments of a measured run: leaving the model's range is named
/// first (the cause when both happen), then not converging; ok when every segment is ok. The
/// message counts the segments of each.
struct CombinedStatus {
  vtsdm::RunStatus status = vtsdm::RunStatus::kOk;
  std::string message;
};
CombinedStatus CombineSegmentStatus(const std::vector<response::SegmentRun>& segments);

/// The run-wide maxima of a measured run: for each quantity, the index (in
/// MeasuredSimulation::segments) of the usable segment that holds it, over the segments that
/// ended ok (nullopt when none did).
enum class Maximum { kAccZ, kAccY, kUnloadingRatio, kQOverP, kMinWheelLoad, kRailDeflection };
inline constexpr std::size_t kMaxima = 6;
struct WorstSegments {
  std::array<std::optional<std::size_t>, kMaxima> segment;  ///< indexed by Maximum
  double wheel_lift_s = 0;  ///< summed over the usable segments
  bool any_usable = false;
  const std::optional<std::size_t>& operator[](Maximum m) const { return segment[static_cast<std::size_t>(m)]; }
};
/// The peak of quantity `m` in segment `s` (min_wheel_load_n for kMinWheelLoad: the smallest).
const response::Peak& PeakOf(const response::SegmentRun& s, Maximum m);
WorstSegments SelectWorstSegments(const response::MeasuredSimulation& run);

/// `trackwave simulate --input FILE | --run ID`.
struct MeasuredRequest {
  response::InputOptions input;     ///< response band, travel
  vtsdm::SimulationOptions options;  ///< speed, time step, track
  double section_m = 200;            ///< length of the per-section maxima
  double min_valid_fraction = 0;     ///< of a section (analyze's rule)
};
struct MeasuredRun {
  response::MeasuredSimulation simulation;
  CombinedStatus status;
  WorstSegments worst;
  std::vector<response::SimulatedSection> sections;
};
/// Throws what response::SimulateRecord throws (InputError, ConfigError).
MeasuredRun SimulateMeasuredRun(const vtsdm::VehicleParameters& vehicle, const TrackRecord& record,
                                const MeasuredRequest& request);

}  // namespace trackwave::app
