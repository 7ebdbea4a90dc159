// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/app/response.hpp"
#include "trackwave/app/item_policy.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "trackwave/app/align.hpp"
#include "trackwave/app/speed_unit.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/params/parameter_files.hpp"

namespace trackwave::app {

ResponsePlan MakeResponsePlan(const ResponseRequest& req, const AnalysisPlan& analysis) {
  ResponsePlan plan;
  auto& o = plan.options;
  const auto vehicle = params::LoadVehicleFile(req.vehicle_file);
  o.vehicle = vehicle.params;
  o.vehicle_name = req.vehicle_file;
  plan.vehicle_sha256 = vehicle.sha256;
  std::string track_sha;
  if (req.track == "rigid") {
    o.flexible_track = false;
  } else if (req.track == "flexible") {
    o.flexible_track = true;
    o.track_name = "flexible";
  } else {
    const auto track = params::LoadTrackFile(req.track);
    o.flexible_track = true;
    o.track = track.params;
    o.track_name = req.track;
    track_sha = track.sha256;
  }
  o.engine = response::ParseEngine(req.engine);
  if (req.response_band) o.input.band = dsp::ParseBand(*req.response_band, Channel::kLlLeft);
  if (req.travel) o.input.travel = response::ParseTravel(*req.travel);
  o.allowable_z_ms2 = req.allowable_z_ms2;
  o.allowable_y_ms2 = req.allowable_y_ms2;
  o.sections = analysis.options;
  o.speeds = analysis.speeds;
  if (auto why = o.Validate(); !why.empty()) throw ConfigError("response scoring: " + why);
  nlohmann::json config{{"vehicle", req.vehicle_file},
                        {"vehicle_sha256", plan.vehicle_sha256},
                        {"track", req.track},
                        {"track_sha256", track_sha},
                        {"engine", req.engine},
                        {"response_band", req.response_band.value_or("default")},
                        {"travel", req.travel.value_or("recorded")},
                        {"allowable_z_ms2", req.allowable_z_ms2},
                        {"allowable_y_ms2", req.allowable_y_ms2},
                        {"speed_step_kmh", o.speed_step_kmh},
                        {"section_m", o.sections.section_m}};
  plan.config_json = config.dump();
  return plan;
}

response::ResponseAnalysis ScoreRunResponse(const TrackRecord& record, const ResponsePlan& plan) {
  std::string warning;
  auto options = plan.options;
  options.speeds = SpeedsFor(record, plan.options.speeds, &warning);
  auto result = response::ScoreResponse(record, options);
  if (!warning.empty()) result.warnings.insert(result.warnings.begin(), warning);
  return result;
}

long long StoreRunResponse(store::Database& db, long long analysis_id, long long run_id,
                           const response::ResponseAnalysis& result, const ResponsePlan& plan) {
  // The wheel-rail band as run (docs/model.md "Wheel-rail outputs"), beside the request.
  nlohmann::json config = nlohmann::json::parse(plan.config_json);
  config["wheel_band_m"] = {result.wheel_band.min_wavelength_m, result.wheel_band.max_wavelength_m};
  config["wheel_processing"] = response::kWheelProcessing;
  // Not a column (lead_in_m is): the settling length after the taper, for `sections` to state the
  // real unscored length at each segment start (docs/analysis.md "Lead-in and settling").
  config["settle_m"] = result.settle_m;
  return db.StoreResponse(analysis_id, run_id, result, plan.vehicle_sha256, config.dump());
}

std::vector<RunScore> ScoreRuns(store::Database& db, const std::vector<long long>& run_ids, const AnalysisPlan& plan,
                                const std::optional<ResponsePlan>& response_plan,
                                const std::function<void(std::size_t, std::size_t, long long)>& progress) {
  std::vector<RunScore> out;
  for (std::size_t k = 0; k < run_ids.size(); ++k) {
    if (progress) progress(k, run_ids.size(), run_ids[k]);
    RunScore s;
    s.run_id = run_ids[k];
    try {
      if (!db.GetRun(s.run_id)) throw InputError(fmt::format("{}: no run with id {}", db.path(), s.run_id));
      bool aligned = false;
      const TrackRecord record = LoadAlignedRecord(db, s.run_id, &aligned);
      RunAnalysis a;
      a.run_id = s.run_id;
      a.result = AnalyseRecord(record, plan);
      WarnOfLimitsDropped(db, s.run_id, plan, a.result);
      // The analysis's advice to give a table or a vehicle: with a vehicle it only needs the first.
      if (response_plan)
        for (auto& w : a.result.warnings)
          if (w.rfind("long-wave scoring skipped", 0) == 0)
            w = "long-wave scoring skipped: no threshold table (give --thresholds or --threshold-table for it); the "
                "sections are scored by the vehicle's predicted response";
      std::optional<response::ResponseAnalysis> r;
      if (response_plan) r = ScoreRunResponse(record, *response_plan);  // before anything is stored
      store::WriteTransaction tx(db);
      a.analysis_id = StoreRunAnalysis(db, s.run_id, a.result, plan, aligned);
      if (r) StoreRunResponse(db, a.analysis_id, s.run_id, *r, *response_plan);
      tx.Commit();
      s.analysis = std::move(a);
      s.response = std::move(r);
    } catch (const std::exception& e) {
      if (!IsItemError(e)) throw;  // a database problem concerns every run
      s.error = e.what();
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace trackwave::app
