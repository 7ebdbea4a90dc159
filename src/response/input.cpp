// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/response/input.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "trackwave/core/numbers.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/dsp/masked.hpp"
#include "trackwave/vtsdm/modal.hpp"

namespace trackwave::response {

namespace {

// Masked samples bridged as dsp::BandpassZeroPhase bridges them (dsp/masked.hpp). Marks the
// bridged samples.
std::vector<double> Bridge(const std::vector<double>& x, std::vector<unsigned char>& bridged) {
  if (std::all_of(x.begin(), x.end(), [](double v) { return std::isnan(v); }))
    throw InputError("a level or alignment channel of a segment is masked throughout");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isnan(x[i])) bridged[i] = 1;
  return dsp::BridgeMasked(x);
}

double MetadataNumber(const TrackRecord& r, const char* key, double fallback) {
  auto it = r.metadata.find(key);
  if (it == r.metadata.end()) return fallback;
  return ParseReal(it->second).value_or(fallback);  // ingest refuses a value that is not a number
}

}  // namespace

CarbodySettling CarbodySettlingTime(const vtsdm::AssembledVehicle& vehicle, double tolerance) {
  if (!(tolerance > 0 && tolerance < 1)) throw ConfigError(fmt::format("settling tolerance {}: expected 0-1", tolerance));
  CarbodySettling out;
  for (const auto& m : vtsdm::ModalAnalysis(vehicle)) {
    if (m.dominant_dof != "carbody vertical" && m.dominant_dof != "carbody pitch") continue;
    if (!(m.damping_ratio > 0 && m.frequency_hz > 0)) continue;
    const double t = std::log(1 / tolerance) / (m.damping_ratio * 2 * units::kPi * m.frequency_hz);
    if (t > out.time_s) out = {t, m.label, m.frequency_hz, m.damping_ratio};
  }
  return out;
}

TravelDirection ParseTravel(const std::string& text) {
  if (text == "increasing") return TravelDirection::kIncreasing;
  if (text == "decreasing") return TravelDirection::kDecreasing;
  throw ConfigError(fmt::format("--travel {}: expected increasing or decreasing", text));
}

dsp::Band DefaultResponseBand(const TrackRecord& record) {
  if (record.segments.empty()) throw InputError("the run has no segments");
  double longest = 0;
  for (const auto& s : record.segments) longest = std::max(longest, s.end_chainage_m() - s.start_chainage_m);
  // The spacing the file was recorded at (TrackRecord::source_spacing_m), not its grid's.
  const double spacing = record.source_spacing_m > 0 ? record.source_spacing_m : record.segments.front().spacing_m;
  const double lo = std::max({kDefaultMinWavelengthM, 2 * spacing, MetadataNumber(record, "wavelength_min_m", 0)});
  const double hi = std::min({kDefaultMaxWavelengthM, longest, MetadataNumber(record, "wavelength_max_m", 1e300)});
  if (!(hi > lo))
    throw InputError(fmt::format("the run resolves no wavelengths in {:g}-{:g} m (spacing {:g} m, longest segment "
                                 "{:.1f} m)", kDefaultMinWavelengthM, kDefaultMaxWavelengthM, spacing, longest));
  return dsp::Band::Range(lo, hi);
}

dsp::Band DefaultWheelBand(const dsp::Band& response_band) {
  if (!(response_band.max_wavelength_m > kDefaultWheelMinWavelengthM) ||
      response_band.min_wavelength_m >= kDefaultWheelMinWavelengthM)
    return response_band;
  dsp::Band b = dsp::Band::Range(kDefaultWheelMinWavelengthM, response_band.max_wavelength_m);
  b.response = response_band.response;
  return b;
}

void TakeWheelOutputs(vtsdm::ResponseSeries& carbody, vtsdm::ResponseSeries&& wheel) {
  carbody.unloading_ratio = std::move(wheel.unloading_ratio);
  carbody.q_over_p = std::move(wheel.q_over_p);
  carbody.min_wheel_load_n = std::move(wheel.min_wheel_load_n);
  carbody.rail_deflection_m = std::move(wheel.rail_deflection_m);
  carbody.wheel_lift_s = std::move(wheel.wheel_lift_s);
  carbody.steps += wheel.steps;
  carbody.not_converged_steps += wheel.not_converged_steps;
  if (vtsdm::Usable(carbody.status) && !vtsdm::Usable(wheel.status)) {
    carbody.status = wheel.status;
    carbody.message = "wheel-rail band run: " + wheel.message;
  }
}

