// SPDX-License-Identifier: GPL-3.0-or-later
// Use case: a fastener-adjustment plan of a stored run (include/trackwave/app/plan.hpp).
#include "trackwave/app/plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <toml++/toml.h>

#include "trackwave/app/builtin_data.hpp"
#include "trackwave/app/response.hpp"
#include "trackwave/app/speed_unit.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/io/file_bytes.hpp"
#include "trackwave/params/parameter_files.hpp"
#include "trackwave/scoring/analysis.hpp"

namespace trackwave::app {

namespace {

std::string Mm(double m) { return fmt::format("{:.1f} mm", m * 1e3); }

// A plane's channels: the two rails and the coupling channel (left minus right).
struct PlaneChannels {
  const char* plane;
  Channel left, right, coupling;
  const char* coupling_name;
  const char* limit_group;  // scoring::DefectLimit::channel_group
};
constexpr PlaneChannels kVertical{"vertical", Channel::kLlLeft, Channel::kLlRight, Channel::kCrossLevel, "cross level",
                                  "longitudinal_level"};
constexpr PlaneChannels kLateral{"lateral", Channel::kAlLeft, Channel::kAlRight, Channel::kGauge, "gauge", "alignment"};

// Masked samples bridged linearly (held at the ends) for planning; none masked: as they are.
std::vector<double> Bridged(std::vector<double> x) {
  std::size_t last = x.size();
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(x[i])) continue;
    if (last == x.size())
      std::fill(x.begin(), x.begin() + static_cast<long>(i), x[i]);
    else
      for (std::size_t k = last + 1; k < i; ++k)
        x[k] = x[last] + (x[i] - x[last]) * static_cast<double>(k - last) / static_cast<double>(i - last);
    last = i;
  }
  if (last == x.size()) std::fill(x.begin(), x.end(), 0.0);
  else std::fill(x.begin() + static_cast<long>(last) + 1, x.end(), x[last]);
  return x;
}

const Segment& SegmentFor(const TrackRecord& record, long long run_id, std::optional<double>& from,
                          std::optional<double>& to) {
  if (record.segments.empty()) throw InputError(fmt::format("run {} has no samples", run_id));
  const Segment& first = record.segments.front();
  if (!from) from = first.start_chainage_m;
  if (!to) to = std::find_if(record.segments.begin(), record.segments.end(), [&](const Segment& s) {
                  return s.start_chainage_m <= *from && *from <= s.end_chainage_m();
                }) != record.segments.end()
                    ? std::find_if(record.segments.begin(), record.segments.end(), [&](const Segment& s) {
                        return s.start_chainage_m <= *from && *from <= s.end_chainage_m();
                      })->end_chainage_m()
                    : first.end_chainage_m();
  if (!(*from < *to))
    throw InputError(fmt::format("--from {:g} m, --to {:g} m: expected from < to", *from, *to));
  for (const auto& s : record.segments)
    if (s.start_chainage_m <= *from && *to <= s.end_chainage_m()) return s;
  const double start = first.start_chainage_m, end = record.segments.back().end_chainage_m();
  if (*from < start || *to > end)
    throw InputError(fmt::format("range {:g}-{:g} m is outside run {} ({:g}-{:g} m)", *from, *to, run_id, start, end));
  throw InputError(fmt::format("range {:g}-{:g} m of run {} crosses a gap in the recording: plan each side on its own",
                               *from, *to, run_id));
}

// Consecutive sections with the same band and limit make one target.
void AddBandTarget(std::vector<plan::BandTarget>& out, plan::BandTarget t) {
  if (!out.empty()) {
    auto& b = out.back();
    if (b.name == t.name && b.limit_m == t.limit_m && std::abs(b.to_m - t.from_m) < 1e-6) {
      b.to_m = t.to_m;
      return;
    }
  }
  out.push_back(std::move(t));
}

