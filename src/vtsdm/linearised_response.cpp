// SPDX-License-Identifier: GPL-3.0-or-later
// The linearised vehicle's spatial transfer functions (response_model.hpp), by modal
// superposition of the 62-state first-order system.
//
// With K = K_susp + K_creep + kh sum_j J_j^T J_j (Hertz linearised at P0), C = C_susp + C_creep,
// the state x = [q; q'] obeys x' = A x + [0; M^-1 f], A = [0 I; -M^-1 K  -M^-1 C]. A = V L V^-1
// once per speed; then for a harmonic force f e^{i w t}, q = P V diag(1 / (i w - l_k)) V^-1 [0; M^-1 f]
// with P = [I 0]. Each wheel w at offset x_w from the carbody centre meets the input
// e^{2 pi i kappa u} with the phase e^{2 pi i kappa x_w}; w = 2 pi kappa v.
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <fmt/format.h>

#include <cmath>

#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/vtsdm/contact.hpp"
#include "trackwave/vtsdm/response_model.hpp"
#include "trackwave/vtsdm/vehicle_model.hpp"

namespace trackwave::vtsdm {

namespace {
using Complex = std::complex<double>;
constexpr int kStates = 2 * kVehicleDofs;
// Rows of the position-output matrix: 6 carbody points (z, z, z, y, y, y), 8 wheel contact z,
// 4 wheelset y, 4 wheelset yaw.
constexpr int kPositionRows = 6 + 8 + 4 + 4;
}  // namespace

struct LinearisedVehicle::Impl {
  double speed = 0, p0 = 0, kh = 0, f22 = 0, decay = 0;
  std::array<double, kWheelsets> x{};  // wheelset offsets from the carbody centre
  Eigen::VectorXcd lambda;             // eigenvalues (62)
  Eigen::MatrixXcd ov;                 // position outputs x modes (22 x 62)
  // Modal input of each wheel's vertical unit rail input (8) and each wheelset's unit
  // alignment (4): V^-1 [0; M^-1 b] (62 each).
  std::array<Eigen::VectorXcd, kWheels> r_vertical;
  std::array<Eigen::VectorXcd, kWheelsets> r_lateral;
  // For the direct solve.
  Eigen::MatrixXd k, c, mass, out_rows;
  std::array<Eigen::VectorXd, kWheels> b_vertical;
  std::array<Eigen::VectorXd, kWheelsets> b_lateral;

