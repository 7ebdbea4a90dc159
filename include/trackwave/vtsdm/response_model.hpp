// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The vehicle's response to a prepared track input, by two engines that must agree:
///  - LinearisedVehicle: the full 31-DOF model linearised (Hertz at the static load, Kalker
///    linear creep at speed v, rigid rails), as spatial transfer functions from each track input
///    to each output, referred to the carbody centre. Applying them (by FFT) is done a layer up,
///    in trackwave::response, which owns the FFT.
///  - SimulateTrackInput: the full nonlinear model (Hertz with loss of contact, Kalker, rigid or
///    flexible slab track, Newmark) over the same input.
///
/// Coordinates: u [m] along the direction of travel; the input's sample k lies at u = k h. Every
/// output is attributed to the position of the carbody centre (midway between the bogie
/// centres, which is the carbody's centre of gravity in this model): output sample k is the
/// response when the carbody centre is at u = k h. The track frame is the train's: left is the
/// left of a passenger facing forwards, z up.
#include <array>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "trackwave/vtsdm/assembled_vehicle.hpp"
#include "trackwave/vtsdm/run_status.hpp"
#include "trackwave/vtsdm/simulation.hpp"

namespace trackwave::vtsdm {

/// The track as the vehicle sees it, uniformly sampled along u, zero outside the samples.
/// Left and right longitudinal level drive the left and right wheels; `lateral_m` (the track
/// centreline's alignment, the mean of the rails' alignment) drives the wheelsets laterally
/// through the creep forces. An empty `lateral_m` means straight track.
struct RailInput {
  double spacing_m = 0.25;
  std::vector<double> left_m, right_m, lateral_m;  ///< no NaN: masked samples are bridged before
  std::size_t size() const { return left_m.size(); }
  std::string Validate() const;
};

/// Outputs on the input's grid (carbody centre at u = k h).
struct ResponseSeries {
  /// Carbody acceleration [m/s^2], vertical (z up) and lateral (y left), at the centre and above
  /// bogie 1 (front) and bogie 2, at the height of the centre of gravity.
  std::array<std::vector<double>, 3> acc_z, acc_y;
  std::vector<double> unloading_ratio;   ///< max over the wheels of (P0 - P) / P0
  std::vector<double> q_over_p;          ///< max over the wheels of |Q| / P
  std::vector<double> min_wheel_load_n;
  std::vector<double> rail_deflection_m; ///< largest downward rail deflection under a wheel (time engine, flexible track)
  /// Wheel lift [s]: how long at least one wheel was out of contact (P <= 0) between the previous
  /// grid point and this one (time engine: summed over its steps; frf engine: the sample's time
  /// h / v where its linear wheel load reaches 0, which it cannot model beyond). Q/P is over the
  /// wheels in contact.
  std::vector<double> wheel_lift_s;
  RunStatus status = RunStatus::kOk;     ///< the time engine's (SimulationResult::status); frf: ok
  std::string message;
  long long steps = 0, not_converged_steps = 0;
};

inline constexpr int kResponseInputs = 3;  ///< left level, right level, lateral (alignment)
/// Outputs of the transfer functions, in this order: acc_z centre, bogie 1, bogie 2, acc_y
/// centre, bogie 1, bogie 2, the dynamic wheel load P - P0 of wheels 0-7 (wheel j = 2 wheelset +
/// side, 0 left), the lateral creep force Q of wheelsets 0-3 (on the wheelset, +y).
inline constexpr int kResponseOutputs = 6 + 8 + 4;
inline constexpr int kOutAccZ = 0, kOutAccY = 3, kOutWheelLoad = 6, kOutLateralForce = 14;

/// One free mode of the linearised vehicle as a first-order filter, for engines that apply the
/// slowest modes recursively (response/frf_engine.hpp). Its modal coordinate z obeys
///   dz/dt = lambda z + sum_c sum_s input[c][s] x_c(u + x_s),
/// x_c the track input c (left level, right level, lateral) at wheelset s (offset x_s ahead of
/// the carbody centre at u); it contributes multiplicity * Re(output[o] z) to output o. That is
/// the mode's pole part: output o's transfer holds output[o] input[c][s] exp(2 pi i kappa x_s) /
/// (i w - lambda) (and its conjugate for a pair); what is left of the mode is a polynomial in i w
/// (the instantaneous part of an acceleration or a creep force) with no memory.
struct VehicleMode {
  std::complex<double> lambda;  ///< eigenvalue [1/s]
  int multiplicity = 1;         ///< 2: a complex pair, represented by its member with Im(lambda) > 0
  std::array<std::array<std::complex<double>, 4>, kResponseInputs> input{};
  std::array<std::complex<double>, kResponseOutputs> output{};
};

/// The linearised vehicle at one speed. Assembled once (a 62-state eigen-decomposition), then
/// the transfer at any spatial frequency costs a few thousand multiply-adds.
class LinearisedVehicle {
 public:
  LinearisedVehicle(const AssembledVehicle& vehicle, double speed_ms);
  ~LinearisedVehicle();
  LinearisedVehicle(LinearisedVehicle&&) noexcept;
  LinearisedVehicle& operator=(LinearisedVehicle&&) noexcept;

  double speed_ms() const;
  double static_wheel_load_n() const;
  /// Slowest decay rate of the vehicle's free motion [1/s] (smallest -Re(lambda)): the length of
  /// the response's memory, used to size FFT blocks.
  double slowest_decay_per_s() const;
  /// How long the outputs' impulse responses take to decay to `tolerance` of their initial size
  /// [s]: modes whose share of every output is below the tolerance are left out (a nearly
  /// undamped lateral drift of the whole vehicle on its creep forces carries no acceleration).
  /// With `decay_at_least_per_s`, only the modes decaying at least that fast count (the others
  /// being applied on their own, Modes()), against the same total.
  double MemoryS(double tolerance, double decay_at_least_per_s = 0) const;
  /// The modes decaying slower than `decay_below_per_s` (smallest -Re(lambda)), one per complex
  /// pair.
  std::vector<VehicleMode> ModesSlowerThan(double decay_below_per_s) const;
  /// Positions of the wheelsets relative to the carbody centre, leading first [m].
  std::array<double, 4> wheelset_offsets_m() const;
  /// out[o * kResponseInputs + i]: complex amplitude of output o when input i is
  /// exp(+2 pi i kappa u) (spatial frequency kappa [cycles/m], kappa >= 0), others zero.
  void Transfer(double kappa_cpm, std::complex<double>* out) const;
  /// Transfer at kappa = b dk (b = 0 .. count - 1) at once, by matrix products:
  /// out[(o * kResponseInputs + i) * count + b].
  void TransferGrid(double dk_cpm, std::size_t count, std::complex<double>* out) const;
  /// The same by a direct 31 x 31 complex solve (the reference for Transfer; slow).
  void TransferDirect(double kappa_cpm, std::complex<double>* out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The time engine. `options.sensors` is ignored (the bogie points are always recorded);
/// options.lead_in_m is how far before u = 0 the leading wheelset starts, in static equilibrium
/// on level track (the input is zero there). status as SimulationResult's: outside_model
/// when a wheelset left the flange clearance (or the state stopped being finite), else
/// not_converged if any step was not.
ResponseSeries SimulateTrackInput(const AssembledVehicle& vehicle, const RailInput& input,
                                  const SimulationOptions& options);

}  // namespace trackwave::vtsdm