std::vector<plan::BandTarget> BandTargets(const scoring::AnalysisResult& analysis, const AnalysisPlan& aplan,
                                          const PlaneChannels& ch, const PlanTargets& targets) {
  std::vector<plan::BandTarget> out;
  for (const auto& s : analysis.stats) {
    if (s.channel != ch.left || s.assessable == false) continue;
    dsp::Band band = dsp::Band::Range(s.min_wavelength_m, s.max_wavelength_m);
    band.response = aplan.options.filter_response;
    if (s.band == "sensitive" && std::isfinite(s.limit_m)) {
      AddBandTarget(out, {fmt::format("sensitive {:g}-{:g} m", s.min_wavelength_m, s.max_wavelength_m), band,
                          s.section_start_m, s.section_end_m, targets.sensitive_fraction * s.limit_m});
      continue;
    }
    for (const auto& l : aplan.limits.limits)
      if (l.band == s.band && l.channel_group == ch.limit_group && std::isfinite(s.speed_ms) && l.Applies(ch.left, s.speed_ms))
        AddBandTarget(out, {s.band, band, s.section_start_m, s.section_end_m, targets.defect_fraction * l.alert_m});
  }
  return out;
}

plan::PlaneProblem MakeProblem(const TrackRecord& record, const Segment& seg, const PlaneChannels& ch,
                               const vtsdm::TrackParameters& track, const PlanTargets& targets, double from, double to) {
  plan::PlaneProblem p;
  p.plane = ch.plane;
  p.start_m = seg.start_chainage_m;
  p.spacing_m = seg.spacing_m;
  p.rail = {Bridged(seg.channels.at(ch.left)), Bridged(seg.channels.at(ch.right))};
  if (record.Has(ch.coupling)) {
    p.coupling = Bridged(seg.channels.at(ch.coupling));
    p.coupling_limit_m = ch.coupling == Channel::kGauge ? targets.gauge_limit_m : targets.cross_level_limit_m;
    p.coupling_name = ch.coupling_name;
  }
  p.chords = {{"chord 30 m / 5 m", 30, 5, targets.chord_30m_limit_m}, {"chord 300 m / 150 m", 300, 150, targets.chord_300m_limit_m}};
  p.from_m = from;
  p.to_m = to;
  p.fastener_spacing_m = track.fastener_spacing_m;
  const bool vertical = ch.left == Channel::kLlLeft;
  p.range = vertical ? plan::AdjustmentRange{track.adjust_vertical_min_m, track.adjust_vertical_max_m, track.adjust_vertical_step_m}
                     : plan::AdjustmentRange{track.adjust_lateral_min_m, track.adjust_lateral_max_m, track.adjust_lateral_step_m};
  if (vertical && track.type == vtsdm::TrackType::kBallasted) {  // tamping lifts only, a pass at a time
    p.range.min_m = 0;
    p.range.max_m = std::min(p.range.max_m, track.max_lift_m);
  }
  p.neighbour_step_m = track.adjust_neighbour_step_m;
  return p;
}

// The record with the planned adjustments added to its channels (rails, cross level, gauge).
TrackRecord Adjusted(const TrackRecord& record, const Segment& seg, const std::vector<PlanPlane>& planes,
                     const std::vector<plan::PlaneProblem>& problems) {
  TrackRecord out = record;
  for (auto& s : out.segments) {
    if (s.start_chainage_m != seg.start_chainage_m) continue;
    for (std::size_t k = 0; k < planes.size(); ++k) {
      const auto& ch = planes[k].plane == "vertical" ? kVertical : kLateral;
      const auto& r = planes[k].result;
      const auto left = plan::AdjustmentOnSamples(problems[k], r.fastener_m, r.adjust_m[0]);
      const auto right = plan::AdjustmentOnSamples(problems[k], r.fastener_m, r.adjust_m[1]);
      for (std::size_t i = 0; i < s.size(); ++i) {
        s.channels[ch.left][i] += left[i];
        s.channels[ch.right][i] += right[i];
        if (s.channels.count(ch.coupling)) s.channels[ch.coupling][i] += left[i] - right[i];
      }
    }
  }
  return out;
}

ResponsePlan ModelPlan(const AnalysisRequest& req, const AnalysisPlan& aplan) {
  if (req.vehicle_file) {
    ResponseRequest r;
    r.vehicle_file = *req.vehicle_file;
    return MakeResponsePlan(r, aplan);
  }
  ResponsePlan plan;  // the bundled CRH380 (the reference paper's vehicle)
  plan.options.vehicle = params::ParseVehicleToml(BuiltinVehicles().at(0).text, "bundled " + BuiltinVehicles().at(0).name);
  plan.options.vehicle_name = "bundled " + BuiltinVehicles().at(0).name;
  plan.options.sections = aplan.options;
  plan.options.speeds = aplan.speeds;
  if (auto why = plan.options.Validate(); !why.empty()) throw ConfigError("plan's model check: " + why);
  return plan;
}

