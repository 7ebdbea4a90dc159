// SPDX-License-Identifier: GPL-3.0-or-later
// Modal analysis of the vehicle on rigid rails (contact linearised, points held laterally),
// with a label per mode from its kinetic-energy distribution.
#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <cmath>

#include "rigid_system.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/vtsdm/modal.hpp"

namespace trackwave::vtsdm {

namespace {

std::string KindWord(DofKind k) {
  switch (k) {
    case DofKind::kLateral: return "lateral";
    case DofKind::kVertical: return "bounce";
    case DofKind::kRoll: return "roll";
    case DofKind::kPitch: return "pitch";
    case DofKind::kYaw: return "yaw";
  }
  return "";
}

std::string WheelsetPattern(const VehicleModel& m, const Eigen::VectorXd& phi, DofKind kind);

std::string LabelMode(const VehicleModel& m, const Eigen::VectorXd& phi, std::string* dominant, double* fraction) {
  Eigen::VectorXd e(kVehicleDofs);
  for (int i = 0; i < kVehicleDofs; ++i) e(i) = phi(i) * phi(i) * m.mass(i, i);
  e /= e.sum();
  int imax = 0;
  e.maxCoeff(&imax);
  *dominant = m.dofs[imax].label;
  *fraction = e(imax);
  double body_energy[7] = {0, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < kVehicleDofs; ++i) body_energy[m.dofs[i].body] += e(i);
  const int body = m.dofs[imax].body;
  const DofKind kind = m.dofs[imax].kind;
  if (body == 0) {
    if (kind == DofKind::kLateral || kind == DofKind::kRoll) {
      // Roll centre height above the centre of gravity: lateral motion at height h is y - h phi,
      // so the centre is at h = y / phi. Lower sway rolls about a centre below the centre of
      // gravity (and has the lower frequency), upper sway about one above it.
      const double y = phi(0), roll = phi(2);
      const bool lower = std::abs(roll) < 1e-12 || y / roll < 0;
      return lower ? "carbody lower sway" : "carbody upper sway";
    }
    return "carbody " + KindWord(kind);
  }
  if (body == 1 || body == 2) {
    // Both bogies moving alike: in phase or in anti-phase.
    const int other = body == 1 ? 2 : 1;
    const int i_other = imax + (other - body) * 5;
    if (e(i_other) > 0.3 * e(imax))
      return fmt::format("bogies {}, {}", KindWord(kind), phi(imax) * phi(i_other) > 0 ? "in phase" : "anti-phase");
    return fmt::format("bogie {} {}", body, KindWord(kind));
  }
  return WheelsetPattern(m, phi, kind);
}

// The four wheelsets' modes of one kind come in near-equal groups of four: name each by its
// pattern, so that every label is unique. Amplitudes a1..a4 (leading first) of the dominant kind;
// a mode is one wheelset's, one bogie's pair (in phase or anti-phase), or all four (the pattern
// in each bogie, then the bogies' relative phase).
std::string WheelsetPattern(const VehicleModel& m, const Eigen::VectorXd& phi, DofKind kind) {
  double a[kWheelsets], e[kWheelsets], total = 0;
  for (int w = 0; w < kWheelsets; ++w) {
    const int col = BodyOffset(3 + w) + (kind == DofKind::kLateral ? 0 : kind == DofKind::kVertical ? 1
                                                                      : kind == DofKind::kRoll   ? 2
                                                                                                 : 3);
    a[w] = phi(col);
    e[w] = a[w] * a[w] * m.mass(col, col);
    total += e[w];
  }
  const std::string what = KindWord(kind);
  for (int w = 0; w < kWheelsets; ++w)
    if (e[w] > 0.9 * total) return fmt::format("wheelset {} {}", w + 1, what);
  auto phase = [](double x, double y) { return x * y > 0 ? "in phase" : "anti-phase"; };
  if (e[0] + e[1] > 0.9 * total) return fmt::format("wheelsets 1-2 {}, {}", what, phase(a[0], a[1]));
  if (e[2] + e[3] > 0.9 * total) return fmt::format("wheelsets 3-4 {}, {}", what, phase(a[2], a[3]));
  const bool front_in = a[0] * a[1] > 0, rear_in = a[2] * a[3] > 0;
  if (front_in != rear_in)
    return fmt::format("wheelsets {}, front pair {}, rear pair {}", what, phase(a[0], a[1]), phase(a[2], a[3]));
  // The bogies' relative phase: of the pairs' sums (in phase in each bogie) or differences.
  const double front = front_in ? a[0] + a[1] : a[0] - a[1], rear = rear_in ? a[2] + a[3] : a[2] - a[3];
  return fmt::format("wheelsets {}, pairs {}, bogies {}", what, front_in ? "in phase" : "anti-phase", phase(front, rear));
}

}  // namespace

std::vector<Mode> ModalAnalysis(const AssembledVehicle& vehicle) {
  const VehicleModel& m = vehicle.model();
  const Eigen::MatrixXd k = m.stiffness + detail::LinearContactStiffness(m);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(k, m.mass);
  if (solver.info() != Eigen::Success) throw NumericalError("modal analysis: the eigenvalue solver failed");
  std::vector<Mode> modes;
  for (int i = 0; i < kVehicleDofs; ++i) {
    const double w2 = solver.eigenvalues()(i);
    if (!(w2 > 0)) throw NumericalError(fmt::format("modal analysis: eigenvalue {} = {} is not positive", i, w2));
    const Eigen::VectorXd phi = solver.eigenvectors().col(i);
    const double w = std::sqrt(w2);
    Mode mode;
    mode.frequency_hz = w / (2 * units::kPi);
    mode.damping_ratio = phi.dot(m.damping * phi) / (2 * w * phi.dot(m.mass * phi));
    mode.label = LabelMode(m, phi, &mode.dominant_dof, &mode.dominant_energy_fraction);
    modes.push_back(mode);
  }
  // Near-equal modes can mix so that two share a pattern: number them, lowest frequency first.
  for (std::size_t i = 0; i < modes.size(); ++i) {
    int same = 1;
    for (std::size_t j = i + 1; j < modes.size(); ++j)
      if (modes[j].label == modes[i].label) modes[j].label += fmt::format(" ({})", ++same);
    if (same > 1) modes[i].label += " (1)";
  }
  return modes;
}

}  // namespace trackwave::vtsdm
