// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The time engine (the full nonlinear model) over a measured record, segment by segment, for
/// `trackwave simulate --input FILE | --run ID`: the record is prepared by PrepareInput (the one
/// way measured geometry becomes model input), each prepared segment is run on its own from
/// static equilibrium, and every maximum is taken over the segment's scored window (outside the
/// lead-in and lead-out tapers), with the chainage where it occurs.
#include <limits>
#include <string>
#include <vector>

#include "trackwave/core/record.hpp"
#include "trackwave/response/input.hpp"
#include "trackwave/vtsdm/simulation.hpp"
#include "trackwave/vtsdm/response_model.hpp"
#include "trackwave/vtsdm/run_status.hpp"

namespace trackwave::response {

/// A maximum and the chainage of the carbody centre where it occurs.
struct Peak {
  double value = 0;
  double chainage_m = 0;
};

struct SegmentRun {
  std::size_t segment_index = 0;  ///< in the record
  double from_m = 0, to_m = 0;    ///< chainage of the first and last prepared sample, in travel order
  double lead_in_m = 0;           ///< taper at each end
  double settle_m = 0;            ///< after the lead-in, not scored: the carbody's build-up
  /// The scored window: chainage of the carbody centre from the end of the lead-in and the
  /// settling length to the start of the lead-out, in travel order.
  double window_from_m = 0, window_to_m = 0;
  double window_from_s = 0, window_to_s = 0;  ///< the same as running time from the segment's first sample
  long long samples = 0, bridged_samples = 0, bridged_in_window = 0;
  vtsdm::RunStatus status = vtsdm::RunStatus::kOk;  ///< the time engine's (vtsdm::SimulationResult)
  std::string message;
  long long steps = 0, not_converged_steps = 0;
  /// Over the window: largest magnitudes (min_wheel_load_n: the smallest value).
  Peak acc_z[3], acc_y[3];  ///< centre, above bogie 1 (leading), above bogie 2
  Peak unloading_ratio, q_over_p, min_wheel_load_n, rail_deflection_m;  ///< q_over_p: over the wheels in contact
  /// Wheel lift over the window: how long at least one wheel was out of contact (P = 0) [s], and
  /// the chainage (carbody centre) of the first grid point that saw it (NaN if none).
  double wheel_lift_s = 0;
  double wheel_lift_first_m = std::numeric_limits<double>::quiet_NaN();
  vtsdm::ResponseSeries series;  ///< on the prepared grid, in travel order (lateral in the travel frame)
  std::vector<unsigned char> bridged;  ///< on the same grid: 1 where a masked input sample was bridged
  double direction = 1;          ///< +1 travel with the chainage
  double spacing_m = 0.25;
};

struct MeasuredSimulation {
  dsp::Band band;        ///< the response band: the carbody outputs
  dsp::Band wheel_band;  ///< the wheel-rail outputs (PreparedInput::wheel_band)
  TravelDirection travel = TravelDirection::kIncreasing;
  bool has_lateral = false;
  std::vector<SegmentRun> segments;
  std::vector<std::string> warnings;  ///< from PrepareInput
  CarbodySettling settling;           ///< the settling time and the mode it comes from
};

/// One section of `section_m` on round chainage (as analyze's sections) within a segment's scored
/// window: the maxima over the window's samples that fall in it (carbody-centre chainage), the
/// same values analyze --vehicle gives the section. Lateral acceleration and Q/P are NaN without
/// a lateral input.
struct SimulatedSection {
  double section_start_m = 0, section_end_m = 0;
  std::size_t segment_index = 0;  ///< in the record
  double valid_fraction = 0;      ///< share of the section's samples in the segment's scored window
  vtsdm::RunStatus status = vtsdm::RunStatus::kOk;  ///< the segment run's
  Peak acc_z, acc_y, unloading_ratio, q_over_p, min_wheel_load_n, rail_deflection_m;
  double wheel_lift_s = 0;
};

/// The sections of every segment run whose scored window holds at least `min_valid_fraction` of
/// them (analyze's rule: scoring::AnalysisOptions::min_valid_fraction), in travel order.
std::vector<SimulatedSection> SimulatedSections(const MeasuredSimulation& m, double section_m, double min_valid_fraction);

/// Throws InputError when no segment is long enough to simulate, and what PrepareInput throws.
/// `options.speed_ms`, `newmark`, `flexible_track`, `track` are used; `sensors` and `on_sample` are not.
MeasuredSimulation SimulateRecord(const vtsdm::VehicleParameters& vehicle, const TrackRecord& record,
                                  const InputOptions& input, const vtsdm::SimulationOptions& options);

}  // namespace trackwave::response
