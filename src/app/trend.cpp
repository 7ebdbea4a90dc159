// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/app/trend.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "trackwave/app/align.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"

namespace trackwave::app {

namespace {
// A section with less valid data in a run is left out of that run's history: a gap or a masked
// stretch changes the band-filtered peak and standard deviation more than a month of wear.
constexpr double kMinValidFraction = 0.9;
}  // namespace

const std::vector<std::string>& TrendMetrics() {
  static const std::vector<std::string> kMetrics{"long_wave_peak_mm", "d1_std_mm",         "d2_std_mm",
                                                 "d3_std_mm",         "carbody_acc_z_ms2", "carbody_acc_y_ms2"};
  return kMetrics;
}

TrendResult ComputeTrend(const store::Database& db, const TrendRequest& req) {
  const auto& metrics = TrendMetrics();
  if (std::find(metrics.begin(), metrics.end(), req.metric) == metrics.end())
    throw ConfigError(fmt::format("trend metric \"{}\": expected one of {}", req.metric, fmt::join(metrics, ", ")));
  if (!(req.section_m >= 10 && req.section_m <= 10000))
    throw ConfigError(fmt::format("trend section length {} m: expected 10 to 10000 m", req.section_m));
  TrendResult out;
  out.line = req.line;
  auto runs = db.ListRuns(req.line);
  if (runs.empty()) throw InputError(fmt::format("{}: no runs of line \"{}\"", db.path(), req.line));
  if (req.track) {
    out.track = *req.track;
    runs.erase(std::remove_if(runs.begin(), runs.end(), [&](const auto& r) { return r.track != *req.track; }), runs.end());
    if (runs.empty()) throw InputError(fmt::format("{}: no runs of line \"{}\" track \"{}\"", db.path(), req.line, *req.track));
  } else {
    std::set<std::string> tracks;
    for (const auto& r : runs) tracks.insert(r.track);
    if (tracks.size() > 1)
      throw InputError(fmt::format("line \"{}\" has runs on tracks {}: give --track", req.line, fmt::join(tracks, ", ")));
    out.track = *tracks.begin();
  }
  std::stable_sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a.recorded_date < b.recorded_date; });

  // Which runs are roots of an alignment (their chainage is the frame the others map onto).
  std::map<long long, std::optional<store::StoredAlignment>> alignment;
  std::set<long long> roots;
  for (const auto& r : runs) {
    alignment[r.id] = db.LoadAlignment(r.id);
    if (alignment[r.id]) roots.insert(alignment[r.id]->root_run_id);
  }
  const bool acceleration = req.metric.rfind("carbody_acc_", 0) == 0;
  const bool lateral = req.metric == "carbody_acc_y_ms2";
  const bool peak = req.metric == "long_wave_peak_mm" || acceleration;  // the largest value in the section
  const std::string band = acceleration ? "" : req.metric == "long_wave_peak_mm" ? "sensitive" : fmt::format("D{}", req.metric[1]);
  std::string response_config;  // vehicle, engine, track of the first run with a response scoring
  struct Acc {
    double peak = -1;
    std::map<Channel, std::pair<double, int>> sq;  // sum of std^2, count per rail
    double limit = std::numeric_limits<double>::quiet_NaN();
  };
  std::map<long long, std::map<long long, Acc>> by_section;  // section index -> run id -> values
  std::map<long long, std::string> dates;
  for (const auto& r : runs) {
    const auto analysis = db.LoadAnalysis(r.id);
    if (!analysis) {
      out.warnings.push_back(fmt::format("run {} has no analysis: left out (trackwave analyze --run {})", r.id, r.id));
      continue;
    }
    if (r.recorded_date.empty()) {
      out.warnings.push_back(fmt::format("run {} has no date: left out (ingest it with --date YYYY-MM-DD)", r.id));
      continue;
    }
    std::optional<store::StoredResponse> response;
    if (acceleration) {
      response = db.LoadResponse(r.id);
      if (!response || response->analysis_id != analysis->id) {
        out.warnings.push_back(fmt::format("run {} has no response scoring: left out (trackwave analyze --run {} "
                                           "--vehicle FILE)", r.id, r.id));
        continue;
      }
      // The carbody rings on after a defect in the direction of travel: runs in opposite
      // directions put a section's maximum in different sections.
      const std::string config = fmt::format("vehicle {} ({}), {} engine, {} track, band {:g}-{:g} m, travel {}",
                                             response->vehicle, response->vehicle_sha256.substr(0, 12), response->engine,
                                             response->track, response->band_min_m, response->band_max_m,
                                             response->travel_direction);
      if (response_config.empty()) response_config = config;
      else if (config != response_config)
        out.warnings.push_back(fmt::format("run {} was scored with {}, an earlier run with {}: their accelerations are "
                                           "not comparable", r.id, config, response_config));
    }
    const bool aligned_analysis = analysis->chainage_frame == "aligned";
    if (!alignment[r.id] && !roots.count(r.id) && runs.size() > 1)
      out.warnings.push_back(fmt::format("run {} is not aligned: its recorded chainage is used (trackwave align --run {})",
                                         r.id, r.id));
    dates[r.id] = r.recorded_date;
    out.run_ids.push_back(r.id);
    auto place = [&](double start, double end) -> Acc& {
      const double mid = 0.5 * (start + end);
      const double at = aligned_analysis ? mid : AlignedChainage(alignment[r.id], mid);
      return by_section[static_cast<long long>(std::floor(at / req.section_m))][r.id];
    };
    if (acceleration) {
      for (const auto& s : response->sections) {
        const double v = lateral ? s.max_acc_y_ms2[0] : s.max_acc_z_ms2[0];
        if (s.status != response::SectionStatus::kScored || s.valid_fraction < kMinValidFraction || !std::isfinite(v)) continue;
        auto& acc = place(s.section_start_m, s.section_end_m);
        acc.peak = std::max(acc.peak, v);
        acc.limit = lateral ? response->allowable_y_ms2 : response->allowable_z_ms2;
      }
      continue;
    }
    for (const auto& s : db.LoadSectionStats(analysis->id)) {
      if (s.band != band || !IsLongitudinalLevel(s.channel) || s.valid_fraction < kMinValidFraction) continue;
      const double v = peak ? std::abs(s.peak_m) : s.std_m;
      if (!std::isfinite(v)) continue;
      auto& acc = place(s.section_start_m, s.section_end_m);
      if (peak) {
        acc.peak = std::max(acc.peak, units::MToMm(v));
        if (std::isfinite(s.limit_m)) acc.limit = units::MToMm(s.limit_m);
      } else {
        auto& q = acc.sq[s.channel];
        q.first += units::MToMm(v) * units::MToMm(v);
        q.second += 1;
      }
    }
  }
  for (const auto& [k, per_run] : by_section) {
    TrendSection ts;
    ts.section_start_m = static_cast<double>(k) * req.section_m;
    ts.section_end_m = ts.section_start_m + req.section_m;
    ts.metric = req.metric;
    for (const long long id : out.run_ids) {
      auto it = per_run.find(id);
      if (it == per_run.end()) continue;
      double value = it->second.peak;
      if (!peak) {
        value = -1;
        for (const auto& [c, q] : it->second.sq) value = std::max(value, std::sqrt(q.first / q.second));
      }
      if (value < 0) continue;
      ts.values.push_back({id, dates[id], value});
      if (std::isfinite(it->second.limit)) ts.limit = it->second.limit;  // the latest run's limit
    }
    if (ts.values.empty()) continue;
    ts.fit = compare::FitTrend(ts.values, ts.limit);
    out.sections.push_back(std::move(ts));
  }
  return out;
}

}  // namespace trackwave::app
