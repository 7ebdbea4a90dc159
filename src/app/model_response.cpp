// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/app/model_response.hpp"

#include <cmath>
#include <complex>

#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/vtsdm/frequency_response.hpp"
#include "trackwave/vtsdm/track.hpp"

namespace trackwave::app {

double SpeedKmh(double speed_ms) { return std::round(units::MsToKmh(speed_ms) * 1e6) / 1e6; }

std::vector<FrequencyResponsePoint> ComputeFrequencyResponse(const vtsdm::VehicleParameters& vehicle,
                                                             const FrequencyResponseRequest& request) {
  const bool lateral = request.direction == vtsdm::Direction::kLateral;
  if (request.flexible_track && lateral)
    throw ConfigError("the lateral frequency response is on rigid rails only");
  std::vector<FrequencyResponsePoint> points;
  for (double v : request.speeds_ms)
    for (double l : request.wavelengths_m) points.push_back({v, l, units::ExcitationFrequencyHz(v, l), 0});
  // The track's receptance at every excitation frequency, from one assembled window.
  std::vector<double> frequencies;
  for (const auto& p : points) frequencies.push_back(p.frequency_hz);
  const std::vector<std::complex<double>> receptance =
      request.flexible_track ? vtsdm::RailReceptance(request.track, frequencies)
                             : std::vector<std::complex<double>>(frequencies.size(), std::complex<double>(0, 0));
  const vtsdm::AssembledVehicle assembled(vehicle);  // once for every speed and wavelength
  for (std::size_t n = 0; n < points.size(); ++n) {
    auto& p = points[n];
    p.acc_ms2_per_m = lateral ? vtsdm::LateralAccelerationPerAmplitude(assembled, p.speed_ms, p.wavelength_m, request.point)
                              : vtsdm::VerticalAccelerationPerAmplitude(assembled, p.speed_ms, p.wavelength_m,
                                                                        request.point, receptance[n]);
  }
  return points;
}

}  // namespace trackwave::app
