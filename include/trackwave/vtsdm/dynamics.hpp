// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Analyses of the vehicle on the track: modal analysis, frequency response, time-domain
/// simulation. Plain types in the interface; the matrices stay in src/vtsdm.
///
/// Track: rigid rails, or in the time domain the flexible slab track of track.hpp (vertical; the
/// rails are rigid laterally). Contact: Hertz normal force with loss of contact in the time
/// domain, linearised at the static load for the frequency response; tangential forces by
/// Kalker's linear theory with an equivalent conicity (vehicle_model.hpp, LinearCreep). The
/// modal analysis holds each contact point to the rails by a stiff spring (1e8 N/m) instead,
/// as at standstill.
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "trackwave/vtsdm/newmark_options.hpp"
#include "trackwave/vtsdm/run_status.hpp"
#include "trackwave/vtsdm/track.hpp"
#include "trackwave/vtsdm/vehicle.hpp"

namespace trackwave::vtsdm {

struct Mode {
  std::string label;       ///< "carbody bounce", "carbody pitch", "bogie 1 roll", ...
  double frequency_hz;     ///< undamped natural frequency
  double damping_ratio;    ///< modal damping phi^T C phi / (2 omega phi^T M phi)
  std::string dominant_dof;  ///< the degree of freedom with the largest kinetic energy
  double dominant_energy_fraction;
};

/// Modes sorted by frequency. Throws ConfigError on invalid parameters.
std::vector<Mode> ModalAnalysis(const VehicleParameters& vehicle);

enum class Direction { kVertical, kLateral };

/// Where carbody acceleration is taken: x forward from the centre of gravity, z up from it.
struct CarbodyPoint {
  std::string name = "centre";
  double x_m = 0;
  double y_m = 0;
  double z_m = 0;
};

/// Steady-state carbody acceleration amplitude [m/s^2] per metre of irregularity amplitude,
/// for a sinusoidal longitudinal level of wavelength lambda on both rails at speed v, each
/// wheelset seeing it with its own delay. Linearised model.
double VerticalAccelerationPerAmplitude(const VehicleParameters& vehicle, double speed_ms, double wavelength_m,
                                        const CarbodyPoint& point = {});
/// The same on a flexible track given by its vertical rail receptance at the excitation
/// frequency (RailReceptance): each wheel's Hertz spring in series with the track's point
/// receptance under it (the cross-receptances between wheels, 2.5 m or more apart, neglected).
double VerticalAccelerationPerAmplitude(const VehicleParameters& vehicle, double speed_ms, double wavelength_m,
                                        const CarbodyPoint& point, std::complex<double> rail_receptance_m_per_n);

/// The same for a sinusoidal alignment (both rails shifted laterally) and the carbody's
/// lateral acceleration; creep forces at speed v (Kalker, equivalent conicity).
double LateralAccelerationPerAmplitude(const VehicleParameters& vehicle, double speed_ms, double wavelength_m,
                                       const CarbodyPoint& point = {});

/// Largest real part [1/s] of the linearised vehicle's eigenvalues at speed v with creep forces:
/// negative = stable; positive = hunting (the vehicle is above its critical speed).
double LateralStabilityMargin(const VehicleParameters& vehicle, double speed_ms);

struct SineExcitation {
  double wavelength_m = 110;
  double amplitude_m = 2e-3;
  int waves = 10;
  double start_m = 0;  ///< track position where the sine starts
  Direction direction = Direction::kVertical;  ///< longitudinal level, or alignment (both rails)
};

struct SimulationSample;
/// The flexible track's windows factorised once (PrepareTrack), shared read-only by many runs.
struct PreparedTrack;

struct SimulationOptions {
  double speed_ms = 350 / 3.6;
  NewmarkOptions newmark;
  double lead_in_m = 5;         ///< leading wheelset starts this far before the excitation
  double record_every_s = 0.005;
  std::vector<CarbodyPoint> sensors;  ///< extra carbody points (the centre is always recorded)
  bool flexible_track = false;        ///< false: rigid rails
  TrackParameters track;              ///< used when flexible_track
  double window_margin_m = 6.0;       ///< track kept ahead of the leading and behind the last wheelset (the rails deflect over ~3 m)
  /// PrepareTrack(track, newmark) of these options, for many runs on one track with one time step
  /// (a threshold table): each run then copies the factorised windows instead of building them.
  /// Empty: each run builds its own. A prepared track that does not match is an error.
  std::shared_ptr<const PreparedTrack> prepared_track;
  /// If set, each recorded sample goes here instead of into SimulationResult::history, so that
  /// memory does not grow with the run length.
  std::function<void(const SimulationSample&)> on_sample;
  std::string Validate() const;
};

struct SimulationSample {
  double time_s;
  double lead_position_m;          ///< track position of the leading wheelset
  double carbody_acc_z_ms2;        ///< centre
  double carbody_acc_y_ms2;
  std::vector<double> sensor_acc_z_ms2;
  std::vector<double> sensor_acc_y_ms2;
  double min_wheel_load_n;
  double max_wheel_load_n;
  double max_q_over_p;
  double max_unloading_ratio;
  double bogie1_z_m;
  double wheelset1_z_m;
  double rail_deflection_m;        ///< largest downward rail deflection under a wheel (0 on rigid rails)
  int wheels_lifted = 0;           ///< wheels out of contact (P = 0) at this step
};

struct SimulationResult {
  /// ok; outside_model (a wheelset moved beyond the flange clearance relative to the track:
  /// the model has no flange contact, docs/model.md "Range of validity"); or not_converged
  /// (a Newton iteration did not converge). The message says which wheelset, when and how far.
  RunStatus status = RunStatus::kOk;
  std::string message;
  double max_carbody_acc_ms2 = 0;  ///< in the excitation's direction; sine: over the last 3 waves before the lead wheelset leaves it
  double max_carbody_acc_window_start_m = 0;
  double max_carbody_acc_window_end_m = 0;
  double max_q_over_p = 0;         ///< over the wheels in contact (P > 0); a lifted wheel is wheel lift
  double max_unloading_ratio = 0;
  double min_wheel_load_n = 0;
  /// Wheel lift (docs/model.md "Wheel lift"): the time during which at least one wheel was out
  /// of contact (P = 0), over the whole run, and where the leading wheelset was when it first
  /// happened (NaN if never).
  double wheel_lift_s = 0;
  double wheel_lift_first_lead_m = std::numeric_limits<double>::quiet_NaN();
  double max_rail_deflection_m = 0;  ///< under the wheels; 0 on the rigid track
  /// Largest |y_wheelset - alignment| over the wheelsets and the whole run, the alignment at each
  /// wheelset's own position (the rails' lateral deflection, under 0.3 mm, is not included).
  double max_wheelset_lateral_m = 0;
  long long window_shifts = 0;       ///< times the track window advanced by one slab
  long long steps = 0;
  long long not_converged_steps = 0;
  std::vector<SimulationSample> history;
};

/// Assembles and factorises the flexible track's vertical and lateral windows for `track` and
/// the Newmark options (thread-safe to share).
std::shared_ptr<const PreparedTrack> PrepareTrack(const TrackParameters& track, const NewmarkOptions& newmark);

/// Vertical sine on both rails, vehicle starting from static equilibrium on level track.
SimulationResult SimulateSine(const VehicleParameters& vehicle, const SineExcitation& sine,
                              const SimulationOptions& options);
/// The static equilibrium on level track: returns the largest |q| change a no-excitation run
/// of `seconds` makes from it (a check that a static run stays static).
double StaticRunDrift(const VehicleParameters& vehicle, double speed_ms, double seconds);

}  // namespace trackwave::vtsdm