void CheckByModel(const TrackRecord& before, const TrackRecord& after, const AnalysisRequest& req,
                  const AnalysisPlan& aplan, PlanOutcome& out) {
  const auto mplan = ModelPlan(req, aplan);
  const auto b = ScoreRunResponse(before, mplan), a = ScoreRunResponse(after, mplan);
  out.vehicle = mplan.options.vehicle_name;
  out.allowable_ms2 = mplan.options.allowable_z_ms2;
  for (std::size_t k = 0; k < b.sections.size() && k < a.sections.size(); ++k) {
    const auto& sb = b.sections[k];
    const auto& sa = a.sections[k];
    if (sb.section_end_m <= out.from_m || sb.section_start_m >= out.to_m) continue;
    const bool scored = sa.status == response::SectionStatus::kScored && sb.status == response::SectionStatus::kScored;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out.response.push_back({sb.section_start_m, sb.section_end_m, scored ? sb.max_acc_z_ms2[0] : nan,
                            scored ? sa.max_acc_z_ms2[0] : nan});
    if (scored && !(sa.max_acc_z_ms2[0] < out.allowable_ms2))
      out.failures.push_back(fmt::format("predicted carbody acceleration {:g}-{:g} m: {:.3f} m/s2 after the plan, allowable {:g} m/s2",
                                         sb.section_start_m, sb.section_end_m, sa.max_acc_z_ms2[0], out.allowable_ms2));
  }
}

void Summarise(PlanOutcome& out, double fastener_spacing_m) {
  std::map<std::pair<int, long long>, bool> touched;  // (rail, fastener index)
  for (const auto& pl : out.planes) {
    const auto& r = pl.result;
    for (int rail = 0; rail < 2; ++rail)
      for (std::size_t j = 0; j < r.fastener_m.size(); ++j) {
        const double u = r.adjust_m[static_cast<std::size_t>(rail)][j];
        if (u == 0) continue;
        out.rows.push_back({r.fastener_m[j], pl.plane, rail, u});
        out.total_m += std::abs(u);
        touched[{rail, static_cast<long long>(j)}] = true;
      }
    for (std::size_t k = 0; k < r.after.size() && k < r.before.size(); ++k)
      if (r.before[k].Met() && !r.after[k].Met())
        out.warnings.push_back(fmt::format(
            "{} {}{}: met as measured ({}), not after the plan ({}): no repair of the plan's whole steps found keeps "
            "it (docs/model.md, \"Adjustment plans\"); a finer step in the track file's [fastening] can meet it",
            pl.plane, r.after[k].target, r.after[k].rail < 0 ? "" : r.after[k].rail == 0 ? ", left rail" : ", right rail",
            Mm(r.before[k].worst_m), Mm(r.after[k].worst_m)));
    for (const auto& c : r.after)
      if (!c.Met())
        out.failures.push_back(fmt::format("{} {}{}: {} at {:.1f} m, target {} ({} over)", pl.plane, c.target,
                                           c.rail < 0 ? "" : c.rail == 0 ? ", left rail" : ", right rail", Mm(c.worst_m),
                                           c.worst_chainage_m, Mm(c.limit_m), Mm(c.worst_m - c.limit_m)));
  }
  out.touched = static_cast<long long>(touched.size());
  long long run = 0, best = 0, previous = -2;
  int rail = -1;
  for (const auto& [key, on] : touched) {
    run = key.first == rail && key.second == previous + 1 ? run + 1 : 1;
    rail = key.first;
    previous = key.second;
    best = std::max(best, run);
  }
  out.longest_stretch_m = static_cast<double>(best) * fastener_spacing_m;
  out.fastener_spacing_m = fastener_spacing_m;
}

nlohmann::json ChecksJson(const std::vector<plan::TargetCheck>& checks) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& c : checks)
    a.push_back({{"target", c.target},
                 {"rail", c.rail < 0 ? "both" : c.rail == 0 ? "left" : "right"},
                 {"limit_mm", c.limit_m * 1e3},
                 {"worst_mm", c.worst_m * 1e3},
                 {"worst_chainage_m", c.worst_chainage_m},
                 {"met", c.Met()}});
  return a;
}

