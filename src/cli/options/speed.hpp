// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Speed options (--line-speed-kmh, --speed ...): one range, checked in one place.

namespace trackwave::cli {

/// The speeds a speed option accepts [km/h]: kMinSpeedKmh < v < kMaxSpeedKmh.
inline constexpr double kMinSpeedKmh = 0, kMaxSpeedKmh = 1000;

/// `v_kmh` when in the range, else UsageError "OPTION V: expected 0 < VARIABLE < 1000UNIT"
/// (variable "v" and unit "" for --line-speed-kmh; "speed" and " km/h" for --speed).
double CheckSpeedKmh(double v_kmh, const char* option, const char* variable = "v", const char* unit = "");

}  // namespace trackwave::cli
