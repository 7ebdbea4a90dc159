// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Time-domain runs of the full nonlinear vehicle model: a sine excitation from static
/// equilibrium on level track (SimulateSine; a measured record runs through
/// response_model.hpp's SimulateTrackInput). Plain types in the interface; the matrices stay in
/// src/vtsdm.
///
/// Track: rigid rails, or the flexible slab or ballasted track of track.hpp (vertical and
/// lateral windows). Contact: Hertz normal force with loss of contact; tangential forces by
/// Kalker's linear theory with an equivalent conicity (vehicle_model.hpp, LinearCreep).
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "trackwave/vtsdm/assembled_vehicle.hpp"
#include "trackwave/vtsdm/carbody.hpp"
#include "trackwave/vtsdm/newmark_options.hpp"
#include "trackwave/vtsdm/run_status.hpp"
#include "trackwave/vtsdm/track.hpp"

namespace trackwave::vtsdm {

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
SimulationResult SimulateSine(const AssembledVehicle& vehicle, const SineExcitation& sine,
                              const SimulationOptions& options);
/// The static equilibrium on level track: returns the largest |q| change a no-excitation run
/// of `seconds` makes from it (a check that a static run stays static).
double StaticRunDrift(const AssembledVehicle& vehicle, double speed_ms, double seconds);

}  // namespace trackwave::vtsdm