nlohmann::json SummaryJson(const PlanOutcome& out) {
  nlohmann::json planes = nlohmann::json::array();
  for (const auto& p : out.planes)
    planes.push_back({{"plane", p.plane},
                      {"before", ChecksJson(p.result.before)},
                      {"after", ChecksJson(p.result.after)},
                      {"program_total_mm", p.result.program_total_m * 1e3},
                      {"rounds", p.result.rounds},
                      {"solver_status", p.result.solver_status}});
  nlohmann::json response = nlohmann::json::array();
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  for (const auto& s : out.response)
    response.push_back({{"section_start_m", s.start_m}, {"section_end_m", s.end_m}, {"before_ms2", num(s.before_ms2)},
                        {"after_ms2", num(s.after_ms2)}});
  return {{"fasteners_touched", out.touched},
          {"total_mm", out.total_m * 1e3},
          {"longest_stretch_m", out.longest_stretch_m},
          {"fastener_spacing_m", out.fastener_spacing_m},
          {"feasible", out.Feasible()},
          {"failures", out.failures},
          {"warnings", out.warnings},
          {"planes", planes},
          {"model", {{"vehicle", out.vehicle}, {"allowable_ms2", out.allowable_ms2}, {"sections", response}}}};
}

nlohmann::json InputsJson(const PlanRequest& req, const PlanTargets& targets, const AnalysisPlan& aplan) {
  auto file = [](const std::optional<std::string>& f) {
    return f ? nlohmann::json{{"file", *f}, {"sha256", io::Sha256Hex(io::ReadFileBytes(*f))}} : nlohmann::json();
  };
  return {{"track", file(req.track_file)},
          {"targets", file(req.targets_file)},
          {"objective", plan::ToString(req.objective)},
          {"targets_effective",
           {{"sensitive_fraction", targets.sensitive_fraction},
            {"defect_fraction", targets.defect_fraction},
            {"chord_30m_mm", targets.chord_30m_limit_m * 1e3},
            {"chord_300m_mm", targets.chord_300m_limit_m * 1e3},
            {"cross_level_mm", targets.cross_level_limit_m * 1e3},
            {"gauge_mm", targets.gauge_limit_m * 1e3}}},
          {"vehicle", req.analysis.vehicle_file ? nlohmann::json(*req.analysis.vehicle_file) : nlohmann::json("bundled")},
          {"analysis", nlohmann::json::parse(aplan.config_json, nullptr, false)}};
}

}  // namespace

PlanTargets ParsePlanTargets(const std::string& text, const std::string& origin) {
  toml::table root;
  try {
    root = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}: line {}: {}", origin, e.source().begin.line, e.description()));
  }
  PlanTargets t;
  t.file = origin;
  const std::map<std::string, std::pair<double*, double>> keys{
      {"sensitive_fraction", {&t.sensitive_fraction, 1}}, {"defect_fraction", {&t.defect_fraction, 1}},
      {"chord_30m_mm", {&t.chord_30m_limit_m, 1e-3}},     {"chord_300m_mm", {&t.chord_300m_limit_m, 1e-3}},
      {"cross_level_mm", {&t.cross_level_limit_m, 1e-3}}, {"gauge_mm", {&t.gauge_limit_m, 1e-3}}};
  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    const auto it = keys.find(key);
    const int line = static_cast<int>(node.source().begin.line);
    if (it == keys.end())
      throw ConfigError(fmt::format("{}: line {}: unknown key {} (expected one of sensitive_fraction, defect_fraction, "
                                    "chord_30m_mm, chord_300m_mm, cross_level_mm, gauge_mm)", origin, line, key));
    const auto v = node.value<double>();
    if (!v || !(*v > 0)) throw ConfigError(fmt::format("{}: line {}: {}: expected a number > 0", origin, line, key));
    if (it->second.second == 1 && *v > 1)
      throw ConfigError(fmt::format("{}: line {}: {} = {:g} is looser than the table it refines: expected at most 1",
                                    origin, line, key, *v));
    *it->second.first = *v * it->second.second;
  }
  return t;
}

PlanTargets LoadPlanTargets(const std::string& path) {
  const auto bytes = io::ReadFileBytes(path);
  return ParsePlanTargets(std::string(bytes.begin(), bytes.end()), path);
}

std::string Fitting(const std::string& plane, double adjustment_m) {
  return fmt::format("{} {:+g} mm", plane == "vertical" ? "shim" : "block", std::round(adjustment_m * 1e6) / 1e3);
}

