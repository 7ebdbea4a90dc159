// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The grid of sections a record is scored on, and each section's speed: one rule for the
/// geometry statistics (scoring::AnalyzeRecord) and the response scoring (response::ScoreResponse).
#include <cstddef>
#include <map>
#include <optional>
#include <vector>

#include "trackwave/core/record.hpp"
#include "trackwave/scoring/tables.hpp"

namespace trackwave::scoring {

/// Where the speed of a section comes from, in this order of precedence.
struct SpeedSource {
  std::optional<LineSpeedProfile> line_speeds;
  std::optional<double> fixed_speed_ms;
  bool use_speed_channel = true;
};

/// Sections on round chainage: section k is [k L, (k + 1) L), L = section_m; the grid holds the
/// sections first..last that the record's segments touch (gaps included), by offset k - first.
struct SectionGrid {
  double section_m = 0;  ///< L [m]
  long long first = 0;   ///< index k of the first section
  long long last = -1;   ///< index k of the last section

  /// The number of sections, last - first + 1.
  std::size_t size() const { return static_cast<std::size_t>(last - first + 1); }
  /// Index k of the section holding `chainage_m` (any chainage, inside the grid or not).
  long long IndexOf(double chainage_m) const;
  /// Offset of the section holding `chainage_m` from the first: negative or >= size() outside.
  long long OffsetOf(double chainage_m) const { return IndexOf(chainage_m) - first; }
  /// Index k of the section at `offset`.
  long long IndexAt(std::size_t offset) const { return first + static_cast<long long>(offset); }
  /// Start chainage [m] of section k.
  double StartOf(long long k) const { return static_cast<double>(k) * section_m; }
  /// Middle chainage [m] of section k (where a line-speed profile is read).
  double MidOf(long long k) const { return (static_cast<double>(k) + 0.5) * section_m; }
};

/// The grid of `record` for sections of `section_m`. Throws InputError for a record without
/// segments (no samples, so no section to score) and ConfigError for section_m <= 0.
SectionGrid MakeSectionGrid(const TrackRecord& record, double section_m);

/// The speed of each section of `grid` [m/s], by offset: the line-speed file at the section's
/// middle, the fixed speed, else the mean of the run's valid speed samples in the section (when
/// `speeds.use_speed_channel`); nullopt for a section without any.
std::vector<std::optional<double>> SectionSpeedsOnGrid(const TrackRecord& record, const SectionGrid& grid,
                                                       const SpeedSource& speeds);

/// SectionSpeedsOnGrid by section index k, sections without a speed absent; empty for a record
/// without segments.
std::map<long long, double> SectionSpeeds(const TrackRecord& record, const SpeedSource& speeds, double section_m);

}  // namespace trackwave::scoring
