// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Where on the carbody an acceleration is taken, and in which direction the track excites it:
/// shared by the frequency response (frequency_response.hpp), the time-domain runs
/// (simulation.hpp) and the threshold tables (thresholds.hpp).
#include <string>

namespace trackwave::vtsdm {

/// Longitudinal level (vertical) or alignment (lateral).
enum class Direction { kVertical, kLateral };

/// Where carbody acceleration is taken: x forward from the centre of gravity, z up from it.
struct CarbodyPoint {
  std::string name = "centre";
  double x_m = 0;
  double y_m = 0;
  double z_m = 0;
};

}  // namespace trackwave::vtsdm
