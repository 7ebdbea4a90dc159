// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Measurement transfer functions: what a chord (versine) system or an inertial system sees of
/// an irregularity of wavelength lambda. Used to state which wavelengths a run really resolves.
#include <string>

namespace trackwave::dsp {

/// Mid-chord versine of chord L: v(x) = y(x) - [y(x - L/2) + y(x + L/2)] / 2, so
/// H(lambda) = 1 - cos(pi L / lambda). Its gain is 0 at lambda = L/k (even k) and up to 2.
double MidChordGain(double wavelength_m, double chord_m);

/// Asymmetric chord with the measuring point a from the rear end and b from the front:
/// v(x) = y(x) - [b y(x - a) + a y(x + b)] / (a + b); returns |H(lambda)|.
double AsymmetricChordGain(double wavelength_m, double a_m, double b_m);

struct WavelengthRange {
  double min_m;
  double max_m;
  std::string source;  ///< what limits it
  /// No wavelength resolved: the short end is not below the long one (e.g. a 70-150 m system
  /// on a 2.25 m record). The bounds are kept as they are, so the reason stays visible.
  bool Empty() const { return !(min_m < max_m); }
};


/// The longest wavelength a chord of length L passes with a gain of at least 0.5 (half
/// amplitude): lambda such that 1 - cos(pi L / lambda) = 0.5, i.e. lambda = 3 L.
double MidChordLongestResolved(double chord_m);

/// What a record can resolve: the inertial system's declared range (if any), cut at the short
/// end by twice the spacing (Nyquist) and at the long end by the longest segment (one full wave).
/// `spacing_m` is the spacing the source was recorded at: a record resampled to a finer grid
/// does not resolve shorter waves than its source did. `source` names what limits each end
/// ("measurement system", "sampling", "record length"; both joined by " and " when they differ).
/// The range may be empty (WavelengthRange::Empty).
WavelengthRange ResolvableRange(double spacing_m, double longest_segment_m, double system_min_m,
                                double system_max_m);

}  // namespace trackwave::dsp
