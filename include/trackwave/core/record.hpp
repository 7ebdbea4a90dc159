// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// A track recording after ingestion: uniformly spaced segments in increasing chainage, SI
/// values, NaN for masked samples, and the list of repairs that produced it.
#include <map>
#include <string>
#include <vector>

#include "trackwave/core/channel.hpp"

namespace trackwave {

/// One contiguous, uniformly sampled stretch. Sample i lies at start_chainage_m + i * spacing_m.
struct Segment {
  double start_chainage_m = 0.0;
  double spacing_m = 0.25;
  std::map<Channel, std::vector<double>> channels;  ///< SI values; NaN = masked

  std::size_t size() const { return channels.empty() ? 0 : channels.begin()->second.size(); }
  double end_chainage_m() const {
    return start_chainage_m + spacing_m * static_cast<double>(size() == 0 ? 0 : size() - 1);
  }
  double ChainageAt(std::size_t i) const {
    return start_chainage_m + spacing_m * static_cast<double>(i);
  }
};

/// What validation changed, with a count and a human-readable detail.
struct Repair {
  std::string kind;    ///< e.g. "resampled", "gap_split", "masked", "repeated_chainage"
  long long count = 0;
  std::string detail;
};

enum class TravelDirection { kIncreasing, kDecreasing };

struct TrackRecord {
  std::map<std::string, std::string> metadata;  ///< line, track, direction, date, vehicle, ...
  TravelDirection travel_direction = TravelDirection::kIncreasing;
  std::vector<Segment> segments;
  std::vector<Repair> repairs;
  long long source_rows = 0;
  /// The spacing the source rows were recorded at: the coarsest segment's median step before
  /// resampling (0: not known; take the segments'). A record read back from a database has it
  /// from runs.resolvable_min_wavelength_m (store::Database::LoadRecord) unless the measuring
  /// system's minimum wavelength set that. A record resampled to a finer grid resolves no
  /// shorter waves than this allows (scoring::RunResolvableRange).
  double source_spacing_m = 0;

  bool Has(Channel c) const {
    return !segments.empty() && segments.front().channels.count(c) > 0;
  }
  std::size_t SampleCount() const {
    std::size_t n = 0;
    for (const auto& s : segments) n += s.size();
    return n;
  }
};

const char* ToString(TravelDirection d);

}  // namespace trackwave
