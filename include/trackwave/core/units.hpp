// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Units: SI inside trackwave (m, s, kg, N, rad, Hz; spatial frequency in cycles/m).
/// Millimetres and km/h exist only at the edges (file readers, CLI output, database columns
/// whose names end in _mm or _kmh), converted once through these constants.
/// See docs/units_and_frames.md.

namespace trackwave::units {

inline constexpr double kMetresPerMillimetre = 1e-3;
inline constexpr double kMillimetresPerMetre = 1e3;
inline constexpr double kMetresPerSecondPerKmh = 1.0 / 3.6;
inline constexpr double kKmhPerMetresPerSecond = 3.6;
inline constexpr double kPi = 3.14159265358979323846;
/// Standard gravity, by definition (CGPM 1901): the unit "g" of accelerometer exports.
inline constexpr double kMetresPerSecondSquaredPerG = 9.80665;

inline constexpr double MmToM(double mm) { return mm * kMetresPerMillimetre; }
inline constexpr double MToMm(double m) { return m * kMillimetresPerMetre; }
inline constexpr double KmhToMs(double kmh) { return kmh * kMetresPerSecondPerKmh; }
inline constexpr double MsToKmh(double ms) { return ms * kKmhPerMetresPerSecond; }

/// The one bridge between spatial and temporal frequency: f [Hz] = v [m/s] / lambda [m].
inline constexpr double ExcitationFrequencyHz(double speed_ms, double wavelength_m) {
  return speed_ms / wavelength_m;
}
/// The wavelength excited at frequency f by a vehicle at speed v: lambda = v / f.
inline constexpr double WavelengthForFrequency(double speed_ms, double frequency_hz) {
  return speed_ms / frequency_hz;
}

}  // namespace trackwave::units
