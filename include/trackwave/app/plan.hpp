// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Use case: a fastener-adjustment plan of a stored run (docs/model.md, "Adjustment plans";
/// docs/commands.md, "plan"): the targets from the run's analysis (thresholds per section
/// speed, defect limits), a plan-targets file and the track file's fastening, the plan of each
/// plane (plan::SolvePlane), the vehicle model's check before and after, and the stored plan.
#include <optional>
#include <string>
#include <vector>

#include "trackwave/app/analyse.hpp"
#include "trackwave/plan/plan.hpp"
#include "trackwave/store/database.hpp"

namespace trackwave::report {
struct ReportInput;
}

namespace trackwave::app {

/// The targets beyond the tables (defaults documented in docs/model.md; a plan-targets file,
/// TOML, overrides each): fractions of the tables' values and the chord and coupling limits.
struct PlanTargets {
  double sensitive_fraction = 0.5;  ///< of the management amplitude, at most 1
  double defect_fraction = 1.0;     ///< of the alert limit, at most 1
  double chord_30m_limit_m = 0.002; ///< 30 m chord, points 5 m apart (TB 10754)
  double chord_300m_limit_m = 0.010;///< 300 m chord, points 150 m apart (TB 10754)
  double cross_level_limit_m = 0.004;
  double gauge_limit_m = 0.004;
  std::string file;  ///< the targets file ("" = the defaults)
};
/// Reads a plan-targets file: keys sensitive_fraction, defect_fraction, chord_30m_mm,
/// chord_300m_mm, cross_level_mm, gauge_mm; unknown keys and looser-than-the-table fractions
/// (> 1) are refused (ConfigError naming the file, line, key and value).
PlanTargets LoadPlanTargets(const std::string& path);
PlanTargets ParsePlanTargets(const std::string& text, const std::string& origin);

struct PlanRequest {
  long long run_id = 0;
  std::optional<double> from_m, to_m;      ///< default: the run's first segment
  std::optional<std::string> track_file;   ///< the fastening's ranges; default the slab track's
  plan::Objective objective = plan::Objective::kTotal;
  std::optional<std::string> targets_file;
  AnalysisRequest analysis;                ///< thresholds, limits, speeds; vehicle_file: the model check
  bool store = true;
  /// Also store the adjusted geometry as a planned run (db/027) derived from the run, in the
  /// same transaction as the plan.
  bool as_run = false;
};

struct PlanFastener {
  double chainage_m = 0;
  std::string plane;  ///< vertical, lateral
  int rail = 0;       ///< 0 left, 1 right
  double adjustment_m = 0;
};

struct PlanPlane {
  std::string plane;
  plan::PlaneResult result;
};

/// The predicted carbody acceleration of a section, before and after (NaN: not scored).
struct PlanSectionResponse {
  double start_m = 0, end_m = 0;
  double before_ms2 = 0, after_ms2 = 0;
};

struct PlanOutcome {
  long long plan_id = 0;  ///< 0: not stored
  long long run_id = 0;
  long long planned_run_id = 0;  ///< the planned run stored (request.as_run), else 0
  double from_m = 0, to_m = 0;
  plan::Objective objective = plan::Objective::kTotal;
  std::vector<PlanPlane> planes;
  std::vector<PlanFastener> rows;  ///< the fasteners adjusted (nonzero), by plane, rail, chainage
  long long touched = 0;           ///< fasteners with an adjustment in either plane, per rail
  double total_m = 0;              ///< sum of |adjustment|
  double longest_stretch_m = 0;    ///< the longest run of consecutive fasteners worked on
  double fastener_spacing_m = 0;   ///< of the track file (or the default slab track)
  std::string vehicle;
  double allowable_ms2 = 0;
  std::vector<PlanSectionResponse> response;
  /// Each target not met after the plan, and the model's sections above the allowable:
  /// "sensitive S110, left rail: 2.4 mm at 1002.0 m, target 2 mm (0.4 mm over)".
  std::vector<std::string> failures;
  std::vector<std::string> warnings;
  bool Feasible() const { return failures.empty(); }
  std::string summary_json;  ///< stored with the plan
};

/// Plans, checks and (request.store) stores. Throws InputError (no such run, a planned run, no
/// level channels, the range outside the run or across a gap) or ConfigError (bad track,
/// targets or tables) before anything is stored.
PlanOutcome MakePlan(store::Database& db, const PlanRequest& request);

/// The report's part of plans (src/app/plan_report.cpp): a planned run's mark (in.planned),
/// and the run's newest plan with the record before and after it (in.plan).
void AddPlanToReport(const store::Database& db, const store::RunSummary& run, report::ReportInput& in);


/// The kind of fitting for an adjustment: "shim +3 mm" (vertical), "block -2 mm" (lateral).
std::string Fitting(const std::string& plane, double adjustment_m);

}  // namespace trackwave::app
