// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/scoring/sections.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "trackwave/core/error.hpp"

namespace trackwave::scoring {

long long SectionGrid::IndexOf(double chainage_m) const {
  return static_cast<long long>(std::floor(chainage_m / section_m));
}

SectionGrid MakeSectionGrid(const TrackRecord& record, double section_m) {
  if (!(section_m > 0)) throw ConfigError(fmt::format("section length {} m: expected > 0", section_m));
  // Without segments the range below would be max - min + 1 of long long: a signed overflow.
  if (record.segments.empty()) throw InputError("the record has no segments (no samples to score)");
  SectionGrid grid;
  grid.section_m = section_m;
  grid.first = std::numeric_limits<long long>::max();
  grid.last = std::numeric_limits<long long>::min();
  for (const auto& seg : record.segments) {
    grid.first = std::min(grid.first, grid.IndexOf(seg.start_chainage_m));
    grid.last = std::max(grid.last, grid.IndexOf(seg.end_chainage_m()));
  }
  return grid;
}

std::vector<std::optional<double>> SectionSpeedsOnGrid(const TrackRecord& record, const SectionGrid& grid,
                                                       const SpeedSource& speeds) {
  std::vector<double> sum(grid.size(), 0.0);
  std::vector<std::size_t> count(grid.size(), 0);
  if (speeds.use_speed_channel && record.Has(Channel::kSpeed)) {
    for (const auto& seg : record.segments) {
      const auto& v = seg.channels.at(Channel::kSpeed);
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (std::isnan(v[i])) continue;
        const auto k = static_cast<std::size_t>(grid.OffsetOf(seg.ChainageAt(i)));
        sum[k] += v[i];
        ++count[k];
      }
    }
  }
  std::vector<std::optional<double>> out(grid.size());
  for (std::size_t k = 0; k < grid.size(); ++k) {
    auto& s = out[k];
    if (speeds.line_speeds) s = speeds.line_speeds->SpeedAt(grid.MidOf(grid.IndexAt(k)));
    if (!s && speeds.fixed_speed_ms) s = speeds.fixed_speed_ms;
    if (!s && speeds.use_speed_channel && count[k] > 0) s = sum[k] / static_cast<double>(count[k]);
  }
  return out;
}

std::map<long long, double> SectionSpeeds(const TrackRecord& record, const SpeedSource& speeds, double section_m) {
  std::map<long long, double> out;
  if (record.segments.empty()) return out;
  const SectionGrid grid = MakeSectionGrid(record, section_m);
  const auto by_offset = SectionSpeedsOnGrid(record, grid, speeds);
  for (std::size_t k = 0; k < by_offset.size(); ++k)
    if (by_offset[k]) out[grid.IndexAt(k)] = *by_offset[k];
  return out;
}

}  // namespace trackwave::scoring
