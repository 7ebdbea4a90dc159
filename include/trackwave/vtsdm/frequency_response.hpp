// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The linearised vehicle's steady-state response to a sinusoidal track irregularity, and its
/// lateral stability. Contact: Hertz normal force linearised at the static load; tangential
/// forces by Kalker's linear theory with an equivalent conicity (vehicle_model.hpp,
/// LinearCreep). Rigid rails, or a flexible track given by its rail receptance.
#include <complex>

#include "trackwave/vtsdm/assembled_vehicle.hpp"
#include "trackwave/vtsdm/carbody.hpp"

namespace trackwave::vtsdm {

/// Steady-state carbody acceleration amplitude [m/s^2] per metre of irregularity amplitude,
/// for a sinusoidal longitudinal level of wavelength lambda on both rails at speed v, each
/// wheelset seeing it with its own delay. Linearised model.
double VerticalAccelerationPerAmplitude(const AssembledVehicle& vehicle, double speed_ms, double wavelength_m,
                                        const CarbodyPoint& point = {});
/// The same on a flexible track given by its vertical rail receptance at the excitation
/// frequency (RailReceptance): each wheel's Hertz spring in series with the track's point
/// receptance under it (the cross-receptances between wheels, 2.5 m or more apart, neglected).
double VerticalAccelerationPerAmplitude(const AssembledVehicle& vehicle, double speed_ms, double wavelength_m,
                                        const CarbodyPoint& point, std::complex<double> rail_receptance_m_per_n);

/// The same for a sinusoidal alignment (both rails shifted laterally) and the carbody's
/// lateral acceleration; creep forces at speed v (Kalker, equivalent conicity).
double LateralAccelerationPerAmplitude(const AssembledVehicle& vehicle, double speed_ms, double wavelength_m,
                                       const CarbodyPoint& point = {});

/// Largest real part [1/s] of the linearised vehicle's eigenvalues at speed v with creep forces:
/// negative = stable; positive = hunting (the vehicle is above its critical speed).
double LateralStabilityMargin(const AssembledVehicle& vehicle, double speed_ms);

}  // namespace trackwave::vtsdm
