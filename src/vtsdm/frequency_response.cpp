// SPDX-License-Identifier: GPL-3.0-or-later
// Frequency response of the linearised vehicle (sinusoidal level and alignment) and its
// lateral stability margin.
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <fmt/format.h>

#include <cmath>
#include <complex>

#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/vtsdm/contact.hpp"
#include "trackwave/vtsdm/frequency_response.hpp"
#include "trackwave/vtsdm/vehicle_model.hpp"

namespace trackwave::vtsdm {

namespace {
double AccelerationPerAmplitude(const AssembledVehicle& vehicle, double speed_ms, double wavelength_m,
                                const CarbodyPoint& point, bool lateral,
                                std::complex<double> rail_receptance = std::complex<double>(0, 0)) {
  if (!(speed_ms > 0) || !(wavelength_m > 0))
    throw ConfigError(fmt::format("frequency response: speed {} m/s, wavelength {} m: expected both > 0", speed_ms,
                                  wavelength_m));
  const VehicleModel& m = vehicle.model();
  using Complex = std::complex<double>;
  const double hertz = HertzStiffnessAt(m.static_wheel_load_n, m.params.HertzConstant());
  // On a flexible track the Hertz spring is in series with the rail's receptance under the wheel.
  const Complex kh = 1.0 / (1.0 / hertz + rail_receptance);
  const double w = 2 * units::kPi * units::ExcitationFrequencyHz(speed_ms, wavelength_m);
  // Vertical contact linearised at the static load; tangential by the creep forces at speed.
  const CreepModel creep = LinearCreep(m, speed_ms);
  const Eigen::MatrixXd k = m.stiffness + creep.stiffness;
  Eigen::MatrixXcd dyn = (k - w * w * m.mass).cast<Complex>() + Complex(0, w) * (m.damping + creep.damping).cast<Complex>();
  for (const auto& j : m.wheel_contact) dyn.noalias() += kh * (j.row(2).transpose() * j.row(2)).cast<Complex>();
  // A unit sine; wheelset i meets it (x_1 - x_i)/v later than the leading one.
  Eigen::VectorXcd force = Eigen::VectorXcd::Zero(kVehicleDofs);
  for (int i = 0; i < kWheelsets; ++i) {
    const Complex phase = std::exp(Complex(0, -w * (m.wheelset_x_m[0] - m.wheelset_x_m[i]) / speed_ms));
    if (lateral) {
      force += phase * creep.alignment_input[i].cast<Complex>();
    } else {
      for (int side = 0; side < 2; ++side)
        force += kh * phase * m.wheel_contact[2 * i + side].row(2).transpose().cast<Complex>();
    }
  }
  const Eigen::VectorXcd q = dyn.partialPivLu().solve(force);
  const PointJacobian p = m.CarbodyPoint(point.x_m, point.y_m, point.z_m);
  return std::abs(w * w * p.row(lateral ? 1 : 2).cast<Complex>().dot(q));
}
}  // namespace

double VerticalAccelerationPerAmplitude(const AssembledVehicle& vehicle, double speed_ms, double wavelength_m,
                                        const CarbodyPoint& point) {
  return AccelerationPerAmplitude(vehicle, speed_ms, wavelength_m, point, false);
}

double VerticalAccelerationPerAmplitude(const AssembledVehicle& vehicle, double speed_ms, double wavelength_m,
                                        const CarbodyPoint& point, std::complex<double> rail_receptance_m_per_n) {
  return AccelerationPerAmplitude(vehicle, speed_ms, wavelength_m, point, false, rail_receptance_m_per_n);
}

double LateralAccelerationPerAmplitude(const AssembledVehicle& vehicle, double speed_ms, double wavelength_m,
                                       const CarbodyPoint& point) {
  return AccelerationPerAmplitude(vehicle, speed_ms, wavelength_m, point, true);
}

double LateralStabilityMargin(const AssembledVehicle& vehicle, double speed_ms) {
  const VehicleModel& m = vehicle.model();
  const CreepModel creep = LinearCreep(m, speed_ms);
  const double kh = HertzStiffnessAt(m.static_wheel_load_n, m.params.HertzConstant());
  Eigen::MatrixXd k = m.stiffness + creep.stiffness;
  for (const auto& j : m.wheel_contact) k.noalias() += kh * j.row(2).transpose() * j.row(2);
  const Eigen::MatrixXd minv = m.mass.inverse();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * kVehicleDofs, 2 * kVehicleDofs);
  a.topRightCorner(kVehicleDofs, kVehicleDofs).setIdentity();
  a.bottomLeftCorner(kVehicleDofs, kVehicleDofs) = -minv * k;
  a.bottomRightCorner(kVehicleDofs, kVehicleDofs) = -minv * (m.damping + creep.damping);
  Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
  if (es.info() != Eigen::Success) throw NumericalError("stability: the eigenvalue solver failed");
  return es.eigenvalues().real().maxCoeff();
}

}  // namespace trackwave::vtsdm
