// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Hand-made report inputs for the report's unit tests: a 2 km run of ten sections, and a
// vehicle response over them.
#include <cmath>
#include <functional>
#include <vector>

#include "trackwave/core/units.hpp"
#include "trackwave/report/html.hpp"

namespace trackwave::report::testing {

// A 2 km run on a 0.25 m grid, ten 200 m sections with statistics; `speed_kmh` per section.
inline ReportInput TenSections(const std::vector<double>& speed_kmh) {
  ReportInput in;
  in.run_id = 7;
  in.line = "HSR-T";
  in.track = "up";
  in.travel_direction = "increasing";
  Segment seg;
  seg.start_chainage_m = 1000;
  seg.spacing_m = 0.25;
  for (Channel c : {Channel::kLlLeft, Channel::kLlRight}) {
    auto& v = seg.channels[c];
    for (int i = 0; i <= 8000; ++i) v.push_back(1e-3 * std::sin(2 * M_PI * 0.25 * i / 110.0));
  }
  in.record.segments.push_back(seg);
  in.section_count = 10;
  in.thresholds.name = "paper-table3";
  in.thresholds.rows = {{units::KmhToMs(250), 80, 5e-3}, {units::KmhToMs(350), 110, 4e-3}};
  in.threshold_source = "paper-table3 (thresholds.csv)";
  for (int k = 0; k < 10; ++k) {
    const double v = speed_kmh[static_cast<std::size_t>(k)];
    const double lambda = v > 300 ? 110 : 80, amp = v > 300 ? 4e-3 : 5e-3;
    for (Channel c : {Channel::kLlLeft, Channel::kLlRight}) {
      scoring::SectionStat s{c, "sensitive", lambda / 2, 2 * lambda, 1000.0 + 200 * k, 1200.0 + 200 * k,
                             0.4e-3, (0.5 + 0.2 * k) * 1e-3 * (c == Channel::kLlLeft ? 1 : -1), 1100.0 + 200 * k, 1.0};
      s.speed_ms = units::KmhToMs(v);
      s.limit_m = amp;
      in.stats.push_back(s);
    }
  }
  in.generated_at = "2026-12-24T00:00:00Z";
  return in;
}

/// The CRH380's response over TenSections' sections at 350 km/h: `status(k)` for section k, the
/// given maxima in the scored ones (NaN elsewhere); allowables 1.0 and 0.6 m/s^2; no series.
inline ReportResponse TenResponseSections(const std::function<response::SectionStatus(int)>& status, double az_ms2,
                                   double ay_ms2) {
  ReportResponse r;
  r.vehicle = "crh380.toml";
  r.allowable_z_ms2 = 1.0;
  r.allowable_y_ms2 = 0.6;
  for (int k = 0; k < 10; ++k) {
    ReportResponse::Section s;
    s.section_start_m = 1000 + 200 * k;
    s.section_end_m = s.section_start_m + 200;
    s.status = status(k);
    s.speed_kmh = 350;
    const bool scored = s.status == response::SectionStatus::kScored;
    s.max_acc_z_ms2 = scored ? az_ms2 : std::nan("");
    s.max_acc_y_ms2 = scored ? ay_ms2 : std::nan("");
    r.sections.push_back(s);
  }
  return r;
}

}  // namespace trackwave::report::testing