  void MakeConjugatesExact();
  // Output o from the position outputs y (22) of input channel `in` at (kappa, w).
  void Outputs(double kappa, double w, int in, const Complex* y, Complex* out) const {
    const Complex iw(0, w);
    for (int o = 0; o < 6; ++o) out[o * kResponseInputs + in] = -w * w * y[o];
    for (int j = 0; j < kWheels; ++j) {
      // P - P0 = kh (rail height - contact point height).
      Complex direct = 0;
      if (in == j % 2) direct = std::exp(Complex(0, 2 * units::kPi * kappa * x[j / 2]));
      out[(kOutWheelLoad + j) * kResponseInputs + in] = kh * (direct - y[6 + j]);
    }
    for (int s = 0; s < kWheelsets; ++s)  // Q = -f22 (y'/v - psi)
      out[(kOutLateralForce + s) * kResponseInputs + in] = -f22 * (iw * y[14 + s] / speed - y[18 + s]);
  }
};

LinearisedVehicle::LinearisedVehicle(const AssembledVehicle& vehicle, double speed_ms) : impl_(std::make_unique<Impl>()) {
  if (!(speed_ms > 0 && speed_ms < 200))
    throw ConfigError(fmt::format("linearised vehicle: speed {} m/s: expected 0 < v < 200 m/s", speed_ms));
  Impl& d = *impl_;
  const VehicleModel& m = vehicle.model();
  const CreepModel creep = LinearCreep(m, speed_ms);
  d.speed = speed_ms;
  d.p0 = m.static_wheel_load_n;
  d.kh = HertzStiffnessAt(m.static_wheel_load_n, m.params.HertzConstant());
  d.f22 = creep.f22_n;
  for (int s = 0; s < kWheelsets; ++s) d.x[s] = m.wheelset_x_m[s];
  d.k = m.stiffness + creep.stiffness;
  for (const auto& j : m.wheel_contact) d.k.noalias() += d.kh * j.row(2).transpose() * j.row(2);
  d.c = m.damping + creep.damping;
  d.mass = m.mass;

  d.out_rows = Eigen::MatrixXd::Zero(kPositionRows, kVehicleDofs);
  const double xb = 0.5 * m.params.bogie_spacing_m;
  const double points[3] = {0.0, xb, -xb};
  for (int p = 0; p < 3; ++p) {
    const PointJacobian jp = m.CarbodyPoint(points[p], 0, 0);
    d.out_rows.row(p) = jp.row(2);
    d.out_rows.row(3 + p) = jp.row(1);
  }
  for (int j = 0; j < kWheels; ++j) d.out_rows.row(6 + j) = m.wheel_contact[j].row(2);
  for (int s = 0; s < kWheelsets; ++s) {
    d.out_rows(14 + s, BodyOffset(3 + s)) = 1;      // wheelset y
    d.out_rows(18 + s, BodyOffset(3 + s) + 3) = 1;  // wheelset yaw
  }
  for (int j = 0; j < kWheels; ++j) d.b_vertical[j] = d.kh * m.wheel_contact[j].row(2).transpose();
  for (int s = 0; s < kWheelsets; ++s) d.b_lateral[s] = creep.alignment_input[s];

  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(kStates, kStates);
  const Eigen::VectorXd minv = m.mass.diagonal().cwiseInverse();
  a.topRightCorner(kVehicleDofs, kVehicleDofs).setIdentity();
  a.bottomLeftCorner(kVehicleDofs, kVehicleDofs) = -(minv.asDiagonal() * d.k);
  a.bottomRightCorner(kVehicleDofs, kVehicleDofs) = -(minv.asDiagonal() * d.c);
  Eigen::EigenSolver<Eigen::MatrixXd> es(a, true);
  if (es.info() != Eigen::Success) throw NumericalError("linearised vehicle: the eigenvalue solver failed");
  d.lambda = es.eigenvalues();
  const Eigen::MatrixXcd v = es.eigenvectors();
  const Eigen::PartialPivLU<Eigen::MatrixXcd> vlu(v);
  d.decay = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kStates; ++i) d.decay = std::min(d.decay, -d.lambda(i).real());
  if (!(d.decay > 0))
    throw NumericalError(fmt::format("linearised vehicle at {:.0f} km/h is not stable (largest Re(lambda) = {:.3g} 1/s): "
                                     "above the critical speed", units::MsToKmh(speed_ms), -d.decay));
  d.ov = d.out_rows.cast<Complex>() * v.topRows(kVehicleDofs);
  auto modal_input = [&](const Eigen::VectorXd& b) {
    Eigen::VectorXcd s = Eigen::VectorXcd::Zero(kStates);
    s.tail(kVehicleDofs) = minv.cwiseProduct(b).cast<Complex>();
    return Eigen::VectorXcd(vlu.solve(s));
  };
  for (int j = 0; j < kWheels; ++j) d.r_vertical[j] = modal_input(d.b_vertical[j]);
  for (int s = 0; s < kWheelsets; ++s) d.r_lateral[s] = modal_input(d.b_lateral[s]);
  d.MakeConjugatesExact();
}

// A is real: its modes are real or come in conjugate pairs, with conjugate eigenvalues, output
// rows and modal inputs. Made exact here (the solver leaves differences of about 1e-10 between
// partners), so that every transfer function satisfies T(-kappa) = conj(T(kappa)) to rounding:
// else the frf engine, which applies a slow pair's pole part recursively from one member
// (response/frf_engine.cpp), leaves a tail of that size in its FFT part.
void LinearisedVehicle::Impl::MakeConjugatesExact() {
  auto conjugate_into = [&](int from, int to) {
    lambda(to) = std::conj(lambda(from));
    ov.col(to) = ov.col(from).conjugate();
    for (auto& r : r_vertical) r(to) = std::conj(r(from));
    for (auto& r : r_lateral) r(to) = std::conj(r(from));
  };
  std::vector<bool> done(kStates, false);
  for (int k = 0; k < kStates; ++k) {
    if (done[k]) continue;
    done[k] = true;
    const Complex l = lambda(k);
    if (l.imag() == 0) {
      conjugate_into(k, k);  // real: drops the imaginary rounding
      continue;
    }
    int partner = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < kStates; ++j)
      if (!done[j] && std::abs(lambda(j) - std::conj(l)) < best) {
        best = std::abs(lambda(j) - std::conj(l));
        partner = j;
      }
    if (partner < 0 || best > 1e-8 * std::abs(l))
      throw NumericalError(fmt::format("linearised vehicle: eigenvalue {}{:+}i has no conjugate partner", l.real(), l.imag()));
    done[partner] = true;
    if (l.imag() > 0) conjugate_into(k, partner);
    else conjugate_into(partner, k);
  }
}

