// SPDX-License-Identifier: GPL-3.0-or-later
#include "vehicle_stepper.hpp"

#include <algorithm>
#include <cmath>

#include "trackwave/vtsdm/contact.hpp"

namespace trackwave::vtsdm::detail {

VehicleStepper::VehicleStepper(const VehicleModel& m, const CreepModel& creep, double speed_ms, const NewmarkOptions& o,
                               Contact contact)
    : m_(m), k_(o), o_(o), speed_(speed_ms) {
  const bool with_creep = contact == Contact::kCreep;
  g_ = m.params.HertzConstant();
  p0_ = m.static_wheel_load_n;
  d0_ = HertzDeflection(p0_, g_);
  kt0_ = HertzStiffnessAt(p0_, g_);
  dv_dq_ = k_.dt * k_.gamma * k_.a0;  // d(velocity at n+1) / d(displacement at n+1)
  f22_ = with_creep ? creep.f22_n : 0.0;
  const double f11 = with_creep ? creep.f11_n : 0.0;
  const double lambda = m.params.equivalent_conicity, r0 = m.params.wheel_radius_m;
  mass_diagonal_ = m.mass.diagonal();
  gravity_ = m.gravity;
  damping_ = with_creep ? Eigen::MatrixXd(m.damping + creep.damping) : m.damping;
  damping_sparse_ = damping_.sparseView();
  for (int j = 0; j < kWheels; ++j) {
    jz_.row(j) = m.wheel_contact[j].row(2);
    contact_y_.row(j) = m.wheel_contact[j].row(1);
    jz_rows_[j] = ZRow(m.wheel_contact[j]);
    ws_y_[j] = DofIndex(Wheelset(j / 2), DofKind::kLateral);
    ws_psi_[j] = DofIndex(Wheelset(j / 2), DofKind::kYaw);
    // d(R_v)/d(y_r_j): the rail's lateral displacement in the rolling-radius difference and its
    // velocity in the lateral creepage, through the contact point's x- and y-rows.
    const double sign = j % 2 == 0 ? 1.0 : -1.0;
    rail_lateral_coupling_.col(j) = -(m.wheel_contact[j].row(0).transpose() * (-sign * f11 * lambda / r0) +
                                      m.wheel_contact[j].row(1).transpose() * (f22_ / speed_ * dv_dq_));
  }
  const VehicleMatrix restrained = m.stiffness + RestraintStiffness(m);
  static_ = MakeContext(restrained, VehicleMatrix::Zero(), false, false);
  const VehicleMatrix stiffness = with_creep ? VehicleMatrix(m.stiffness + creep.stiffness) : restrained;
  dynamic_ = MakeContext(stiffness, k_.a0 * VehicleMatrix(m.mass) + k_.a1 * damping_, true, with_creep);
  q_.setZero();
  d_.setZero();
  v_.setZero();
  a_.setZero();
  z_.setZero();
  force_.setZero();
  rail_offset_force_.setZero();
  lateral_load_.setZero();
}

VehicleStepper::Context VehicleStepper::MakeContext(const VehicleMatrix& stiffness, const VehicleMatrix& a0m_a1c,
                                                    bool inertia, bool lateral) const {
  Context c;
  c.stiffness = stiffness;
  c.a0m_a1c = a0m_a1c;
  c.inertia = inertia;
  c.lateral = lateral;
  c.b.setZero();
  c.fq.setZero();
  c.fz.setZero();
  c.b.leftCols(kWheels) = -kt0_ * jz_.transpose();
  c.fq.topRows(kWheels) = -kt0_ * jz_;
  c.fz.head(kWheels).setConstant(kt0_);
  if (lateral) {
    c.b.rightCols(kWheels) = rail_lateral_coupling_;
    for (int j = 0; j < kWheels; ++j) {
      // force = -L, L = f22 ((y_w' - y_r')/v - psi)
      c.fq(kWheels + j, ws_y_[j]) = -f22_ * dv_dq_ / speed_;
      c.fq(kWheels + j, ws_psi_[j]) = f22_;
      c.fz(kWheels + j) = f22_ * dv_dq_ / speed_;
    }
  }
  c.stiffness_sparse = c.stiffness.sparseView();
  if (inertia) {
    // LU: the creep stiffness is not symmetric.
    c.a_inverse = VehicleMatrix(stiffness + a0m_a1c).partialPivLu().inverse();
    c.h = c.a_inverse * jz_.transpose();
    c.w = c.a_inverse * c.b.rightCols<kWheels>();
    const auto fl = c.fq.bottomRows<kWheels>();
    c.g1 = jz_ * c.h;
    c.g2 = jz_ * c.w;
    c.g3 = fl * c.h;
    c.g4 = c.fz.tail<kWheels>().asDiagonal();
    c.g4 -= fl * c.w;
  }
  return c;
}

void VehicleStepper::SetState(const VehicleVector& q, const VehicleVector& v, const VehicleVector& a) {
  q_ = q;
  v_ = v;
  a_ = a;
  history_ = false;
}

void VehicleStepper::SetEquilibriumAcceleration(const WheelVector& rail_height, const VehicleVector& external) {
  // M a = -(C v + f(q)), f the stiffness, weight, contact and external forces.
  const RailResponse rigid;
  q_n_ = q_;
  v_n_ = v_;
  a_n_.setZero();
  Context c = dynamic_;
  c.inertia = false;
  Residual(c, rail_height, external, rigid);
  a_ = -(damping_ * v_ + rv_).cwiseQuotient(mass_diagonal_);
  history_ = false;
}

void VehicleStepper::Residual(const Context& c, const WheelVector& rail_height, const VehicleVector& external,
                              const RailResponse& rails) {
  rv_.noalias() = c.stiffness_sparse * q_;
  rv_ -= gravity_ + external;
  if (c.inertia) {
    // Newmark kinematics at n+1 for this q (M is diagonal).
    a1_ = k_.a0 * d_ - k_.a2 * v_n_ - k_.a3 * a_n_;
    v1_ = v_n_ + k_.dt * ((1 - k_.gamma) * a_n_ + k_.gamma * a1_);
  } else {
    a1_.setZero();
    v1_.setZero();
  }
  for (int j = 0; j < kWheels; ++j) {
    const double delta = rail_height(j) + z_(j) - jz_rows_[j].Dot(q_);
    // Hertz: P = (delta / G)^1.5, dP/d(delta) = 1.5 (delta / G)^0.5 / G; no tension.
    const double s = delta > 0 ? std::sqrt(delta / g_) : 0.0;
    p_[j] = delta > 0 ? delta / g_ * s : 0.0;
    kt_[j] = 1.5 * s / g_;
    for (auto [col, val] : jz_rows_[j].entries) rv_(col) -= val * p_[j];
    force_(j) = p_[j];
    if (c.lateral) {
      const double yr = z_(kWheels + j), yr_dot = dv_dq_ * yr + rails.lateral_velocity_offset(j);
      lateral_load_(j) = f22_ * ((v1_(ws_y_[j]) - yr_dot) / speed_ - q_(ws_psi_[j]));
      force_(kWheels + j) = -lateral_load_(j);
    } else {
      lateral_load_(j) = 0;
      force_(kWheels + j) = 0;
    }
  }
  if (c.lateral && !rails.rigid) {
    // The rails' lateral displacement and velocity in the creep forces (rail_offset_force_ is the
    // velocity offset's part, constant over the step).
    rv_.noalias() += rail_lateral_coupling_ * z_.tail<kWheels>();
    rv_ -= rail_offset_force_;
  }
  // The step's force scale: the largest non-inertial and inertial generalised force, at least
  // P0 (the residual of a stiff system cannot fall below the round-off of its largest forces).
  scale_ = std::max(p0_, rv_.cwiseAbs().maxCoeff());
  if (c.inertia) {
    y_ = mass_diagonal_.cwiseProduct(a1_);
    scale_ = std::max(scale_, y_.cwiseAbs().maxCoeff());
    rv_ += y_;
    rv_.noalias() += damping_sparse_ * v1_;
  }
  if (rails.rigid) {
    rz_ = z_;
  } else {
    rz_ = z_ - rails.predicted;
    rz_.noalias() += rails.compliance * force_;
  }
}

// The contact-space iteration. The Newton equations J dx = r of a step, with the force
// increments f = (f_v, f_l) (vertical Hertz, lateral creep reaction) as unknowns:
//   A dq - Jz^T f_v + B_l dz_l = r_v,   dz + C f = r_z,
//   f_v = Kt (dz_v - Jz dq),            f_l = Fl dq + fz_l dz_l,
// A = K + a0 M + a1 C (constant), Kt = diag(contact tangents), C the rails' compliance at the
// wheels. Eliminating dq = g + H f_v - W dz_l (g = A^-1 r_v) and dz leaves 16 equations in f:
//   (I + [Kt T_v; T_l]) f = [Kt (r_zv - Jz g + G2 r_zl); Fl g + G4 r_zl],
//   T_v = C_v + [G1 0] + G2 C_l,  T_l = G4 C_l - [G3 0]
// (C_v, C_l the compliance's vertical and lateral rows). Of the 16 x 16 matrix only the
// vertical rows change with the tangents: with T_v = [T_vv T_vl], T_l = [T_lv T_ll] and
// D = I + T_ll, f_l = D^-1 (rhs_l - T_lv f_v) and
//   (I + Kt X) f_v = rhs_v - Kt T_vl D^-1 rhs_l,   X = T_vv - T_vl D^-1 T_lv.
// D and X change with the compliance (once per step), I + Kt X with the tangents: an 8 x 8
// factorisation per iteration (exact Newton, about 3 iterations per step; a modified iteration
// that kept the matrix over a step was slower, its linear convergence costing more iterations
// than the factorisations it saved). On rigid rails r_z = 0, dz = 0 and f_l does not enter dq:
// X = G1 and the lateral rows are skipped.
void VehicleStepper::PrepareContactIteration(const Context& c, const RailResponse& rails) {
  coupled_ = c.lateral && !rails.rigid;
  x_ = c.g1;
  if (rails.rigid) return;
  using Block = Eigen::Matrix<double, kWheels, kWheels>;
  const auto cv = rails.compliance.topRows<kWheels>();
  x_ += cv.leftCols<kWheels>();
  tvl_ = cv.rightCols<kWheels>();
  if (!coupled_) return;
  const auto cl = rails.compliance.bottomRows<kWheels>();
  x_.noalias() += c.g2 * cl.leftCols<kWheels>();
  tvl_.noalias() += c.g2 * cl.rightCols<kWheels>();
  Block tlv = -c.g3, d = Block::Identity();
  tlv.noalias() += c.g4 * cl.leftCols<kWheels>();
  d.noalias() += c.g4 * cl.rightCols<kWheels>();
  lateral_lu_.compute(d);
  dinv_tlv_ = lateral_lu_.solve(tlv);
  x_.noalias() -= tvl_ * dinv_tlv_;
}

void VehicleStepper::FactoriseContactIteration() {
  vertical_matrix_.setIdentity();
  for (int j = 0; j < kWheels; ++j) vertical_matrix_.row(j) += kt_[j] * x_.row(j);
  vertical_lu_.compute(vertical_matrix_);
}

void VehicleStepper::ContactIteration(const Context& c, const RailResponse& rails) {
  y_.noalias() = c.a_inverse * rv_;  // g
  WheelVector rhs_v;
  for (int j = 0; j < kWheels; ++j) rhs_v(j) = rz_(j) - jz_rows_[j].Dot(y_);
  if (coupled_) {
    WheelVector rhs_l = c.g4 * rz_.tail<kWheels>();
    for (int j = 0; j < kWheels; ++j)
      rhs_l(j) += c.fq(kWheels + j, ws_y_[j]) * y_(ws_y_[j]) + c.fq(kWheels + j, ws_psi_[j]) * y_(ws_psi_[j]);
    rhs_v.noalias() += c.g2 * rz_.tail<kWheels>();
    const WheelVector w = lateral_lu_.solve(rhs_l);
    rhs_v.noalias() -= tvl_ * w;
    for (int j = 0; j < kWheels; ++j) rhs_v(j) *= kt_[j];
    f_.head<kWheels>() = vertical_lu_.solve(rhs_v);
    f_.tail<kWheels>() = w;
    f_.tail<kWheels>().noalias() -= dinv_tlv_ * f_.head<kWheels>();
  } else {
    for (int j = 0; j < kWheels; ++j) rhs_v(j) *= kt_[j];
    f_.head<kWheels>() = vertical_lu_.solve(rhs_v);
    f_.tail<kWheels>().setZero();
  }
  y_.noalias() += c.h * f_.head<kWheels>();
  if (!rails.rigid) {
    dz_ = rz_;
    dz_.noalias() -= rails.compliance * f_;
    if (c.lateral) y_.noalias() -= c.w * dz_.tail<kWheels>();
    z_ -= dz_;
  }
  d_ -= y_;
  q_ = q_n_ + d_;
}

bool VehicleStepper::Solve(const Context& c, const WheelVector& rail_height, const VehicleVector& external,
                           const RailResponse& rails, int max_iterations) {
  // Newton's method: with inertia in the contact space (16 equations), without (static
  // equilibrium: A is singular without the contact stiffness) on the full Jacobian.
  for (iterations_ = 1; iterations_ <= max_iterations; ++iterations_) {
    Residual(c, rail_height, external, rails);
    if (iterations_ > 1 && rv_.cwiseAbs().maxCoeff() <= o_.tolerance * scale_ &&
        rz_.cwiseAbs().maxCoeff() <= o_.tolerance * d0_ * (scale_ / p0_))
      return true;
    if (c.inertia) {
      if (iterations_ == 1) PrepareContactIteration(c, rails);
      FactoriseContactIteration();
      ContactIteration(c, rails);
      continue;
    }
    {
      // Full Newton with the actual contact tangents, refreshed every iteration.
      jac_.setZero();
      auto kq = jac_.topLeftCorner<kVehicleDofs, kVehicleDofs>();
      kq = c.stiffness + c.a0m_a1c;
      for (int j = 0; j < kWheels; ++j) kq.noalias() += kt_[j] * jz_.row(j).transpose() * jz_.row(j);
      auto b = jac_.topRightCorner<kVehicleDofs, kRailUnknowns>();
      b = c.b;
      Eigen::Matrix<double, kRailUnknowns, kVehicleDofs> fq = c.fq;
      RailVector fz = c.fz;
      for (int j = 0; j < kWheels; ++j) {
        fq.row(j) = -kt_[j] * jz_.row(j);
        b.col(j) = -kt_[j] * jz_.row(j).transpose();
        fz(j) = kt_[j];
      }
      jac_.bottomLeftCorner<kRailUnknowns, kVehicleDofs>().noalias() = rails.compliance * fq;
      jac_.bottomRightCorner<kRailUnknowns, kRailUnknowns>() = RailMatrix::Identity() + rails.compliance * fz.asDiagonal();
      full_lu_.compute(jac_);
    }
    r_ << rv_, rz_;
    dx_ = full_lu_.solve(r_);
    d_ -= dx_.head<kVehicleDofs>();
    q_ = q_n_ + d_;
    z_ -= dx_.tail<kRailUnknowns>();
  }
  iterations_ = max_iterations;
  return false;
}

bool VehicleStepper::SolveStatic(const RailMatrix& static_compliance, int max_iterations) {
  RailResponse rails;
  rails.rigid = false;
  rails.compliance = static_compliance;
  history_ = false;
  q_n_ = q_;
  d_.setZero();
  const bool ok = Solve(static_, WheelVector::Zero(), VehicleVector::Zero(), rails, max_iterations);
  for (int j = 0; j < kWheels; ++j) lateral_push_[j] = 0;
  return ok;
}

bool VehicleStepper::Step(const WheelVector& rail_height, const VehicleVector& external, const RailResponse& rails) {
  q_n_ = q_;
  v_n_ = v_;
  a_n_ = a_;
  // Predictor: the vehicle's acceleration and the wheel-rail forces extrapolated linearly from
  // the last two steps (after a restart: held), the displacement by Newmark's rule with that
  // acceleration, the rails answering those forces; Newton corrects both.
  const double beta = 1 / (k_.a0 * k_.dt * k_.dt);
  force_n_ = force_;
  if (history_) {
    a_pred_ = 2 * a_n_ - a_prev_;
    force_pred_ = 2 * force_n_ - force_prev_;
  } else {
    a_pred_ = a_n_;
    force_pred_ = force_n_;
  }
  d_ = k_.dt * v_n_ + (k_.dt * k_.dt) * ((0.5 - beta) * a_n_ + beta * a_pred_);
  q_ = q_n_ + d_;
  if (!rails.rigid) {
    z_ = rails.predicted;
    z_.noalias() -= rails.compliance * force_pred_;
  }
  rail_offset_force_.noalias() = contact_y_.transpose() * ((f22_ / speed_) * rails.lateral_velocity_offset);
  const bool converged = Solve(dynamic_, rail_height, external, rails, o_.max_iterations);
  // The kinematics of the final iterate (Residual set v1, a1 for the q before its last update).
  a_ = k_.a0 * d_ - k_.a2 * v_n_ - k_.a3 * a_n_;
  v_ = v_n_ + k_.dt * ((1 - k_.gamma) * a_n_ + k_.gamma * a_);
  for (int j = 0; j < kWheels; ++j) lateral_push_[j] = -lateral_load_(j);
  a_prev_ = a_n_;
  force_prev_ = force_n_;
  history_ = true;
  return converged;
}

}  // namespace trackwave::vtsdm::detail
