// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The one Newmark/Newton loop of the time-domain engines (private to vtsdm). Both the rigid and
// the flexible track drive the vehicle through it; they differ only in the rails they hand it.
//
// Unknowns of a step: the vehicle's 31 DOFs q and the rails' displacements under the 8 wheels,
// z = (w_0..w_7 vertical, y_r0..y_r7 lateral). A linear track answers the wheel-rail forces
// with z = predicted - compliance * force (its unloaded Newmark prediction plus its dynamic
// compliance at the wheels); rigid rails are predicted = 0, compliance = 0, so z stays 0.
// Vertically the force is the Hertz load P (loss of contact at P = 0); laterally it is the
// reaction of the creep force, L = f22 ((y_w' - y_r')/v - psi), and the rail's lateral
// displacement also enters the rolling-radius difference.
//
// Newton's method on (q, z) with the actual contact tangents. With inertia it is solved in the
// contact space: the vehicle block without the contacts (K + a0 M + a1 C) is constant over the
// run and inverted once, and an iteration factorises only a 16 x 16 system in the force
// increments (vehicle_stepper.cpp); static equilibrium (no inertia) uses the full Jacobian,
// since the wheelsets then rest on the contacts alone. Converged when
// |force residual| <= tolerance * S and |rail residual| <= tolerance * d0 S / P0, S the step's
// largest generalised force (non-inertial or inertial, at least the static wheel load P0) and d0
// the Hertz deflection at P0 (NewmarkOptions::tolerance: one tolerance for every run). The
// vehicle unknown is the step's increment d = q_{n+1} - q_n (see q_, d_ below). All storage is
// fixed-size or allocated at construction: a step allocates nothing.
#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <array>

#include "rigid_system.hpp"
#include "trackwave/vtsdm/newmark.hpp"
#include "trackwave/vtsdm/vehicle_model.hpp"

namespace trackwave::vtsdm::detail {

inline constexpr int kRailUnknowns = 2 * kWheels;
using VehicleVector = Eigen::Matrix<double, kVehicleDofs, 1>;
using VehicleMatrix = Eigen::Matrix<double, kVehicleDofs, kVehicleDofs>;
using RailVector = Eigen::Matrix<double, kRailUnknowns, 1>;
using RailMatrix = Eigen::Matrix<double, kRailUnknowns, kRailUnknowns>;
using WheelVector = Eigen::Matrix<double, kWheels, 1>;
using WheelLoads = std::array<double, kWheels>;

// The rails under the wheels during one step, as the Newton iteration sees them.
struct RailResponse {
  bool rigid = true;  // predicted and compliance zero: skips the Schur complement
  RailVector predicted = RailVector::Zero();       // z when the wheels exert no force
  RailMatrix compliance = RailMatrix::Zero();      // dz / d(force): vertical block (P down), lateral block (-L)
  WheelVector lateral_velocity_offset = WheelVector::Zero();  // lateral rail velocity at a wheel when y_r = 0
};

class VehicleStepper {
 public:
  // kCreep: Kalker's linear creep forces at the speed (the runs). kRestrained: each contact point
  // held to the rails laterally and longitudinally (standstill: static equilibrium, drift check).
  enum class Contact { kCreep, kRestrained };

  VehicleStepper(const VehicleModel& m, const CreepModel& creep, double speed_ms, const NewmarkOptions& o,
                 Contact contact);

  void SetState(const VehicleVector& q, const VehicleVector& v, const VehicleVector& a);
  /// The acceleration that satisfies the equations of motion with the current q, v on rigid rails
  /// of the given heights (M is diagonal).
  void SetEquilibriumAcceleration(const WheelVector& rail_height, const VehicleVector& external);
  /// Static equilibrium on level rails (contacts restrained, no inertia) from the current q, with
  /// the track's static compliance; z and the wheel loads follow. False if not converged.
  bool SolveStatic(const RailMatrix& static_compliance, int max_iterations);
  /// One Newmark step to t_{n+1}: rail irregularity under each wheel and the external generalised
  /// force (alignment through the creep forces) at t_{n+1}. False if Newton did not converge
  /// (the state then holds the last iterate).
  bool Step(const WheelVector& rail_height, const VehicleVector& external, const RailResponse& rails);

  const VehicleVector& q() const { return q_; }
  const VehicleVector& v() const { return v_; }
  const VehicleVector& a() const { return a_; }
  const WheelLoads& wheel_loads() const { return p_; }  ///< Hertz normal loads P [N]
  /// Forces on the rails at the wheels, as the track windows take them: vertical P (down) and
  /// lateral -L (in -y).
  const WheelLoads& lateral_rail_forces() const { return lateral_push_; }
  /// Rail displacement under wheel j: vertical (z up) and lateral.
  double rail_vertical(int wheel) const { return z_(wheel); }
  double rail_lateral(int wheel) const { return z_(kWheels + wheel); }
  /// Named degrees of freedom: displacement, velocity, acceleration of one body's DOF.
  double displacement(int body, DofKind kind) const { return q_(DofIndex(body, kind)); }
  double velocity(int body, DofKind kind) const { return v_(DofIndex(body, kind)); }
  double acceleration(int body, DofKind kind) const { return a_(DofIndex(body, kind)); }
  int last_iterations() const { return iterations_; }
  const VehicleModel& model() const { return m_; }