namespace {

// The plan and, asked for, its planned run: one transaction.
void StorePlanAndRun(store::Database& db, const PlanRequest& req, const store::StoredPlan& sp, const TrackRecord& record,
                     const TrackRecord& adjusted, PlanOutcome& out) {
  store::WriteTransaction tx(db);
  out.plan_id = db.StorePlan(sp);
  if (req.as_run) {
    const auto source = db.GetRun(req.run_id);
    const auto resolvable = scoring::RunResolvableRange(record);
    store::RunProvenance p;
    p.source_file = store::PlannedRunSource(out.plan_id, req.run_id);
    p.source_sha256 = io::Sha256Hex(fmt::format("{}\n{}\n{}", p.source_file, source->source_sha256, sp.summary_json));
    p.profile = source->profile;
    p.config_json = nlohmann::json{{"planned_from_run", req.run_id}, {"plan_id", out.plan_id}}.dump();
    p.resolvable_min_wavelength_m = resolvable.min_m;
    p.resolvable_max_wavelength_m = resolvable.max_m;
    p.planned_from_run = req.run_id;
    p.plan_id = out.plan_id;
    TrackRecord planned = adjusted;
    const auto system = record.metadata.find("measurement_system");
    planned.metadata["measurement_system"] = fmt::format(
        "PLANNED geometry, not a measurement ({}){}", p.source_file,
        system == record.metadata.end() ? "" : "; the source run measured by " + system->second);
    out.planned_run_id = db.InsertRun(p, planned);
  }
  tx.Commit();
}

}  // namespace

PlanOutcome MakePlan(store::Database& db, const PlanRequest& req) {
  const auto run = db.GetRun(req.run_id);
  if (!run) throw InputError(fmt::format("{}: no run with id {}", db.path(), req.run_id));
  if (run->Planned())
    throw InputError(fmt::format("run {} is a planned run ({}), not a measurement: plan the measured run {} instead",
                                 req.run_id, run->source_file, run->planned_from_run));
  const TrackRecord record = db.LoadRecord(req.run_id);
  if (!record.Has(Channel::kLlLeft) || !record.Has(Channel::kLlRight))
    throw InputError(fmt::format("run {} has no longitudinal level channels (ll_left and ll_right): nothing to plan", req.run_id));
  std::optional<double> from = req.from_m, to = req.to_m;
  const Segment& seg = SegmentFor(record, req.run_id, from, to);
  const auto track = req.track_file ? params::LoadTrackFile(*req.track_file).params : vtsdm::TrackParameters{};
  const PlanTargets targets = req.targets_file ? LoadPlanTargets(*req.targets_file) : PlanTargets{};
  const AnalysisPlan aplan = MakeAnalysisPlan(db, req.analysis);
  const auto analysis = AnalyseRecord(record, aplan);
  PlanOutcome out;
  out.run_id = req.run_id;
  out.from_m = *from;
  out.to_m = *to;
  out.objective = req.objective;
  std::vector<plan::PlaneProblem> problems;
  for (const auto* ch : {&kVertical, &kLateral}) {
    if (!record.Has(ch->left) || !record.Has(ch->right)) continue;
    auto p = MakeProblem(record, seg, *ch, track, targets, *from, *to);
    p.bands = BandTargets(analysis, aplan, *ch, targets);
    p.objective = req.objective;
    if (auto why = p.Validate(); !why.empty())
      throw ConfigError(fmt::format("{}: {}", req.track_file.value_or("the default slab track"), why));
    if (p.bands.empty())
      out.warnings.push_back(fmt::format("{}: no band target (no threshold table or defect limit applies to its sections)", ch->plane));
    problems.push_back(std::move(p));
  }
  for (const auto& p : problems) out.planes.push_back({p.plane, plan::SolvePlane(p)});
  Summarise(out, track.fastener_spacing_m);
  const TrackRecord adjusted = Adjusted(record, seg, out.planes, problems);
  CheckByModel(record, adjusted, req.analysis, aplan, out);
  out.summary_json = SummaryJson(out).dump();
  if (!req.store) return out;
  store::StoredPlan sp;
  sp.run_id = req.run_id;
  sp.from_m = out.from_m;
  sp.to_m = out.to_m;
  sp.objective = plan::ToString(req.objective);
  sp.feasible = out.Feasible();
  sp.inputs_json = InputsJson(req, targets, aplan).dump();
  sp.summary_json = out.summary_json;
  for (const auto& r : out.rows) sp.rows.push_back({r.plane, r.rail, r.chainage_m, r.adjustment_m});
  StorePlanAndRun(db, req, sp, record, adjusted, out);
  return out;
}

}  // namespace trackwave::app
