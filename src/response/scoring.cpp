// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/response/scoring.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/response/comfort.hpp"
#include "trackwave/response/frf_engine.hpp"
#include "trackwave/vtsdm/response_model.hpp"
#include "carbody_band.hpp"

namespace trackwave::response {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  if (a.size() < 3) return kNaN;
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sa += a[i];
    sb += b[i];
    saa += a[i] * a[i];
    sbb += b[i] * b[i];
    sab += a[i] * b[i];
  }
  const double den = std::sqrt((saa - sa * sa / n) * (sbb - sb * sb / n));
  return den > 0 ? (sab - sa * sb / n) / den : kNaN;
}

int Severity(double ratio, const scoring::AnalysisOptions& o) {
  return ratio >= o.urgent_ratio ? 3 : ratio >= o.exceed_ratio ? 2 : ratio >= o.watch_ratio ? 1 : 0;
}

// Raised-cosine taper of x over [a, a + len) rising, and over (b - len, b] falling.
void TaperWindow(std::vector<double>& x, std::size_t rise, std::size_t fall, std::size_t len) {
  const std::size_t n = x.size();
  for (std::size_t i = 0; i < n; ++i) {
    double w = 1;
    if (rise > 0 && i < len) w *= 0.5 * (1 - std::cos(units::kPi * static_cast<double>(i) / static_cast<double>(len)));
    if (fall > 0 && n - 1 - i < len)
      w *= 0.5 * (1 - std::cos(units::kPi * static_cast<double>(n - 1 - i) / static_cast<double>(len)));
    x[i] *= w;
  }
}

}  // namespace

const char* ToString(Engine e) {
  switch (e) {
    case Engine::kFrf: return "frf";
    case Engine::kTime: return "time";
    case Engine::kAuto: return "auto";
  }
  return "";
}

Engine ParseEngine(const std::string& t) {
  if (t == "frf") return Engine::kFrf;
  if (t == "time") return Engine::kTime;
  if (t == "auto") return Engine::kAuto;
  throw ConfigError(fmt::format("--engine {}: expected frf, time or auto", t));
}

std::string ResponseOptions::Validate() const {
  if (!(allowable_z_ms2 > 0)) return fmt::format("allowable vertical acceleration {} m/s^2: expected > 0", allowable_z_ms2);
  if (!(allowable_y_ms2 > 0)) return fmt::format("allowable lateral acceleration {} m/s^2: expected > 0", allowable_y_ms2);
  if (!(speed_step_kmh > 0)) return fmt::format("speed step {} km/h: expected > 0", speed_step_kmh);
  if (auto why = sections.Validate(); !why.empty()) return why;
  if (flexible_track)
    if (auto why = track.Validate(); !why.empty()) return "track: " + why;
  return newmark.Validate();
}