LinearisedVehicle::~LinearisedVehicle() = default;
LinearisedVehicle::LinearisedVehicle(LinearisedVehicle&&) noexcept = default;
LinearisedVehicle& LinearisedVehicle::operator=(LinearisedVehicle&&) noexcept = default;

double LinearisedVehicle::speed_ms() const { return impl_->speed; }
double LinearisedVehicle::static_wheel_load_n() const { return impl_->p0; }
double LinearisedVehicle::slowest_decay_per_s() const { return impl_->decay; }
std::array<double, 4> LinearisedVehicle::wheelset_offsets_m() const { return impl_->x; }

double LinearisedVehicle::MemoryS(double tolerance, double decay_at_least_per_s) const {
  const Impl& d = *impl_;
  // Impulse response of output o: sum_k ov(o, k) r_k exp(l_k t) (times l_k^2 for an
  // acceleration, l_k / v for the velocity part of Q). a(o, k) bounds mode k's share.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(kPositionRows, kStates);
  for (int k = 0; k < kStates; ++k) {
    double r = 0;
    for (const auto& v : d.r_vertical) r = std::max(r, std::abs(v(k)));
    for (const auto& v : d.r_lateral) r = std::max(r, std::abs(v(k)));
    const double l = std::abs(d.lambda(k));
    for (int o = 0; o < kPositionRows; ++o) {
      double w = 1;
      if (o < 6) w = l * l;
      else if (o >= 14 && o < 18) w = std::max(1.0, l / d.speed);
      a(o, k) = std::abs(d.ov(o, k)) * r * w;
    }
  }
  double memory = 0;
  for (int o = 0; o < kPositionRows; ++o) {
    const double total = a.row(o).sum();
    for (int k = 0; k < kStates; ++k) {
      if (!(a(o, k) > tolerance * total) || -d.lambda(k).real() < decay_at_least_per_s) continue;
      memory = std::max(memory, std::log(a(o, k) / (tolerance * total)) / -d.lambda(k).real());
    }
  }
  return memory;
}

std::vector<VehicleMode> LinearisedVehicle::ModesSlowerThan(double decay_below_per_s) const {
  const Impl& d = *impl_;
  std::vector<VehicleMode> modes;
  for (int k = 0; k < kStates; ++k) {
    const Complex l = d.lambda(k);
    if (!(-l.real() < decay_below_per_s) || l.imag() < 0) continue;
    VehicleMode m;
    m.lambda = l;
    if (l.imag() > 0) m.multiplicity = 2;  // its partner is its exact conjugate (constructor)
    for (int s = 0; s < kWheelsets; ++s) {
      m.input[0][s] = d.r_vertical[2 * s](k);
      m.input[1][s] = d.r_vertical[2 * s + 1](k);
      m.input[2][s] = d.r_lateral[s](k);
    }
    // The pole part of each output (Impl::Outputs): an acceleration -w^2 y = (i w + l + l^2 /
    // (i w - l)) ov g keeps l^2 ov; a wheel load -kh ov; a creep force -f22 (i w y / v - yaw)
    // with i w / (i w - l) = 1 + l / (i w - l) keeps -f22 (l ov_y / v - ov_yaw).
    for (int o = 0; o < 6; ++o) m.output[o] = l * l * d.ov(o, k);
    for (int j = 0; j < kWheels; ++j) m.output[kOutWheelLoad + j] = -d.kh * d.ov(6 + j, k);
    for (int s = 0; s < kWheelsets; ++s)
      m.output[kOutLateralForce + s] = -d.f22 * (l * d.ov(14 + s, k) / d.speed - d.ov(18 + s, k));
    modes.push_back(m);
  }
  return modes;
}

