// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/dsp/chord.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include "trackwave/core/units.hpp"

namespace trackwave::dsp {

double MidChordGain(double wavelength_m, double chord_m) {
  return 1.0 - std::cos(units::kPi * chord_m / wavelength_m);
}

double AsymmetricChordGain(double wavelength_m, double a_m, double b_m) {
  const double w = 2.0 * units::kPi / wavelength_m;
  const double l = a_m + b_m;
  const std::complex<double> i(0.0, 1.0);
  const std::complex<double> h = 1.0 - (b_m * std::exp(-i * w * a_m) + a_m * std::exp(i * w * b_m)) / l;
  return std::abs(h);
}

double MidChordLongestResolved(double chord_m) {
  return units::kPi * chord_m / std::acos(0.5);  // = 3 L
}

WavelengthRange ResolvableRange(double spacing_m, double longest_segment_m, double system_min_m,
                                double system_max_m) {
  WavelengthRange r{2.0 * spacing_m, longest_segment_m, ""};
  std::string low = "sampling", high = "record length";
  if (system_min_m > 0 && system_min_m > r.min_m) {
    r.min_m = system_min_m;
    low = "measurement system";
  }
  if (system_max_m > 0 && system_max_m < r.max_m) {
    r.max_m = system_max_m;
    high = "measurement system";
  }
  r.source = low == high ? low : low + " and " + high;
  return r;
}

}  // namespace trackwave::dsp
