// SPDX-License-Identifier: GPL-3.0-or-later
// trackwave sections: the stored per-section results of a run (statistics and response).
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "common.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/numbers.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/app/ingest.hpp"
#include "trackwave/dsp/bandpass.hpp"
#include "trackwave/store/database.hpp"

namespace trackwave::cli {

namespace {
nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
nlohmann::json Num(const std::optional<double>& v) { return v ? Num(*v) : nlohmann::json(); }
std::string Cell(double v, const char* fmt_spec = "{:.3f}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(fmt_spec), v) : std::string();
}
// A band statistic's status: not_available (the run does not resolve the band: n/a),
// not_assessable (mostly beyond the channel's content), assessed; null when not recorded (an
// analysis stored before db/020).
nlohmann::json StatStatus(const scoring::SectionStat& s) {
  if (!s.assessable) return nlohmann::json();
  if (!*s.assessable) return "not_assessable";
  return std::isnan(s.std_m) && s.valid_fraction > 0 ? "not_available" : "assessed";
}

// Why a channel's scores are not assessable, as the analysis judged it: its --assume-band
// (recorded in its config) or the channel's stored content estimate.
std::map<Channel, std::string> NotAssessableReasons(const std::vector<scoring::ChannelContent>& content,
                                                    const std::string& config_json) {
  const auto config = nlohmann::json::parse(config_json, nullptr, /*allow_exceptions=*/false);
  std::map<Channel, std::string> out;
  for (Channel ch : {Channel::kLlLeft, Channel::kLlRight, Channel::kAlLeft, Channel::kAlRight}) {
    if (config.is_object() && config.contains("assumed_band_m") && config["assumed_band_m"].is_array()) {
      const auto& b = config["assumed_band_m"];
      out[ch] = scoring::NotAssessableReason({b[0].get<double>(), b[1].get<double>(), "--assume-band"});
      continue;
    }
    for (const auto& c : content)
      if (c.channel == ch && c.estimate.limited)
        out[ch] = scoring::NotAssessableReason(
            {0, c.estimate.effective_max_wavelength_m, "content estimate against " + c.reference_spectrum});
  }
  return out;
}

}  // namespace

int RunSections(const std::vector<std::string>& args, Context& ctx) {
  const CommandSpec spec{"sections", "the stored per-section results of a run: band statistics and predicted response",
                         "trackwave sections --db DB --run ID [--format table|csv|json]",
                         "trackwave sections --db track.db --run 1 --format json"};
  po::options_description opts("Options");
  opts.add_options()("db", po::value<std::string>()->required(), "SQLite database")(
      "run", po::value<long long>()->required(), "run id")(
      "format", po::value<std::string>()->default_value("table"), "output: table, csv or json");
  auto vm = ParseArgs(spec, args, opts, nullptr, ctx);
  const auto format = CheckFormat(vm["format"].as<std::string>(), {"table", "csv", "json"});
  const long long run_id = vm["run"].as<long long>();
  store::Database db(vm["db"].as<std::string>(), store::OpenMode::kReadOnly);
  if (!db.GetRun(run_id)) throw InputError(fmt::format("{}: no run with id {}", db.path(), run_id));
  const auto analysis = db.LoadAnalysis(run_id);
  if (!analysis) throw InputError(fmt::format("{}: run {} has not been analysed: run `trackwave analyze` first", db.path(), run_id));
  bool edge_recorded = false;  // near_edge is stored since db/019
  const auto stats = db.LoadSectionStats(analysis->id, &edge_recorded);
  const auto response = db.LoadResponse(run_id);

  struct Row {
    double start = 0, end = 0, speed_ms = std::numeric_limits<double>::quiet_NaN();
    double valid = 2;  ///< the lowest over the geometry channels (2: none seen yet)
    std::vector<const scoring::SectionStat*> stats;
    const response::SectionResponse* response = nullptr;
  };
  std::map<double, Row> rows;
  for (const auto& s : stats) {
    Row& r = rows[s.section_start_m];
    r.start = s.section_start_m;
    r.end = s.section_end_m;
    if (std::isfinite(s.speed_ms)) r.speed_ms = s.speed_ms;
    // The section is as valid as its worst geometry channel: the best one would call a section
    // whose level is missing on both rails fully valid because its alignment is there.
    if (IsLongitudinalLevel(s.channel) || IsAlignment(s.channel)) r.valid = std::min(r.valid, s.valid_fraction);
    r.stats.push_back(&s);
  }
  for (auto& [start, r] : rows)
    if (r.valid > 1) {  // no geometry channel: the best of the others
      r.valid = 0;
      for (const auto* s : r.stats) r.valid = std::max(r.valid, s->valid_fraction);
    }
  if (response)
    for (const auto& s : response->sections) {
      Row& r = rows[s.section_start_m];
      r.start = s.section_start_m;
      r.end = s.section_end_m;
      if (std::isfinite(s.speed_ms) && !std::isfinite(r.speed_ms)) r.speed_ms = s.speed_ms;
      r.response = &s;
    }

  // The wheel-rail outputs' band, stored with the analysis since it has one (null before).
  nlohmann::json wheel_band, wheel_processing;  // null: stored before they were recorded
  std::optional<double> settle_m;  // recorded since 47adf9c
  if (response) {
    const auto config = nlohmann::json::parse(response->config_json, nullptr, /*allow_exceptions=*/false);
    if (config.is_object() && config.contains("wheel_band_m")) wheel_band = config["wheel_band_m"];
    if (config.is_object() && config.contains("wheel_processing")) wheel_processing = config["wheel_processing"];
    if (config.is_object() && config.contains("settle_m") && config["settle_m"].is_number())
      settle_m = config["settle_m"].get<double>();
  }
  auto response_json = [&](const response::SectionResponse& s) {
    const bool ok = s.status == response::SectionStatus::kScored;
    auto v = [&](double x) { return ok ? Num(x) : nlohmann::json(); };
    return nlohmann::json{{"engine", s.engine},
                          {"band_m", {response->band_min_m, response->band_max_m}},
                          {"wheel_band_m", wheel_band},
                          {"wheel_processing", wheel_processing},
                          {"vehicle", response->vehicle},
                          {"status", ToString(s.status)},
                          {"reason", s.reason},
                          {"window_m", ok ? nlohmann::json{s.window_start_m, s.window_end_m} : nlohmann::json()},
                          {"max_acc_z_ms2", v(s.max_acc_z_ms2[0])},
                          {"max_acc_z_chainage_m", v(s.max_acc_z_chainage_m[0])},
                          {"max_acc_z_bogies_ms2", ok ? nlohmann::json{Num(s.max_acc_z_ms2[1]), Num(s.max_acc_z_ms2[2])} : nlohmann::json()},
                          {"max_acc_y_ms2", v(s.max_acc_y_ms2[0])},
                          {"max_acc_y_chainage_m", v(s.max_acc_y_chainage_m[0])},
                          {"sperling_wz_z", v(s.sperling_wz_z)},
                          {"sperling_wz_y", v(s.sperling_wz_y)},
                          {"wb_rms_z_ms2", v(s.wb_rms_z_ms2)},
                          {"wd_rms_y_ms2", v(s.wd_rms_y_ms2)},
                          {"max_unloading_ratio", v(s.max_unloading_ratio)},
                          {"max_q_over_p", v(s.max_q_over_p)},
                          {"min_wheel_load_kn", v(s.min_wheel_load_n * 1e-3)},
                          {"wheel_lift_s", v(s.wheel_lift_s)},
                          {"bridged_samples", s.bridged_samples},
                          {"ratio_z", v(s.ratio_z)},
                          {"ratio_y", v(s.ratio_y)},
                          {"severity", ok ? nlohmann::json(s.severity) : nlohmann::json()},
                          {"measured_max_acc_z_ms2", Num(s.measured_max_acc_z_ms2)},
                          {"measured_corr_z", Num(s.measured_corr_z)},
                          {"measured_max_acc_y_ms2", Num(s.measured_max_acc_y_ms2)},
                          {"measured_corr_y", Num(s.measured_corr_y)},
                          {"n_mv", v(s.n_mv)},
                          {"n_mv_a_zp95_wb_ms2", v(s.a_zp95_ms2)},
                          {"n_mv_a_yp95_wd_ms2", v(s.a_yp95_ms2)},
                          {"n_mv_reason", ok && std::isnan(s.n_mv) ? nlohmann::json(s.n_mv_reason) : nlohmann::json()}};
  };

  // The threshold row each section was scored against, found by its speed with the rule the
  // analysis applied (scoring::ThresholdTable::RowFor); null before db/021 or without a table.
  const auto applied = analysis->thresholds_json.empty() ? nlohmann::json::array()
                                                         : nlohmann::json::parse(analysis->thresholds_json);
  scoring::ThresholdTable applied_rows;
  for (const auto& a : applied) {
    scoring::ThresholdRow row{units::KmhToMs(a["speed_kmh"].get<double>()), a["sensitive_wavelength_m"].get<double>(),
                              units::MmToM(a["management_amplitude_mm"].get<double>())};
    (a["source"] == "model" ? applied_rows.model_rows : applied_rows.rows).push_back(row);
  }
  auto threshold_json = [&](double speed_ms) -> nlohmann::json {
    const auto* row = std::isfinite(speed_ms) ? applied_rows.RowFor(speed_ms) : nullptr;
    if (!row) return nullptr;
    for (const auto& a : applied)
      if (std::abs(units::KmhToMs(a["speed_kmh"].get<double>()) - row->speed_ms) < 1e-9) return a;
    return nullptr;
  };

  if (format == "json") {
    const auto content = db.LoadRunContent(run_id);
    const auto reasons = NotAssessableReasons(content, analysis->config_json);
    nlohmann::json arr = nlohmann::json::array();
    for (const auto& [k, r] : rows) {
      nlohmann::json st = nlohmann::json::array();
      for (const auto* s : r.stats)
        st.push_back({{"channel", Info(s->channel).name},
                      {"band", s->band},
                      {"std_mm", Num(units::MToMm(s->std_m))},
                      {"peak_mm", Num(units::MToMm(s->peak_m))},
                      {"peak_chainage_m", Num(s->peak_chainage_m)},
                      {"near_edge", edge_recorded ? nlohmann::json(s->near_edge) : nlohmann::json()},
                      {"status", StatStatus(*s)},
                      {"reason", s->assessable == false ? nlohmann::json(reasons.count(s->channel) ? reasons.at(s->channel) : std::string("beyond the content")) : nlohmann::json()}});
      arr.push_back({{"section_start_m", r.start},
                     {"section_end_m", r.end},
                     {"speed_kmh", Num(std::round(units::MsToKmh(r.speed_ms) * 1e6) / 1e6)},
                     {"valid_fraction", r.valid},
                     {"threshold", threshold_json(r.speed_ms)},
                     {"statistics", st},
                     {"response", r.response ? response_json(*r.response) : nlohmann::json()}});
    }
    ctx.out << nlohmann::json{{"run_id", run_id}, {"content", RunContentJson(db, run_id)}, {"sections", arr}}.dump(2)
            << "\n";
    return 0;
  }
  // Table and CSV: one line per section, the band statistics and the response.
  const bool csv = format == "csv";
  // D1-D3 std of each section: longitudinal level (d1_std_mm ..., the larger of the two rails,
  // as `trend`'s metrics) and alignment (al_d1_std_mm ...). NaN where the band is not available
  // (not resolved by the run, docs/analysis.md) or the channel not recorded: n/a, CSV empty.
  static const char* const kStatColumns[] = {"d1_std_mm", "d2_std_mm", "d3_std_mm",
                                             "al_d1_std_mm", "al_d2_std_mm", "al_d3_std_mm"};
  // `edge`: which of them are near a record end or gap (near_edge, docs/analysis.md step 7).
  auto band_stds = [](const Row& r, std::array<bool, 6>* edge) {
    std::array<double, 6> v;
    v.fill(std::numeric_limits<double>::quiet_NaN());
    edge->fill(false);
    for (const auto* s : r.stats) {
      const int b = s->band == "D1" ? 0 : s->band == "D2" ? 1 : s->band == "D3" ? 2 : -1;
      if (b < 0 || !std::isfinite(s->std_m)) continue;
      const bool level = s->channel == Channel::kLlLeft || s->channel == Channel::kLlRight;
      const bool alignment = s->channel == Channel::kAlLeft || s->channel == Channel::kAlRight;
      if (!level && !alignment) continue;
      const auto k = static_cast<std::size_t>(b + (alignment ? 3 : 0));
      double& x = v[k];
      x = std::isnan(x) ? units::MToMm(s->std_m) : std::max(x, units::MToMm(s->std_m));
      (*edge)[k] = (*edge)[k] || s->near_edge;
    }
    return v;
  };
  // The section's bands near a record end or gap, "D2+D3+sensitive"; "-" when none; "" when
  // not recorded (an analysis stored before db/019).
  auto edge_bands = [&](const Row& r) -> std::string {
    if (!edge_recorded) return "";
    std::string out;
    for (const char* band : {"D1", "D2", "D3", "sensitive"})
      for (const auto* s : r.stats)
        if (s->band == band && s->near_edge) {
          out += (out.empty() ? "" : "+") + std::string(band);
          break;
        }
    return out.empty() ? "-" : out;
  };
  bool any_edge = false;
  bool has_measured = false, has_lift = false;
  if (response)
    for (const auto& s : response->sections) {
      has_measured = has_measured || s.measured_max_acc_z_ms2.has_value();
      has_lift = has_lift || (s.status == response::SectionStatus::kScored && s.wheel_lift_s > 0);
    }
  if (csv)
    ctx.out << "section_start_m,section_end_m,speed_kmh,valid_fraction,response_status,max_acc_z_ms2,max_acc_z_chainage_m,"
               "max_acc_y_ms2,sperling_wz_z,sperling_wz_y,max_unloading_ratio,measured_max_acc_z_ms2,severity,measured_corr_z,"
               "d1_std_mm,d2_std_mm,d3_std_mm,al_d1_std_mm,al_d2_std_mm,al_d3_std_mm,near_edge_bands\n";
  else {
    if (response)
      ctx.out << fmt::format("run {}: response of {} ({} engine, {} track, band {}{}, travel {}, lead-in {:g} m{})\n",
                             run_id, response->vehicle, response->engine, response->track,
                             dsp::Band::Range(response->band_min_m, response->band_max_m).RoundedLabel(),
                             wheel_band.is_array() && wheel_band.size() == 2
                                 ? ", wheel-rail outputs " + dsp::Band::Range(wheel_band[0].get<double>(),
                                                                              wheel_band[1].get<double>()).RoundedLabel()
                                 : std::string(),
                             response->travel_direction, response->lead_in_m,
                             // The taper is not all: the carbody's settling after it is not scored
                             // either (docs/analysis.md "Lead-in and settling").
                             settle_m ? fmt::format(" taper + {:.0f} m settling: the first {:.0f} m of each segment "
                                                    "not scored", *settle_m, response->lead_in_m + *settle_m)
                                      : std::string());
    ctx.out << fmt::format("{:>10} {:>10} {:>6} {:>5} {:>13} {:>7} {:>11} {:>7} {:>6} {:>6} {:>6} {:>8}", "from_m", "to_m",
                           "km/h", "valid", "status", "az_m/s2", "at_m", "ay_m/s2", "Wz_z", "Wz_y", "unload", "severity");
    // A value cell is the number and one mark character ("*" or " "): the name ends where the number does.
    for (const char* c : kStatColumns) ctx.out << fmt::format(" {:>12} ", c);
    // The run's measured carbody acceleration beside the predicted one (the paper's 3.3 check).
    if (has_measured) ctx.out << fmt::format(" {:>9} {:>6}", "meas_az", "corr");
    // Wheel lift (docs/model.md "Wheel lift"): time with a wheel out of contact in the window.
    if (has_lift) ctx.out << fmt::format(" {:>7}", "lift_ms");
    ctx.out << "\n";
  }
  for (const auto& [k, r] : rows) {
    const auto* s = r.response;
    const bool ok = s && s->status == response::SectionStatus::kScored;
    // A scored section's value that was not computed (the lateral outputs of a run without
    // alignment) is empty in the CSV and "-" in the table; an unscored section's values are empty.
    auto x = [&](double v, const char* f = "{:.3f}") {
      return !ok ? std::string() : std::isfinite(v) || csv ? Cell(v, f) : std::string("-");
    };
    // An acceleration in the table has three significant digits (0.0512, 0.930); the CSV keeps {:.3f}.
    auto acc = [&](double v_ms2) { return csv || !ok || !std::isfinite(v_ms2) ? x(v_ms2) : Significant(v_ms2); };
    const std::string measured = ok && s->measured_max_acc_z_ms2 ? Cell(*s->measured_max_acc_z_ms2) : "";
    const std::string corr = ok && s->measured_corr_z ? Cell(*s->measured_corr_z) : "";
    std::array<bool, 6> edge;
    const auto stds = band_stds(r, &edge);
    if (csv)
      ctx.out << fmt::format("{},{},{},{:.3f},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.start, r.end,
                             Cell(units::MsToKmh(r.speed_ms), "{:.0f}"), r.valid, s ? ToString(s->status) : "",
                             x(s ? s->max_acc_z_ms2[0] : 0), x(s ? s->max_acc_z_chainage_m[0] : 0, "{:.2f}"),
                             x(s ? s->max_acc_y_ms2[0] : 0), x(s ? s->sperling_wz_z : 0, "{:.2f}"),
                             x(s ? s->sperling_wz_y : 0, "{:.2f}"), x(s ? s->max_unloading_ratio : 0), measured,
                             ok ? scoring::SeverityName(s->severity) : "", corr, Cell(stds[0]), Cell(stds[1]),
                             Cell(stds[2]), Cell(stds[3]), Cell(stds[4]), Cell(stds[5]), edge_bands(r));
    else
      ctx.out << fmt::format("{:>10.0f} {:>10.0f} {:>6} {:>5.2f} {:>13} {:>7} {:>11} {:>7} {:>6} {:>6} {:>6} {:>8}", r.start,
                             r.end, Cell(units::MsToKmh(r.speed_ms), "{:.0f}"), r.valid, s ? ToString(s->status) : "-",
                             acc(s ? s->max_acc_z_ms2[0] : 0), x(s ? s->max_acc_z_chainage_m[0] : 0, "{:.1f}"),
                             acc(s ? s->max_acc_y_ms2[0] : 0), x(s ? s->sperling_wz_z : 0, "{:.2f}"),
                             x(s ? s->sperling_wz_y : 0, "{:.2f}"), x(s ? s->max_unloading_ratio : 0),
                             ok ? scoring::SeverityName(s->severity) : "");
    if (csv) continue;
    for (std::size_t c = 0; c < stds.size(); ++c) {
      // A value biased by the filter's edge is marked (the footnote says so).
      const std::string cell = std::isfinite(stds[c]) ? Cell(stds[c]) + (edge[c] ? "*" : " ") : "n/a ";
      any_edge = any_edge || (edge[c] && std::isfinite(stds[c]));
      ctx.out << fmt::format(" {:>13}", cell);
    }
    if (has_measured) ctx.out << fmt::format(" {:>9} {:>6}", measured, corr);
    if (has_lift) ctx.out << fmt::format(" {:>7}", ok && s->wheel_lift_s > 0 ? Cell(1e3 * s->wheel_lift_s, "{:.1f}") : "");
    ctx.out << "\n";
  }
  if (!csv && any_edge)
    ctx.out << "* near a record end or gap (within the band filter's settling length): biased by the filter's edge, "
               "kept and flagged near_edge\n";
  if (!csv && !edge_recorded && !rows.empty())
    ctx.out << "(near_edge not recorded: analysed before schema 019; analyze the run again to see it)\n";
  return 0;
}

}  // namespace trackwave::cli