void LinearisedVehicle::Transfer(double kappa, std::complex<double>* out) const {
  const Impl& d = *impl_;
  if (kappa <= 0) {
    std::fill(out, out + kResponseOutputs * kResponseInputs, Complex(0));
    return;
  }
  const double w = 2 * units::kPi * kappa * d.speed;
  std::array<Complex, kWheelsets> phase;
  for (int s = 0; s < kWheelsets; ++s) phase[s] = std::exp(Complex(0, 2 * units::kPi * kappa * d.x[s]));
  Eigen::VectorXcd g(kStates);
  for (int in = 0; in < kResponseInputs; ++in) {
    g.setZero();
    if (in < 2) {
      for (int s = 0; s < kWheelsets; ++s) g += phase[s] * d.r_vertical[2 * s + in];
    } else {
      for (int s = 0; s < kWheelsets; ++s) g += phase[s] * d.r_lateral[s];
    }
    for (int i = 0; i < kStates; ++i) g(i) /= Complex(-d.lambda(i).real(), w - d.lambda(i).imag());
    const Eigen::VectorXcd y = d.ov * g;
    d.Outputs(kappa, w, in, y.data(), out);
  }
}

void LinearisedVehicle::TransferGrid(double dk_cpm, std::size_t count, std::complex<double>* out) const {
  const Impl& d = *impl_;
  constexpr int kCells = kResponseOutputs * kResponseInputs;
  constexpr std::size_t kChunk = 128;  // bins per matrix product
  Eigen::MatrixXcd g(kStates, static_cast<Eigen::Index>(kChunk)), y(kPositionRows, static_cast<Eigen::Index>(kChunk));
  std::array<Complex, kCells> cell;
  for (std::size_t b0 = 0; b0 < count; b0 += kChunk) {
    const std::size_t nb = std::min(kChunk, count - b0);
    for (int in = 0; in < kResponseInputs; ++in) {
      for (std::size_t i = 0; i < nb; ++i) {
        const double kappa = static_cast<double>(b0 + i) * dk_cpm;
        const double w = 2 * units::kPi * kappa * d.speed;
        auto col = g.col(static_cast<Eigen::Index>(i));
        col.setZero();
        for (int s = 0; s < kWheelsets; ++s) {
          const Complex phase = std::polar(1.0, 2 * units::kPi * kappa * d.x[s]);
          col += phase * (in < 2 ? d.r_vertical[2 * s + in] : d.r_lateral[s]);
        }
        for (int k = 0; k < kStates; ++k) {  // / (i w - lambda_k), in real arithmetic
          const double re = -d.lambda(k).real(), im = w - d.lambda(k).imag(), inv = 1 / (re * re + im * im);
          col(k) *= Complex(re * inv, -im * inv);
        }
      }
      y.leftCols(static_cast<Eigen::Index>(nb)).noalias() = d.ov * g.leftCols(static_cast<Eigen::Index>(nb));
      for (std::size_t i = 0; i < nb; ++i) {
        const std::size_t b = b0 + i;
        const double kappa = static_cast<double>(b) * dk_cpm;
        if (b == 0) {
          for (int o = 0; o < kResponseOutputs; ++o) cell[o * kResponseInputs + in] = 0;
        } else {
          d.Outputs(kappa, 2 * units::kPi * kappa * d.speed, in, y.col(static_cast<Eigen::Index>(i)).data(), cell.data());
        }
        for (int o = 0; o < kResponseOutputs; ++o)
          out[static_cast<std::size_t>(o * kResponseInputs + in) * count + b] = cell[o * kResponseInputs + in];
      }
    }
  }
}

void LinearisedVehicle::TransferDirect(double kappa, std::complex<double>* out) const {
  const Impl& d = *impl_;
  if (kappa <= 0) {
    std::fill(out, out + kResponseOutputs * kResponseInputs, Complex(0));
    return;
  }
  const double w = 2 * units::kPi * kappa * d.speed;
  const Eigen::MatrixXcd dyn = (d.k - w * w * d.mass).cast<Complex>() + Complex(0, w) * d.c.cast<Complex>();
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(dyn);
  for (int in = 0; in < kResponseInputs; ++in) {
    Eigen::VectorXcd f = Eigen::VectorXcd::Zero(kVehicleDofs);
    for (int s = 0; s < kWheelsets; ++s) {
      const Complex phase = std::exp(Complex(0, 2 * units::kPi * kappa * d.x[s]));
      f += phase * (in < 2 ? d.b_vertical[2 * s + in] : d.b_lateral[s]).cast<Complex>();
    }
    const Eigen::VectorXcd y = d.out_rows.cast<Complex>() * lu.solve(f);
    d.Outputs(kappa, w, in, y.data(), out);
  }
}

}  // namespace trackwave::vtsdm
