// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Use case of `trackwave response`: the steady-state carbody acceleration per metre of a
/// sinusoidal irregularity over a grid of speeds and wavelengths (the linearised vehicle; rigid
/// rails, or vertically the track's receptance under each wheel).
#include <vector>

#include "trackwave/vtsdm/carbody.hpp"
#include "trackwave/vtsdm/track.hpp"
#include "trackwave/vtsdm/vehicle.hpp"

namespace trackwave::app {

/// km/h back from m/s, without the round-off of the round trip (350.00000000000006): the speed
/// the outputs print.
double SpeedKmh(double speed_ms);

struct FrequencyResponseRequest {
  std::vector<double> speeds_ms;
  std::vector<double> wavelengths_m;
  vtsdm::Direction direction = vtsdm::Direction::kVertical;
  vtsdm::CarbodyPoint point{"point", 0, 0, 0};
  bool flexible_track = false;  ///< vertical only
  vtsdm::TrackParameters track;  ///< used when flexible_track
};

struct FrequencyResponsePoint {
  double speed_ms = 0, wavelength_m = 0;
  double frequency_hz = 0;        ///< speed / wavelength
  double acc_ms2_per_m = 0;       ///< carbody acceleration amplitude per metre of irregularity amplitude
};

/// Every speed, then every wavelength of it. Throws ConfigError for a flexible lateral request
/// (the lateral response is on rigid rails only).
std::vector<FrequencyResponsePoint> ComputeFrequencyResponse(const vtsdm::VehicleParameters& vehicle,
                                                             const FrequencyResponseRequest& request);

}  // namespace trackwave::app
