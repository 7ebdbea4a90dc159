// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The 31-degree-of-freedom vehicle: linear mass, damping and stiffness matrices assembled from
/// spring-damper elements at their real positions, plus the kinematics of the wheel-rail
/// contact points. Eigen types: include only where the matrices are used.
///
/// Degrees of freedom (SI, small rotations, track frame: x forward, y left, z up):
///   carbody   0-4   y, z, roll phi, pitch theta, yaw psi
///   bogie 1   5-9   (front)   bogie 2  10-14 (rear), same order
///   wheelset 1-4    15-18, 19-22, 23-26, 27-30: y, z, roll phi, yaw psi (no pitch)
/// Wheelset 1 leads. Body positions: bogie i at x = +-d_b/2, wheelsets at bogie +-d_w/2.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "trackwave/vtsdm/vehicle.hpp"

namespace trackwave::vtsdm {

inline constexpr int kVehicleDofs = 31;
inline constexpr int kWheelsets = 4;
inline constexpr int kWheels = 8;  ///< wheel j = 2 * wheelset + (0 left, 1 right)
/// The gravitational acceleration the vehicle's weight is taken with [m/s^2]: 9.81, the usual
/// value in vehicle-track dynamics (Zhai) and the paper's. Not standard gravity, which is the
/// unit g of accelerometer exports (units::kMetresPerSecondSquaredPerG).
inline constexpr double kGravity = 9.81;

enum class DofKind { kLateral, kVertical, kRoll, kPitch, kYaw };

struct DofInfo {
  int body;  ///< 0 carbody, 1-2 bogies, 3-6 wheelsets
  DofKind kind;
  std::string label;  ///< e.g. "bogie 1 pitch"
};

/// 3 x 31 map from the degrees of freedom to the (x, y, z) displacement of a point.
using PointJacobian = Eigen::Matrix<double, 3, kVehicleDofs>;

struct VehicleModel {
  VehicleParameters params;
  Eigen::MatrixXd mass;       ///< 31 x 31, diagonal
  Eigen::MatrixXd damping;    ///< suspension only
  Eigen::MatrixXd stiffness;  ///< suspension only
  std::array<DofInfo, kVehicleDofs> dofs;
  std::array<double, kWheelsets> wheelset_x_m;      ///< longitudinal positions, leading first
  std::array<PointJacobian, kWheels> wheel_contact;  ///< contact point of each wheel
  Eigen::VectorXd gravity;    ///< generalised weight forces [N, N m]
  double static_wheel_load_n; ///< P0, the same on every wheel for a symmetric vehicle

  /// Kinematics of a point on the carbody at (x, y, z) from its centre of gravity.
  PointJacobian CarbodyPoint(double x_m, double y_m, double z_m) const;
};

/// Kalker's linear creep forces of the wheelsets at speed v, as matrices: the creep forces are
/// -damping q' - stiffness q + sum_i alignment_input[i] y_track(x_i), where y_track is the
/// alignment (lateral rail position, mean of the two rails) at wheelset i. Per wheel, with
/// u = y_w - y_track, lateral F_y = -f22 (y_w'/v - psi) and longitudinal
/// F_x = +- f11 (b psi'/v + lambda u / r0), + on the left wheel (Wickens' linear wheelset, conicity
/// lambda; spin and gravitational stiffness neglected), applied at the contact points. The
/// stiffness is not symmetric.
struct CreepModel {
  Eigen::MatrixXd damping;
  Eigen::MatrixXd stiffness;
  std::array<Eigen::VectorXd, kWheelsets> alignment_input;
  double f11_n, f22_n;
};
CreepModel LinearCreep(const VehicleModel& model, double speed_ms);

/// Assembles the model. Throws ConfigError if the parameters do not validate.
VehicleModel AssembleVehicle(const VehicleParameters& params);

/// Index of a body's first degree of freedom, and whether a body kind has pitch.
int BodyOffset(int body);
/// Bodies: 0 carbody, 1-2 bogies (front first), 3-6 wheelsets (leading first).
inline constexpr int kCarbody = 0;
inline constexpr int Bogie(int i) { return 1 + i; }
inline constexpr int Wheelset(int i) { return 3 + i; }
/// Index of a body's degree of freedom in the 31-vector, or -1 (wheelsets have no pitch).
int DofIndex(int body, DofKind kind);

}  // namespace trackwave::vtsdm