 private:
  // The Jacobian's constant parts, and (with inertia) those of the contact-space iteration.
  struct Context {
    VehicleMatrix stiffness, a0m_a1c;  // K (+ creep or restraint), a0 M + a1 C (zero when static)
    Eigen::Matrix<double, kVehicleDofs, kRailUnknowns> b;  // d(R_v)/dz (vertical columns set per iteration)
    Eigen::Matrix<double, kRailUnknowns, kVehicleDofs> fq;  // d(force)/dq (vertical rows set per iteration)
    RailVector fz;                                         // d(force)/dz (diagonal)
    // K as a sparse matrix for the product of every iteration (about 150 nonzeros of 961).
    Eigen::SparseMatrix<double, Eigen::RowMajor> stiffness_sparse;
    bool inertia, lateral;
    // The contact-space iteration (vehicle_stepper.cpp): A = K + a0 M + a1 C without the contact
    // stiffness (invertible with inertia), H = A^-1 Jz^T, W = A^-1 B_l (B_l = d(R_v)/d(y_r)) and
    // the 8 x 8 blocks G1 = Jz H, G2 = Jz W, G3 = Fl H, G4 = diag(fz_l) - Fl W (Fl: the lateral
    // forces' rows of d(force)/dq).
    VehicleMatrix a_inverse;
    Eigen::Matrix<double, kVehicleDofs, kWheels> h, w;
    Eigen::Matrix<double, kWheels, kWheels> g1, g2, g3, g4;
  };
  Context MakeContext(const VehicleMatrix& stiffness, const VehicleMatrix& a0m_a1c, bool inertia, bool lateral) const;
  // The residuals (forces, rails) at the current (q, z); sets the loads and v1, a1.
  void Residual(const Context& c, const WheelVector& rail_height, const VehicleVector& external,
                const RailResponse& rails);
  // The contact-space iteration: its per-step blocks T_v, T_l (from the compliance), its matrix
  // (from the current contact tangents) and one update of (q, z).
  void PrepareContactIteration(const Context& c, const RailResponse& rails);
  void FactoriseContactIteration();
  void ContactIteration(const Context& c, const RailResponse& rails);
  // Newton on (q, z) from the current iterate; returns converged.
  bool Solve(const Context& c, const WheelVector& rail_height, const VehicleVector& external, const RailResponse& rails,
             int max_iterations);

  const VehicleModel& m_;
  NewmarkCoefficients k_;
  NewmarkOptions o_;
  double speed_, f22_, g_, p0_, d0_, kt0_, dv_dq_, scale_ = 0;
  VehicleVector mass_diagonal_, gravity_;
  VehicleMatrix damping_;  // suspension + creep
  Eigen::SparseMatrix<double, Eigen::RowMajor> damping_sparse_;
  std::array<SparseRow, kWheels> jz_rows_;
  Eigen::Matrix<double, kWheels, kVehicleDofs> jz_;
  Eigen::Matrix<double, kWheels, kVehicleDofs> contact_y_;          // y-rows of the contact points
  Eigen::Matrix<double, kVehicleDofs, kWheels> rail_lateral_coupling_;  // d(R_v)/d(y_r)
  std::array<int, kWheels> ws_y_, ws_psi_;
  Context static_, dynamic_;

  // State and workspace.
  // The iterate is q = q_n + d with the step's increment d as the unknown: the inertial force
  // a0 M (q - q_n) formed from two absolute displacements would carry their round-off times
  // a0 M (about 3e-5 N at dt = 0.25 ms, near the tolerance of 1e-9 P0), so that Newton
  // stalled above the tolerance on small time steps.
  VehicleVector q_, d_, v_, a_, q_n_, v_n_, a_n_, v1_, a1_, rv_, y_, rail_offset_force_;
  RailVector z_, force_, rz_, dz_, t_, f_;
  // The predictor's history: the last step's start acceleration and forces (valid if history_).
  VehicleVector a_prev_, a_pred_;
  RailVector force_n_, force_prev_, force_pred_;
  bool history_ = false;
  WheelLoads p_{}, kt_{}, lateral_push_{};
  WheelVector lateral_load_;
  // The contact-space iteration's per-step blocks (vehicle_stepper.cpp) and factorisations.
  Eigen::Matrix<double, kWheels, kWheels> x_, tvl_, dinv_tlv_, vertical_matrix_;
  Eigen::PartialPivLU<Eigen::Matrix<double, kWheels, kWheels>> lateral_lu_, vertical_lu_;
  bool coupled_ = false;  // lateral rows in the iteration (creep forces on flexible rails)
  using Full = Eigen::Matrix<double, kVehicleDofs + kRailUnknowns, kVehicleDofs + kRailUnknowns>;
  Full jac_;
  Eigen::PartialPivLU<Full> full_lu_;
  Eigen::Matrix<double, kVehicleDofs + kRailUnknowns, 1> r_, dx_;
  int iterations_ = 0;
};

}  // namespace trackwave::vtsdm::detail
