// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Use case: FFTW wisdom kept in a file (`trackwave tune-fft` writes it, every command reads it
/// at start; docs/commands.md). The transforms themselves are dsp's (dsp/fft.hpp).
#include <string>
#include <vector>

#include "trackwave/dsp/fft.hpp"

namespace trackwave::app {

enum class WisdomFile { kImported, kMissing, kInvalid };

/// Reads the wisdom in `path` into FFTW's planner (before the first transform). A missing file
/// is kMissing; one FFTW cannot read (another FFTW version, not wisdom) is kInvalid and changes
/// nothing.
WisdomFile LoadFftWisdom(const std::string& path);

/// The transform sizes a batch uses: the band-pass blocks, and the Welch windows of the
/// default 400 m at the usual sample spacings (0.125 to 1 m).
std::vector<std::size_t> BatchFftSizes();

/// Measures plans for `sizes` (dsp::TuneFft; what `path` holds already is kept) and writes all
/// the wisdom to `path`, whole (beside it, then renamed over it; its folder is made). Call it
/// before LoadFftWisdom. Throws ConfigError for a size FFTW cannot take, StorageError when
/// `path` cannot be written.
std::vector<dsp::TunedFft> TuneFftWisdom(const std::vector<std::size_t>& sizes, const std::string& path);

}  // namespace trackwave::app