ResponseAnalysis ScoreResponse(const TrackRecord& record, const ResponseOptions& options) {
  if (auto why = options.Validate(); !why.empty()) throw ConfigError("response scoring: " + why);
  ResponseAnalysis out;
  const double L = options.sections.section_m;
  if (record.segments.empty()) return out;

  // Sections on round chainage, as the table scoring.
  long long first = std::numeric_limits<long long>::max(), last = std::numeric_limits<long long>::min();
  for (const auto& seg : record.segments) {
    first = std::min(first, static_cast<long long>(std::floor(seg.start_chainage_m / L)));
    last = std::max(last, static_cast<long long>(std::floor(seg.end_chainage_m() / L)));
  }
  const auto section_total = static_cast<std::size_t>(last - first + 1);
  auto section_of = [&](double c) { return static_cast<long long>(std::floor(c / L)) - first; };

  // Section speeds: line speeds, fixed speed, or the speed channel's mean; rounded to the step.
  std::vector<double> speed_sum(section_total, 0.0);
  std::vector<long long> speed_count(section_total, 0);
  if (record.Has(Channel::kSpeed))
    for (const auto& seg : record.segments) {
      const auto& v = seg.channels.at(Channel::kSpeed);
      for (std::size_t i = 0; i < v.size(); ++i)
        if (!std::isnan(v[i])) {
          const auto k = static_cast<std::size_t>(section_of(seg.ChainageAt(i)));
          speed_sum[k] += v[i];
          ++speed_count[k];
        }
    }
  const double step_ms = units::KmhToMs(options.speed_step_kmh);
  std::vector<double> section_speed(section_total, kNaN);
  double fastest = 0, slowest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < section_total; ++k) {
    const double mid = (static_cast<double>(first + static_cast<long long>(k)) + 0.5) * L;
    std::optional<double> v;
    if (options.speeds.line_speeds) v = options.speeds.line_speeds->SpeedAt(mid);
    if (!v && options.speeds.fixed_speed_ms) v = options.speeds.fixed_speed_ms;
    if (!v && options.speeds.use_speed_channel && speed_count[k] > 0)
      v = speed_sum[k] / static_cast<double>(speed_count[k]);
    if (v && *v > 0) section_speed[k] = std::max(step_ms, std::round(*v / step_ms) * step_ms);
    if (std::isfinite(section_speed[k])) {
      fastest = std::max(fastest, section_speed[k]);
      slowest = std::min(slowest, section_speed[k]);
    }
  }

  // Not scored after each lead-in: the carbody's build-up, at the run's fastest section speed.
  InputOptions input = options.input;
  const vtsdm::AssembledVehicle vehicle(options.vehicle);  // once, for the settling and every engine run
  const CarbodySettling settling = CarbodySettlingTime(vehicle);
  input.settle_m = settling.time_s * fastest;
  // The wheel forces' 20 Hz low-pass at the slowest section speed (input.hpp).
  if (std::isfinite(slowest)) input.wheel_lowpass_speed_ms = slowest;
  const PreparedInput prepared = PrepareInput(record, input);
  out.band = prepared.band;
  out.wheel_band = prepared.wheel_band;
  out.travel = prepared.travel;
  out.engine = ToString(options.engine);
  out.vehicle = options.vehicle_name;
  out.track = options.flexible_track ? options.track_name : "rigid";
  out.warnings = prepared.warnings;
  out.allowable_z_ms2 = options.allowable_z_ms2;
  out.allowable_y_ms2 = options.allowable_y_ms2;
  if (options.engine == Engine::kFrf && options.flexible_track)
    out.warnings.push_back("the frf engine runs on rigid rails: --track applies to the time engine only");
  out.lead_in_m = prepared.segments.empty() ? input.lead_in_m.value_or(prepared.band.max_wavelength_m)
                                            : prepared.segments.front().lead_in_m;
  out.settle_m = input.settle_m;
  out.settling = settling;

  // The engines' series, per (speed, prepared segment), computed when first needed.
  std::map<double, std::unique_ptr<vtsdm::LinearisedVehicle>> linear;
  std::map<std::pair<double, std::size_t>, vtsdm::ResponseSeries> series;
  auto time_options = [&](double v) {
    vtsdm::SimulationOptions o;
    o.speed_ms = v;
    o.newmark = options.newmark;
    o.flexible_track = options.flexible_track;
    o.track = options.track;
    return o;
  };
  auto linear_at = [&](double v) -> const vtsdm::LinearisedVehicle& {
    auto& p = linear[v];
    if (!p) p = std::make_unique<vtsdm::LinearisedVehicle>(vehicle, v);
    return *p;
  };
  FrfTableCache tables;  // one transfer table per speed and FFT size, for all segments
  auto series_at = [&](double v, std::size_t s) -> const vtsdm::ResponseSeries& {
    auto key = std::make_pair(v, s);
    auto it = series.find(key);
    if (it != series.end()) return it->second;
    const auto& ps = prepared.segments[s];
    vtsdm::ResponseSeries r;
    if (options.engine == Engine::kTime) {  // nonlinear: a run over each band's input
      r = vtsdm::SimulateTrackInput(vehicle, ps.input, time_options(v));
      if (ps.separate_wheel_input())
        TakeWheelOutputs(r, vtsdm::SimulateTrackInput(vehicle, ps.wheel_input, time_options(v)));
    } else {  // linear: both bands in one pass, equal to a run over each to rounding
      r = ps.separate_wheel_input()
              ? ApplyFrfBands(linear_at(v), ps.input, ps.wheel_input, kFrfBlockSize, kFrfMemoryTolerance, &tables)
              : ApplyFrf(linear_at(v), ps.input, kFrfBlockSize, kFrfMemoryTolerance, &tables);
    }
    SmoothQOverP(r, ps.input.spacing_m);
    return series.emplace(key, std::move(r)).first->second;
  };

  // Measured carbody acceleration, band-filtered like the geometry, per record segment.
  std::map<std::pair<std::size_t, Channel>, std::vector<double>> measured;
  for (const auto& ps : prepared.segments)
    for (Channel c : {Channel::kAccZ, Channel::kAccY}) {
      if (!record.Has(c)) continue;
      const auto& raw = record.segments[ps.segment_index].channels.at(c);
      if (std::all_of(raw.begin(), raw.end(), [](double x) { return std::isnan(x); })) continue;
      measured[{ps.segment_index, c}] = dsp::BandpassZeroPhase(raw, record.segments[ps.segment_index].spacing_m, prepared.band);
    }

  // One section from the series r of prepared segment s over input samples [k0, k1).
  auto fill_section = [&](SectionResponse& sr, const PreparedSegment& ps, const vtsdm::ResponseSeries& r,
                          std::size_t k0, std::size_t k1) {
    const double h = ps.input.spacing_m;
    for (int p = 0; p < 3; ++p) {
      sr.max_acc_z_ms2[p] = 0;
      // Without alignment there is no lateral input: the lateral outputs are not computed (NaN:
      // null / empty / "-" / "not measured"), never 0.
      sr.max_acc_y_ms2[p] = sr.max_acc_y_chainage_m[p] = prepared.has_lateral ? 0 : kNaN;
      for (std::size_t k = k0; k < k1; ++k) {
        const double c = ps.ChainageAt(h * static_cast<double>(k));
        if (std::abs(r.acc_z[p][k]) > sr.max_acc_z_ms2[p]) {
          sr.max_acc_z_ms2[p] = std::abs(r.acc_z[p][k]);
          sr.max_acc_z_chainage_m[p] = c;
        }
        if (prepared.has_lateral && std::abs(r.acc_y[p][k]) > sr.max_acc_y_ms2[p]) {
          sr.max_acc_y_ms2[p] = std::abs(r.acc_y[p][k]);
          sr.max_acc_y_chainage_m[p] = c;
        }
      }
    }
    sr.max_unloading_ratio = 0;
    sr.max_q_over_p = 0;
    sr.min_wheel_load_n = std::numeric_limits<double>::infinity();
    sr.max_rail_deflection_m = 0;
    sr.wheel_lift_s = 0;
    for (std::size_t k = k0; k < k1; ++k) {
      sr.wheel_lift_s += r.wheel_lift_s[k];
      sr.max_unloading_ratio = std::max(sr.max_unloading_ratio, r.unloading_ratio[k]);
      sr.max_q_over_p = std::max(sr.max_q_over_p, r.q_over_p[k]);
      sr.min_wheel_load_n = std::min(sr.min_wheel_load_n, r.min_wheel_load_n[k]);
      sr.max_rail_deflection_m = std::max(sr.max_rail_deflection_m, r.rail_deflection_m[k]);
    }
    // Q/P needs a lateral force from a lateral input: none without alignment.
    if (!prepared.has_lateral) sr.max_q_over_p = kNaN;
    const double dt = h / sr.speed_ms;
    const std::vector<double> z(r.acc_z[0].begin() + static_cast<long>(k0), r.acc_z[0].begin() + static_cast<long>(k1));
    sr.sperling_wz_z = SperlingIndex(z, dt, ComfortAxis::kVertical);
    sr.wb_rms_z_ms2 = WeightedRms(z, dt, ComfortAxis::kVertical);
    if (prepared.has_lateral) {
      const std::vector<double> y(r.acc_y[0].begin() + static_cast<long>(k0), r.acc_y[0].begin() + static_cast<long>(k1));
      sr.sperling_wz_y = SperlingIndex(y, dt, ComfortAxis::kLateral);
      sr.wd_rms_y_ms2 = WeightedRms(y, dt, ComfortAxis::kLateral);
    } else {
      sr.sperling_wz_y = sr.wd_rms_y_ms2 = kNaN;
    }
    {
      std::vector<double> y;
      if (prepared.has_lateral)
        y.assign(r.acc_y[0].begin() + static_cast<long>(k0), r.acc_y[0].begin() + static_cast<long>(k1));
      const MeanComfort mc = MeanComfortIndex(z, y, dt);
      sr.n_mv = mc.n_mv;
      sr.a_zp95_ms2 = mc.a_zp95_ms2;
      sr.a_yp95_ms2 = mc.a_yp95_ms2;
      sr.n_mv_reason = mc.reason;
    }
    // Measured beside predicted (recording frame: lateral sign by the travel direction).
    const std::size_t n = ps.input.size();
    for (Channel c : {Channel::kAccZ, Channel::kAccY}) {
      auto it = measured.find({ps.segment_index, c});
      if (it == measured.end()) continue;
      std::vector<double> meas, pred;
      for (std::size_t k = k0; k < k1; ++k) {
        const std::size_t i = ps.direction > 0 ? k : n - 1 - k;
        if (std::isnan(it->second[i])) continue;
        meas.push_back(it->second[i]);
        pred.push_back(c == Channel::kAccZ ? r.acc_z[0][k] : ps.direction * r.acc_y[0][k]);
      }
      if (meas.empty()) continue;
      double mx = 0;
      for (double m : meas) mx = std::max(mx, std::abs(m));
      (c == Channel::kAccZ ? sr.measured_max_acc_z_ms2 : sr.measured_max_acc_y_ms2) = mx;
      (c == Channel::kAccZ ? sr.measured_corr_z : sr.measured_corr_y) = Correlation(meas, pred);
    }
    sr.ratio_z = sr.max_acc_z_ms2[0] / options.allowable_z_ms2;
    sr.ratio_y = sr.max_acc_y_ms2[0] / options.allowable_y_ms2;  // NaN without a lateral input
    sr.severity = Severity(prepared.has_lateral ? std::max(sr.ratio_z, sr.ratio_y) : sr.ratio_z, options.sections);
  };

  // Where each section lies in the prepared segments: (segment, k0, k1) of the scored window,
  // plus the samples that fall in the lead-in / lead-out.
  struct Place {
    std::size_t seg;
    std::size_t k0, k1;
  };
  std::vector<std::vector<Place>> places(section_total);
  std::vector<long long> in_lead_in(section_total, 0), in_lead_out(section_total, 0);
  for (std::size_t s = 0; s < prepared.segments.size(); ++s) {
    const auto& ps = prepared.segments[s];
    const double h = ps.input.spacing_m;
    const std::size_t n = ps.input.size();
    const double len = ps.length_m();
    long long cur = -1;
    for (std::size_t k = 0; k < n; ++k) {
      const double u = h * static_cast<double>(k);
      const long long sec = section_of(ps.ChainageAt(u));
      if (sec < 0 || sec >= static_cast<long long>(section_total)) continue;
      const auto si = static_cast<std::size_t>(sec);
      if (u < ps.lead_in_m + ps.settle_m) {
        ++in_lead_in[si];
        cur = -1;
        continue;
      }
      if (u > len - ps.lead_in_m) {
        ++in_lead_out[si];
        cur = -1;
        continue;
      }
      if (cur != sec || places[si].empty() || places[si].back().seg != s || places[si].back().k1 != k)
        places[si].push_back({s, k, k + 1});
      else
        places[si].back().k1 = k + 1;
      cur = sec;
    }
  }

  // A section whose time-engine run failed: "outside_model" (a wheelset beyond the flange
  // clearance or a non-finite state, docs/model.md "Range of validity") or "not_converged"
  // (Newton), counted apart; the run's message is the reason.
  auto unscored_by_model = [&](SectionResponse& sr, vtsdm::RunStatus status, const std::string& message) {
    const bool outside = status == vtsdm::RunStatus::kOutsideModel;
    sr.status = outside ? SectionStatus::kOutsideModel : SectionStatus::kNotConverged;
    sr.reason = "time engine: " + message;
    ++(outside ? out.outside_model_sections : out.not_converged_sections);
    out.sections.push_back(sr);
  };
  std::map<double, long long> speed_use;
  const dsp::WavelengthRange content = LevelEffectiveRange(record, options.sections);
  long long not_assessable = 0;
  std::string not_assessable_reason;
  long long linear_outside = 0;  // frf sections outside_model (a linear wheel lift), of out.outside_model_sections
  const double h0 = record.segments.front().spacing_m;
  const double expected = L / h0;
  for (std::size_t k = 0; k < section_total; ++k) {
    SectionResponse sr;
    sr.section_start_m = static_cast<double>(first + static_cast<long long>(k)) * L;
    sr.section_end_m = sr.section_start_m + L;
    sr.speed_ms = section_speed[k];
    sr.engine = options.engine == Engine::kTime ? "time" : "frf";
    // The longest contiguous window of the section.
    const Place* best = nullptr;
    long long scored_samples = 0;
    for (const auto& p : places[k]) {
      scored_samples += static_cast<long long>(p.k1 - p.k0);
      if (!best || p.k1 - p.k0 > best->k1 - best->k0) best = &p;
    }
    sr.valid_fraction = std::min(1.0, static_cast<double>(scored_samples) / expected);
    if (sr.valid_fraction < options.sections.min_valid_fraction || !best) {
      if (in_lead_in[k] > 0 || in_lead_out[k] > 0) {
        sr.status = in_lead_in[k] >= in_lead_out[k] ? SectionStatus::kLeadIn : SectionStatus::kLeadOut;
        sr.reason = fmt::format(
            "{:.0f} % of the section lies in the {} ({}), {:.0f} % outside it (at least {:.0f} % needed)",
            100.0 * static_cast<double>(std::max(in_lead_in[k], in_lead_out[k])) / expected,
            sr.status == SectionStatus::kLeadIn ? "lead-in" : "lead-out",
            sr.status == SectionStatus::kLeadIn
                ? fmt::format("{:g} m taper and {:.0f} m for the {} ({:.2f} Hz, damping {:.3f}) to build up", out.lead_in_m,
                              out.settle_m, settling.mode, settling.frequency_hz, settling.damping_ratio)
                : fmt::format("{:g} m taper", out.lead_in_m),
            100 * sr.valid_fraction, 100 * options.sections.min_valid_fraction);
      } else {
        sr.status = SectionStatus::kNoData;
        sr.reason = "no model input in this section (gap, short segment or outside the run)";
      }
      out.sections.push_back(sr);
      continue;
    }
    if (std::isnan(sr.speed_ms)) {
      sr.status = SectionStatus::kNoSpeed;
      sr.reason = "no speed: give --line-speeds, --line-speed-kmh or a run with a speed channel";
      out.sections.push_back(sr);
      continue;
    }
    if (auto why = CarbodyBeyondContent(sr.speed_ms, settling.frequency_hz, settling.mode, content); !why.empty()) {
      sr.status = SectionStatus::kNotAssessable;
      sr.reason = why;
      ++not_assessable;
      if (not_assessable_reason.empty()) not_assessable_reason = scoring::NotAssessableReason(content);
      out.sections.push_back(sr);
      continue;
    }
    const auto& ps = prepared.segments[best->seg];
    const auto& r = series_at(sr.speed_ms, best->seg);
    sr.window_start_m = ps.ChainageAt(ps.input.spacing_m * static_cast<double>(best->k0));
    sr.window_end_m = ps.ChainageAt(ps.input.spacing_m * static_cast<double>(best->k1 - 1));
    if (sr.window_start_m > sr.window_end_m) std::swap(sr.window_start_m, sr.window_end_m);
    for (std::size_t i = best->k0; i < best->k1; ++i) sr.bridged_samples += ps.bridged[i];
    // A dropout: the model ran over the straight line that bridges it, not over measured track,
    // so its response there says nothing about the track (both rails' level missing over a
    // defect read as 0.07 m/s^2, "ok"). The same minimum as the geometry statistics.
    const double measured = 1.0 - static_cast<double>(sr.bridged_samples) / static_cast<double>(best->k1 - best->k0);
    if (measured < options.sections.min_valid_fraction) {
      sr.status = SectionStatus::kNoData;
      sr.reason = fmt::format("{} of the {} model input samples of the section are bridged over missing geometry: "
                              "{:.0f} % measured, at least {:.0f} % needed",
                              sr.bridged_samples, best->k1 - best->k0, 100 * measured,
                              100 * options.sections.min_valid_fraction);
      out.sections.push_back(sr);
      continue;
    }
    if (!vtsdm::Usable(r.status)) {
      unscored_by_model(sr, r.status, r.message);
      continue;
    }
    sr.status = SectionStatus::kScored;
    fill_section(sr, ps, r, best->k0, best->k1);
    ++speed_use[sr.speed_ms];
    // A linear wheel load at or below 0 (unloading >= 1): the wheel would lift, contact is lost
    // and the linear model (contact always closed) does not hold there: its wheel loads, Q/P and
    // the carbody response that goes with them are not results about the track (a 500 mm spike
    // gave unloading 81 and a wheel load of -5541 kN, and the section read ok).
    const bool linear_lift = options.engine != Engine::kTime && sr.max_unloading_ratio >= 1.0;
    // auto: the time engine (loss of contact modelled) for the sections at or above the watch
    // level and for those where the linear model lifts a wheel.
    if (options.engine == Engine::kFrf && linear_lift) {
      sr.status = SectionStatus::kOutsideModel;
      sr.reason = fmt::format(
          "frf engine: the linear wheel load reaches {:.0f} kN (unloading {:.2f} >= 1): the wheel would lift, contact "
          "is lost and the linear model does not hold (docs/model.md \"Range of validity\"); score it with --engine "
          "time or auto",
          1e-3 * sr.min_wheel_load_n, sr.max_unloading_ratio);
      ++out.outside_model_sections;
      ++linear_outside;
      out.sections.push_back(sr);
      continue;
    }
    if (options.engine == Engine::kAuto && (sr.severity > 0 || linear_lift)) {
      const double h = ps.input.spacing_m;
      const auto& lv = linear_at(sr.speed_ms);
      const double settle = std::max(ps.lead_in_m, lv.MemoryS(1e-3) * sr.speed_ms);  // start transient below 1e-3
      const auto margin = static_cast<std::size_t>(std::ceil((ps.lead_in_m + settle) / h));
      const std::size_t w0 = best->k0 > margin ? best->k0 - margin : 0;
      const std::size_t w1 = std::min(ps.input.size(), best->k1 + margin);
      auto window_of = [&](const vtsdm::RailInput& in) {
        vtsdm::RailInput win;
        win.spacing_m = h;
        auto cut = [&](const std::vector<double>& x) {
          return x.empty() ? x : std::vector<double>(x.begin() + static_cast<long>(w0), x.begin() + static_cast<long>(w1));
        };
        win.left_m = cut(in.left_m);
        win.right_m = cut(in.right_m);
        win.lateral_m = cut(in.lateral_m);
        const auto taper = static_cast<std::size_t>(std::ceil(ps.lead_in_m / h));
        const std::size_t rise = w0 > 0 ? 1 : 0, fall = w1 < ps.input.size() ? 1 : 0;
        for (auto* x : {&win.left_m, &win.right_m, &win.lateral_m})
          if (!x->empty()) TaperWindow(*x, rise, fall, taper);
        return win;
      };
      auto t = vtsdm::SimulateTrackInput(vehicle, window_of(ps.input), time_options(sr.speed_ms));
      if (ps.separate_wheel_input())
        TakeWheelOutputs(t, vtsdm::SimulateTrackInput(vehicle, window_of(ps.wheel_input), time_options(sr.speed_ms)));
      SmoothQOverP(t, ps.input.spacing_m);
      sr.frf_max_acc_z_ms2 = sr.max_acc_z_ms2[0];
      sr.engine = "time";
      if (!vtsdm::Usable(t.status)) {
        unscored_by_model(sr, t.status, t.message);
        continue;
      }
      // Shift the window's series back onto the segment's indices.
      vtsdm::ResponseSeries full;
      auto place = [&](const std::vector<double>& x) {
        std::vector<double> y(ps.input.size(), 0.0);
        std::copy(x.begin(), x.end(), y.begin() + static_cast<long>(w0));
        return y;
      };
      for (int p = 0; p < 3; ++p) {
        full.acc_z[p] = place(t.acc_z[p]);
        full.acc_y[p] = place(t.acc_y[p]);
      }
      full.unloading_ratio = place(t.unloading_ratio);
      full.q_over_p = place(t.q_over_p);
      full.min_wheel_load_n = place(t.min_wheel_load_n);
      full.rail_deflection_m = place(t.rail_deflection_m);
      full.wheel_lift_s = place(t.wheel_lift_s);
      fill_section(sr, ps, full, best->k0, best->k1);
    }
    if (sr.severity > 0) {
      const std::string band = prepared.band.Label();
      const bool lateral_worse = sr.ratio_y > sr.ratio_z;
      const double value = lateral_worse ? sr.max_acc_y_ms2[0] : sr.max_acc_z_ms2[0];
      const double limit = lateral_worse ? options.allowable_y_ms2 : options.allowable_z_ms2;
      const double at = lateral_worse ? sr.max_acc_y_chainage_m[0] : sr.max_acc_z_chainage_m[0];
      out.findings.push_back(
          {"response", lateral_worse ? Channel::kAccY : Channel::kAccZ, band, sr.section_start_m, sr.section_end_m, at,
           value, limit, std::max(sr.ratio_z, sr.ratio_y), sr.severity, sr.speed_ms, kNaN,
           // Three significant digits: 0.0512 against 0.0500, not 0.05 against 0.05 with ratio 1.07.
           fmt::format("predicted carbody {} acceleration {:#.3g} m/s^2 at {:.1f} m vs allowable {:#.3g} m/s^2 ({}, {:.0f} "
                       "km/h, {} engine, {} band)",
                       lateral_worse ? "lateral" : "vertical", value, at, limit, options.vehicle_name,
                       units::MsToKmh(sr.speed_ms), sr.engine, band)});
    }
    out.sections.push_back(sr);
  }
  {
    // Wheel lift is reported, not hidden in a Q/P of P = 0 (docs/model.md "Wheel lift").
    long long lifted = 0;
    const SectionResponse* longest = nullptr;
    for (const auto& s : out.sections)
      if (s.status == SectionStatus::kScored && s.wheel_lift_s > 0) {
        ++lifted;
        if (!longest || s.wheel_lift_s > longest->wheel_lift_s) longest = &s;
      }
    if (longest)
      out.warnings.push_back(fmt::format(
          "wheel lift (a wheel load of 0) in {} scored section{}: longest {:.1f} ms at {:.0f}-{:.0f} m ({} engine); Q/P "
          "there is over the wheels in contact and overstated near lift (linear creep, not limited by friction) "
          "(docs/model.md \"Wheel lift\")",
          lifted, lifted == 1 ? "" : "s", 1e3 * longest->wheel_lift_s, longest->section_start_m, longest->section_end_m,
          longest->engine));
  }
  if (not_assessable > 0)
    out.warnings.push_back(fmt::format("{} sections: {} not assessable for the carbody response (not ok, not findings): "
                                       "{}; --assume-band MIN:MAX overrides the estimate",
                                       section_total, not_assessable, not_assessable_reason));
  if (out.outside_model_sections > linear_outside)
    out.warnings.push_back(fmt::format(
        "{} sections not scored (outside_model): the time engine's run left the model's range of validity (a wheelset "
        "beyond the flange clearance of {:.1f} mm, or a non-finite state; docs/model.md \"Range of validity\")",
        out.outside_model_sections - linear_outside, units::MToMm(options.vehicle.flange_clearance_m)));
  if (linear_outside > 0)
    out.warnings.push_back(fmt::format(
        "{} sections not scored (outside_model): the frf engine's linear wheel load reaches 0 there (unloading >= 1: "
        "the wheel would lift, the linear model does not hold; docs/model.md \"Range of validity\"); score them with "
        "--engine time or auto",
        linear_outside));
  if (out.not_converged_sections > 0)
    out.warnings.push_back(fmt::format("{} sections not scored (not_converged): time-engine steps did not converge",
                                       out.not_converged_sections));

  // The series at the most used speed, in the recording's frame, for reports.
  if (!speed_use.empty()) {
    const double v = std::max_element(speed_use.begin(), speed_use.end(), [](const auto& a, const auto& b) {
                       return a.second < b.second;
                     })->first;
    for (std::size_t s = 0; s < prepared.segments.size(); ++s) {
      const auto& ps = prepared.segments[s];
      const auto& r = series_at(v, s);
      SegmentSeries ss;
      ss.segment_index = ps.segment_index;
      ss.first_chainage_m = ps.first_chainage_m;
      ss.direction = ps.direction;
      ss.spacing_m = ps.input.spacing_m;
      ss.speed_ms = v;
      for (std::size_t k = 0; k < r.acc_z[0].size(); ++k) {
        ss.acc_z_ms2.push_back(static_cast<float>(r.acc_z[0][k]));
        if (prepared.has_lateral) ss.acc_y_ms2.push_back(static_cast<float>(ps.direction * r.acc_y[0][k]));
      }
      out.series.push_back(std::move(ss));
    }
  }
  return out;
}

}  // namespace trackwave::response
