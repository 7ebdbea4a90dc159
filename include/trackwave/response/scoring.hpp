// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Response scoring: the chosen vehicle run over a measured record at each section's speed, the
/// predicted carbody response per section, and findings of kind "response" where it exceeds
/// the allowable (docs/analysis.md, "Response scoring"). A pure function of its inputs.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "trackwave/core/record.hpp"
#include "trackwave/response/input.hpp"
#include "trackwave/response/section_status.hpp"
#include "trackwave/scoring/analysis.hpp"
#include "trackwave/vtsdm/newmark_options.hpp"
#include "trackwave/vtsdm/track.hpp"
#include "trackwave/vtsdm/vehicle.hpp"

namespace trackwave::response {

enum class Engine { kFrf, kTime, kAuto };
const char* ToString(Engine e);
/// "frf", "time" or "auto"; ConfigError otherwise.
Engine ParseEngine(const std::string& text);

struct ResponseOptions {
  std::string vehicle_name;            ///< recorded with the results
  vtsdm::VehicleParameters vehicle;
  std::string track_name = "rigid";    ///< "rigid", "flexible" or the track file
  bool flexible_track = false;         ///< time engine: the flexible slab track (frf is always rigid rails)
  vtsdm::TrackParameters track;
  Engine engine = Engine::kFrf;
  InputOptions input;
  /// The paper's [a] = 1.0 m/s^2 for the vertical carbody acceleration; lateral 0.6 m/s^2 (the
  /// Chinese maintenance rules' class I carbody lateral value for 200-350 km/h lines, TG/GW
  /// 115-2012). Severity as the table scoring: ratio >= watch, exceed, urgent.
  double allowable_z_ms2 = 1.0;
  double allowable_y_ms2 = 0.6;
  scoring::AnalysisOptions sections;   ///< section length, severity ratios, min valid fraction
  scoring::SpeedSource speeds;
  /// Speeds are rounded to this step before the model runs (one model per distinct speed).
  double speed_step_kmh = 5.0;
  vtsdm::NewmarkOptions newmark;       ///< time engine
  std::string Validate() const;
};

struct SectionResponse {
  double section_start_m = 0, section_end_m = 0;
  double speed_ms = 0;                 ///< the speed the model ran at (rounded); NaN if none
  /// scored; or not scored: lead_in / lead_out (inside a segment's taper), no_data, no_speed,
  /// outside_model (the time engine's run left the model's range of validity: a wheelset beyond
  /// the flange clearance or a non-finite state), not_converged (time-engine steps did not
  /// converge). section_status.hpp.
  SectionStatus status = SectionStatus::kNoData;
  std::string reason;                  ///< why it is not scored (free text for people: not an enum)
  std::string engine;                  ///< "frf" or "time" (auto: the one whose values these are)
  double window_start_m = 0, window_end_m = 0;  ///< chainage range the maxima are taken over
  double valid_fraction = 0;           ///< share of the section's samples in the scored window
  long long bridged_samples = 0;       ///< masked samples bridged in the window
  /// Carbody: centre, above bogie 1, above bogie 2 (bogie 1 leads in the direction of travel).
  double max_acc_z_ms2[3] = {0, 0, 0}, max_acc_z_chainage_m[3] = {0, 0, 0};
  double max_acc_y_ms2[3] = {0, 0, 0}, max_acc_y_chainage_m[3] = {0, 0, 0};
  double sperling_wz_z = 0, sperling_wz_y = 0;
  double wb_rms_z_ms2 = 0, wd_rms_y_ms2 = 0;   ///< EN 12299 weighted r.m.s. at the centre
  /// EN 12299 mean comfort N_MV over the scored window (comfort.hpp, MeanComfortIndex), with its
  /// a_ZP95 (Wb) and a_YP95 (Wd); NaN with `n_mv_reason` when the window is shorter than 5 min.
  double n_mv = std::numeric_limits<double>::quiet_NaN();
  double a_zp95_ms2 = std::numeric_limits<double>::quiet_NaN(), a_yp95_ms2 = std::numeric_limits<double>::quiet_NaN();
  std::string n_mv_reason;
  /// Over the 8 wheels; Q/P over the wheels in contact (P > 0).
  double max_unloading_ratio = 0, max_q_over_p = 0, min_wheel_load_n = 0, max_rail_deflection_m = 0;
  /// Wheel lift [s]: how long at least one wheel was out of contact (P = 0) in the scored window
  /// (ResponseSeries::wheel_lift_s; 0: none).
  double wheel_lift_s = 0;
  double frf_max_acc_z_ms2 = 0;        ///< auto: the frf value that sent the section to the time engine
  std::optional<double> measured_max_acc_z_ms2, measured_max_acc_y_ms2, measured_corr_z, measured_corr_y;
  double ratio_z = 0, ratio_y = 0;     ///< max acc / allowable
  // Without a lateral input (no alignment) max_acc_y_ms2, its chainage, ratio_y, Sperling and
  // Wd lateral and max_q_over_p are NaN: not computed, never 0.
  int severity = 0;                    ///< of the larger ratio
};

/// The predicted carbody acceleration at the centre on the input grid of one segment, in the
/// recording's frame (lateral +y to the left of increasing chainage), for reports.
struct SegmentSeries {
  std::size_t segment_index = 0;
  double first_chainage_m = 0, direction = 1, spacing_m = 0.25, speed_ms = 0;
  std::vector<float> acc_z_ms2, acc_y_ms2;  ///< acc_y empty when the run has no alignment (not computed)
};

struct ResponseAnalysis {
  dsp::Band band;        ///< the response band: the carbody outputs
  dsp::Band wheel_band;  ///< the wheel-rail outputs (PreparedInput::wheel_band)
  TravelDirection travel = TravelDirection::kIncreasing;
  std::string engine, vehicle, track;
  double lead_in_m = 0;                    ///< taper at each segment end
  double settle_m = 0;                     ///< not scored after each lead-in (the carbody's build-up)
  CarbodySettling settling;                ///< where settle_m comes from (at the fastest section speed)
  double allowable_z_ms2 = 0, allowable_y_ms2 = 0;
  std::vector<SectionResponse> sections;
  std::vector<scoring::Finding> findings;  ///< kind "response"; value_m/limit_m hold m/s^2 here
  std::vector<SegmentSeries> series;       ///< at the most common section speed
  std::vector<std::string> warnings;
  long long outside_model_sections = 0;   ///< sections with status outside_model
  long long not_converged_sections = 0;   ///< sections with status not_converged
};

ResponseAnalysis ScoreResponse(const TrackRecord& record, const ResponseOptions& options);

}  // namespace trackwave::response