dsp::Band WheelForceBand(const dsp::Band& wheel_band, double speed_ms) {
  const double edge_m = speed_ms / kWheelForceLowpassHz;
  if (!(speed_ms > 0) || edge_m <= wheel_band.min_wavelength_m || edge_m >= wheel_band.max_wavelength_m)
    return wheel_band;
  dsp::Band b = dsp::Band::Range(edge_m, wheel_band.max_wavelength_m);
  b.response = wheel_band.response;
  return b;
}

void SmoothQOverP(vtsdm::ResponseSeries& series, double spacing_m) {
  auto& x = series.q_over_p;
  const std::size_t n = x.size();
  const auto w = static_cast<std::size_t>(std::max(1.0, std::round(kQOverPSlidingMeanM / spacing_m)));
  if (w <= 1 || n == 0) return;
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + x[i];
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i >= w / 2 ? i - w / 2 : 0, hi = std::min(n, lo + w);
    x[i] = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
  }
}

PreparedInput PrepareInput(const TrackRecord& record, const InputOptions& options) {
  PreparedInput out;
  out.band = options.band ? *options.band : DefaultResponseBand(record);
  if (!(out.band.min_wavelength_m > 0 && out.band.max_wavelength_m > out.band.min_wavelength_m))
    throw ConfigError(fmt::format("response band {}: expected 0 < min < max", out.band.Label()));
  // The user's band wins for every output; by default the wheel-rail outputs start at 3 m.
  out.wheel_band = options.wheel_band ? *options.wheel_band : options.band ? out.band : DefaultWheelBand(out.band);
  // By default the wheel forces' 20 Hz low-pass too (a band given is used as given).
  if (options.wheel_lowpass_speed_ms && !options.wheel_band && !options.band)
    out.wheel_band = WheelForceBand(out.wheel_band, *options.wheel_lowpass_speed_ms);
  if (!(out.wheel_band.min_wavelength_m > 0 && out.wheel_band.max_wavelength_m > out.wheel_band.min_wavelength_m))
    throw ConfigError(fmt::format("wheel-rail band {}: expected 0 < min < max", out.wheel_band.Label()));
  const bool separate = out.wheel_band.min_wavelength_m != out.band.min_wavelength_m ||
                        out.wheel_band.max_wavelength_m != out.band.max_wavelength_m ||
                        out.wheel_band.response != out.band.response;
  out.travel = options.travel ? *options.travel : record.travel_direction;
  const double lead_in = options.lead_in_m ? *options.lead_in_m : out.band.max_wavelength_m;
  if (!(lead_in >= 0)) throw ConfigError(fmt::format("lead-in {} m: expected >= 0", lead_in));
  if (!(options.settle_m >= 0)) throw ConfigError(fmt::format("settling length {} m: expected >= 0", options.settle_m));
  const bool has_l = record.Has(Channel::kLlLeft), has_r = record.Has(Channel::kLlRight);
  const bool has_cl = record.Has(Channel::kCrossLevel);
  if (!has_l && !has_r) throw InputError("the run has no longitudinal level (ll_left / ll_right): nothing drives the model");
  if (!(has_l && has_r))
    out.warnings.push_back(has_cl ? fmt::format("{} derived from {} and cross_level", has_l ? "ll_right" : "ll_left",
                                                has_l ? "ll_left" : "ll_right")
                                  : fmt::format("only {} recorded: applied to both rails (no roll input)",
                                                has_l ? "ll_left" : "ll_right"));
  const bool has_al = record.Has(Channel::kAlLeft), has_ar = record.Has(Channel::kAlRight);
  out.has_lateral = has_al || has_ar;
  if (!out.has_lateral) out.warnings.push_back("no alignment recorded: lateral response not computed");
  else if (!(has_al && has_ar))
    out.warnings.push_back(fmt::format("only {} recorded: used as the track centreline", has_al ? "al_left" : "al_right"));
  for (const dsp::Band* b : {&out.band, &out.wheel_band})
    if (b->min_wavelength_m < 2 * record.segments.front().spacing_m)
      throw ConfigError(fmt::format("{} band {}: the run's {:g} m spacing carries wavelengths down to {:g} m only",
                                    b == &out.band ? "response" : "wheel-rail", b->Label(),
                                    record.segments.front().spacing_m, 2 * record.segments.front().spacing_m));

  const bool reverse = out.travel == TravelDirection::kDecreasing;
  for (std::size_t si = 0; si < record.segments.size(); ++si) {
    const Segment& seg = record.segments[si];
    const std::size_t n = seg.size();
    const double length = seg.end_chainage_m() - seg.start_chainage_m;
    // The vehicle (about 25 m) must leave the lead-in and reach the lead-out with room to score.
    if (length < 2 * lead_in + options.settle_m + 50) {
      out.warnings.push_back(fmt::format("segment {} ({:.0f}-{:.0f} m, {:.0f} m) is shorter than its lead-in and "
                                         "lead-out ({:g} m each), the carbody's settling length ({:.0f} m) and 50 m: "
                                         "not simulated",
                                         si + 1, seg.start_chainage_m, seg.end_chainage_m(), length, lead_in,
                                         options.settle_m));
      continue;
    }
    PreparedSegment ps;
    ps.segment_index = si;
    ps.lead_in_m = lead_in;
    ps.settle_m = options.settle_m;
    ps.bridged.assign(n, 0);
    // The channels bridged once (marking ps.bridged), then filtered to each band.
    std::map<Channel, std::vector<double>> bridged;
    for (Channel c : {Channel::kLlLeft, Channel::kLlRight, Channel::kCrossLevel, Channel::kAlLeft, Channel::kAlRight}) {
      const bool used = c == Channel::kLlLeft ? has_l : c == Channel::kLlRight ? has_r
                        : c == Channel::kCrossLevel ? has_cl && !(has_l && has_r)
                        : c == Channel::kAlLeft ? has_al : has_ar;
      if (used) bridged[c] = Bridge(seg.channels.at(c), ps.bridged);
    }
    const double h = seg.spacing_m;
    // The model input in one band: filtered, tapered in and out, in the travel frame.
    auto make_input = [&](const dsp::Band& band, int order) {
      auto filtered = [&](Channel c) { return dsp::BandpassZeroPhase(bridged.at(c), h, band, order); };
      std::vector<double> left, right, lateral;
      if (has_l) left = filtered(Channel::kLlLeft);
      if (has_r) right = filtered(Channel::kLlRight);
      if (!(has_l && has_r)) {
        std::vector<double> cl;
        if (has_cl) cl = filtered(Channel::kCrossLevel);
        std::vector<double>& missing = has_l ? right : left;
        const std::vector<double>& known = has_l ? left : right;
        missing = known;
        if (has_cl)
          for (std::size_t i = 0; i < n; ++i) missing[i] = has_l ? known[i] - cl[i] : known[i] + cl[i];
      }
      if (out.has_lateral) {
        std::vector<double> al = has_al ? filtered(Channel::kAlLeft) : std::vector<double>{};
        std::vector<double> ar = has_ar ? filtered(Channel::kAlRight) : std::vector<double>{};
        lateral.resize(n);
        for (std::size_t i = 0; i < n; ++i)
          lateral[i] = has_al && has_ar ? 0.5 * (al[i] + ar[i]) : has_al ? al[i] : ar[i];
      }
      // Raised-cosine taper in and out.
      for (std::size_t i = 0; i < n; ++i) {
        const double from_end = std::min(static_cast<double>(i), static_cast<double>(n - 1 - i)) * h;
        if (from_end >= lead_in) continue;
        const double w = 0.5 * (1 - std::cos(units::kPi * from_end / lead_in));
        left[i] *= w;
        right[i] *= w;
        if (!lateral.empty()) lateral[i] *= w;
      }
      vtsdm::RailInput in;
      in.spacing_m = h;
      if (reverse) {
        // The vehicle's left is the track's right; its +y is the track's -y.
        std::reverse(left.begin(), left.end());
        std::reverse(right.begin(), right.end());
        std::reverse(lateral.begin(), lateral.end());
        for (auto& v : lateral) v = -v;
        in.left_m = std::move(right);
        in.right_m = std::move(left);
      } else {
        in.left_m = std::move(left);
        in.right_m = std::move(right);
      }
      in.lateral_m = std::move(lateral);
      return in;
    };
    ps.input = make_input(out.band, options.filter_order);
    if (separate) ps.wheel_input = make_input(out.wheel_band, options.wheel_filter_order);
    if (reverse) {
      ps.bridged = std::vector<unsigned char>(ps.bridged.rbegin(), ps.bridged.rend());
      ps.first_chainage_m = seg.end_chainage_m();
      ps.direction = -1;
    } else {
      ps.first_chainage_m = seg.start_chainage_m;
      ps.direction = 1;
    }
    out.segments.push_back(std::move(ps));
  }
  return out;
}

}  // namespace trackwave::response
