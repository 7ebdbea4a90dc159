// SPDX-License-Identifier: GPL-3.0-or-later
// Excitations: a sine turned into the rails and alignment a run drives (a measured record goes
// through response::PrepareInput and SimulateTrackInput, track_input.cpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engines.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"

namespace trackwave::vtsdm {

using detail::Run;
using detail::RunSpec;

SimulationResult SimulateSine(const AssembledVehicle& vehicle, const SineExcitation& sine, const SimulationOptions& o) {
  if (!(sine.wavelength_m > 0) || !(sine.amplitude_m >= 0) || sine.waves < 3)
    throw ConfigError(fmt::format("sine: wavelength {} m, amplitude {} m, {} waves: expected wavelength > 0, "
                                  "amplitude >= 0 and at least 3 waves", sine.wavelength_m, sine.amplitude_m, sine.waves));
  const double x0 = sine.start_m, x1 = sine.start_m + sine.waves * sine.wavelength_m;
  // The sine starts at zero with slope 2 pi A / lambda: entered straight from level track, the
  // rail would have a kink there, a step in every wheel's vertical (or lateral) velocity that
  // rings the wheelsets on their contact springs (on rigid rails an unloading of 0.18 for
  // 110:2 at 350 km/h against 0.04 on the sine itself). So the last L = min(lambda / 4, lead-in)
  // of level track before the sine blend into it with the quintic that matches the sine's value
  // (0), slope and curvature (0) at x0 and is flat (C2) where it leaves the level track: the
  // profile is C2 everywhere and the N waves are unchanged. The blend dips by 0.198 s0 L
  // (s0 = 2 pi A / lambda) below zero: 0.06 A for 110 m with the 5 m lead-in.
  const double blend = std::min(sine.wavelength_m / 4, o.lead_in_m);
  const double slope = 2 * units::kPi * sine.amplitude_m / sine.wavelength_m;
  auto shape = [=](double x) {
    if (x >= x0 && x <= x1) return sine.amplitude_m * std::sin(2 * units::kPi * (x - x0) / sine.wavelength_m);
    if (x < x0 && x > x0 - blend) {
      const double xi = (x - (x0 - blend)) / blend;  // 0 on level track, 1 at the sine's start
      return slope * blend * xi * xi * xi * (-4 + xi * (7 - 3 * xi));
    }
    return 0.0;
  };
  RunSpec spec;
  spec.lateral = sine.direction == Direction::kLateral;
  if (spec.lateral) {
    spec.rail = [](double, double& l, double& r) { l = r = 0; };
    spec.align = shape;
  } else {
    spec.rail = [=](double x, double& l, double& r) { l = r = shape(x); };
  }
  spec.lead_start_m = x0 - o.lead_in_m;
  spec.lead_end_m = x1;  // the leading wheelset leaves the sine: the end of the a_max window
  spec.window_start_m = x1 - 3 * sine.wavelength_m;
  spec.window_end_m = x1;
  return Run(vehicle.model(), spec, o);
}

}  // namespace trackwave::vtsdm
