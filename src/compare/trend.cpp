// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/compare/trend.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "trackwave/core/date.hpp"
#include "trackwave/core/error.hpp"

namespace trackwave::compare {

const char* ToString(TrendStatus s) {
  switch (s) {
    case TrendStatus::kExceeded: return "exceeded";
    case TrendStatus::kGrowing: return "growing";
    case TrendStatus::kStable: return "stable";
    case TrendStatus::kUndetermined: break;
  }
  return "undetermined";
}

namespace {

constexpr double kDaysPerYear = 365.25;

// The least-squares line of the values over time, in years from the first date `first`: its
// mean time and value, and the spread of the times.
struct Line {
  double mt = 0, mv = 0, stt = 0;
};

// Fits the line and sets the fit's rate, its value at the last date and (from 3 runs) the
// rate's standard error. `t`: each sample's date [days].
Line FitLine(const std::vector<TrendSample>& samples, std::vector<double> t, long long first, long long last,
             TrendFit& fit) {
  // Centred sums, in years from the first date.
  Line l;
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = (t[i] - static_cast<double>(first)) / kDaysPerYear;
    l.mt += t[i];
    l.mv += samples[i].value;
  }
  const double n = static_cast<double>(t.size());
  l.mt /= n;
  l.mv /= n;
  double stv = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    l.stt += (t[i] - l.mt) * (t[i] - l.mt);
    stv += (t[i] - l.mt) * (samples[i].value - l.mv);
  }
  fit.rate_per_year = stv / l.stt;
  const double t_last = static_cast<double>(last - first) / kDaysPerYear;
  fit.value_at_last = l.mv + fit.rate_per_year * (t_last - l.mt);
  if (samples.size() >= 3) {
    double ssr = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double r = samples[i].value - (l.mv + fit.rate_per_year * (t[i] - l.mt));
      ssr += r * r;
    }
    fit.rate_standard_error_per_year = std::sqrt(ssr / (n - 2) / l.stt);
  }
  return l;
}

// The status of a fit below the limit and the date it reaches the limit, or why none is
// given: too few runs, too short a span, a rate within the noise, no limit, beyond 100 years.
void Project(const Line& l, std::size_t runs, long long first, long long last, double limit, TrendFit& fit) {
  // Enough evidence to tell growth from noise?
  if (runs < kMinRunsForProjection) {
    fit.projection_withheld = fmt::format("{} runs: a rate from fewer than {} runs has no error estimate", runs,
                                          kMinRunsForProjection);
    return;
  }
  if (last - first < kMinSpanDaysForProjection) {
    fit.projection_withheld =
        fmt::format("the runs span {} days: a projection needs {} at least", last - first, kMinSpanDaysForProjection);
    return;
  }
  if (!(fit.rate_per_year > kSignificance * fit.rate_standard_error_per_year)) {
    fit.status = TrendStatus::kStable;
    fit.projection_withheld =
        fit.rate_per_year > 0
            ? fmt::format("rate {:+.3g} +- {:.2g} per year: below {:g} standard errors, not significant",
                          fit.rate_per_year, fit.rate_standard_error_per_year, kSignificance)
            : "not growing";
    return;
  }
  fit.status = TrendStatus::kGrowing;
  if (!std::isfinite(limit)) {
    fit.projection_withheld = "no limit for this metric";
    return;
  }
  const double t_last = static_cast<double>(last - first) / kDaysPerYear;
  const double t_cross = l.mt + (limit - l.mv) / fit.rate_per_year;
  // Beyond 100 years the projection says "not in any planning horizon": no date.
  if (t_cross - t_last >= 100.0) {
    fit.projection_withheld = "reaches the limit more than 100 years after the latest run";
    return;
  }
  // The latest value is below the limit; a fitted line that crosses before the latest run (a
  // noisy earlier run) is due now: the latest run's date, never a date in the past.
  fit.projected_date = IsoDateFromDays(std::max(last, first + static_cast<long long>(std::floor(t_cross * kDaysPerYear + 0.5))));
}

}  // namespace

TrendFit FitTrend(const std::vector<TrendSample>& samples, double limit) {
  TrendFit fit;
  if (samples.empty()) {
    fit.projection_withheld = "no runs";
    return fit;
  }
  std::vector<double> t;
  std::vector<long long> days;
  long long first = 0, last = 0;
  for (const auto& s : samples) {
    const auto d = ParseIsoDate(s.date);
    if (!d) throw InputError("trend: run " + std::to_string(s.run_id) + " has no valid date (\"" + s.date + "\")");
    if (t.empty() || *d < first) first = *d;
    if (t.empty() || *d > last) last = *d;
    t.push_back(static_cast<double>(*d));
    days.push_back(*d);
  }
  // The runs by date (stable: runs of one day keep their order).
  std::vector<std::size_t> by_date(samples.size());
  for (std::size_t i = 0; i < by_date.size(); ++i) by_date[i] = i;
  std::stable_sort(by_date.begin(), by_date.end(), [&](std::size_t a, std::size_t b) { return days[a] < days[b]; });
  if (std::isfinite(limit) && samples[by_date.back()].value >= limit) {
    fit.status = TrendStatus::kExceeded;
    std::size_t k = by_date.size() - 1;
    while (k > 0 && samples[by_date[k - 1]].value >= limit) --k;
    fit.projected_date = IsoDateFromDays(days[by_date[k]]);
  }
  if (first == last) {
    if (fit.status != TrendStatus::kExceeded)
      fit.projection_withheld = samples.size() == 1 ? "one run: no rate" : "all runs on one date: no rate";
    return fit;
  }
  const Line line = FitLine(samples, std::move(t), first, last, fit);
  if (fit.status != TrendStatus::kExceeded) Project(line, samples.size(), first, last, limit, fit);
  return fit;
}

}  // namespace trackwave::compare
