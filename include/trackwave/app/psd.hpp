// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Use case: the Welch PSD of a run's channels, computed from a record and stored with the run.
#include <string>
#include <vector>

#include "trackwave/core/record.hpp"
#include "trackwave/core/shared_loop.hpp"
#include "trackwave/store/database.hpp"

namespace trackwave::app {

struct PsdSettings {
  double segment_m = 400.0;  ///< Welch window length
  double overlap = 0.5;      ///< fraction of the window, 0 <= overlap < 1
  std::string Validate() const;  ///< empty when valid
};

/// Welch PSD of one channel over all segments of the record (windows with a masked sample are
/// skipped). Throws InputError when the record has no such channel, ConfigError when the
/// window does not fit the spacing, NumericalError when no window fits the record.
store::StoredPsd ComputePsd(const TrackRecord& record, Channel channel, const PsdSettings& settings);

/// The PSD of each geometry channel the record has (ll_left, ll_right, al_left, al_right). A
/// channel on which no window fits (a record shorter than the window, a channel masked
/// throughout) has none; `skipped`, if given, receives why. `threads` > 1 computes channels at
/// once, as can `helpers` that join (the result is the same, in the same order).
std::vector<store::StoredPsd> GeometryPsds(const TrackRecord& record, const PsdSettings& settings,
                                           std::vector<std::string>* skipped = nullptr, unsigned threads = 1,
                                           core::LoopHelpers* helpers = nullptr);

/// Stores the PSDs with the run (each replaces one of the same channel, window and overlap).
void StorePsds(store::Database& db, long long run_id, const std::vector<store::StoredPsd>& psds);

}  // namespace trackwave::app
