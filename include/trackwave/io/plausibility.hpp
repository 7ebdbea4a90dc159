// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Physical plausibility of a table as read: unit mistakes that no track can produce are
/// refused, ones that real data could still show are warned about, and isolated spikes that no
/// rail can have are masked. Part of BuildRecord's validation (docs/formats.md).
#include <cstddef>
#include <vector>

#include "trackwave/core/record.hpp"
#include "trackwave/io/reader.hpp"

namespace trackwave::io {

/// Bounds, SI. Each is explained where it is used (plausibility.cpp) and in docs/formats.md.
inline constexpr double kMinRowSpacingM = 0.05;       ///< median step below: chainage not in metres
inline constexpr double kMaxRowSpacingM = 10.0;       ///< median step above: no level/alignment record
inline constexpr double kMaxGaugeDeviationM = 0.100;  ///< |gauge deviation| above: absolute gauge
inline constexpr double kMinChannelStdM = 1e-6;       ///< std below (1e-3 mm): metres as mm, or dead
inline constexpr double kSuspectChannelStdM = 5e-5;   ///< std below (0.05 mm): warned
inline constexpr std::size_t kStdCheckMinSamples = 200;  ///< fewer valid samples: std not judged

struct Plausibility {
  std::vector<Repair> warnings;
  double median_step_m = 0;  ///< median |step| between successive rows (0: none)
};

/// A validation finding that changed nothing (kind "suspect_units", or "suspect_coverage" for a
/// level or alignment channel missing in half its rows or more): kept with the repairs, shown
/// as a warning.
inline bool IsWarning(const Repair& r) { return r.kind.rfind("suspect_", 0) == 0; }

/// Refuses (InputError naming the file, line, channel, value and what was expected) a table whose
/// chainage steps are not metres of a level/alignment recording, whose gauge deviation holds an
/// absolute gauge, or whose geometry channel is flatter than any measured track; returns a
/// warning (kind "suspect_units", count 0: nothing changed) for a channel that is implausibly
/// smooth but could be real. Rows are in file order.
Plausibility CheckPlausibility(const RawTable& table);

/// The spike limit at sample spacing h: how far a longitudinal level or alignment sample can lie
/// from the level of its neighbours (explained in plausibility.cpp).
double SpikeLimitM(double spacing_m);

/// Masks (NaN) isolated spikes of longitudinal level and alignment: runs of 1-3 samples that lie
/// more than SpikeLimitM(step) from the neighbours on both sides, which agree with each other.
/// The table's rows are in increasing chainage (`reversed`: the file's order reversed, for the
/// line numbers); `rows` lists the `kept` rows that count (empty: rows 0 to kept - 1). Returns one
/// "masked_spike" repair per channel with spikes.
std::vector<Repair> MaskSpikes(RawTable& table, const std::vector<std::size_t>& rows, std::size_t kept,
                               bool reversed);

}  // namespace trackwave::io
