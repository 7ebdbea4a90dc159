// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Threshold tables by the method of the reference paper (section 3, equations 4-8): for each
/// speed, sweep the wavelength at a fixed amplitude, take the sensitive wavelength (argmax of
/// the carbody acceleration), sweep the amplitude there for the linear factor k, and set the
/// management amplitude to [a] / k. Then the paper's regressions (equations 6 and 7).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "trackwave/vtsdm/carbody.hpp"
#include "trackwave/vtsdm/simulation.hpp"
#include "trackwave/vtsdm/vehicle.hpp"
#include "trackwave/vtsdm/run_status.hpp"

namespace trackwave::vtsdm {

enum class Protocol {
  kPaper,   ///< 10-wave sine from rest on level track, a_max over the last 3 waves (time domain)
  kSteady,  ///< steady-state amplitude of the linearised frequency response
};
enum class Rounding { kNearest, kFloor };
/// Where the management amplitude is computed: at the response maximum over wavelength
/// (continuous: the refined sensitive wavelength), or at the best point of the wavelength grid
/// (the paper's protocol, which a sharp resonance between grid points escapes).
enum class Search { kContinuous, kGrid };
const char* ToString(Search search);

struct ThresholdOptions {
  std::vector<double> speeds_ms;
  std::vector<double> wavelengths_m;   ///< the sweep grid
  double sweep_amplitude_m = 2e-3;
  std::vector<double> amplitudes_m;    ///< for the linear factor, at the sensitive wavelength
  double allowable_acc_ms2 = 1.0;      ///< [a]
  Protocol protocol = Protocol::kPaper;
  Direction direction = Direction::kVertical;  ///< longitudinal level (carbody vertical) or alignment (lateral)
  Rounding rounding = Rounding::kFloor;  ///< floor: the rounded amplitude never lets a_max exceed [a]
  /// Continuous needs the refinement (refine_evaluations 3); without it the grid point is used.
  Search search = Search::kContinuous;
  double round_step_m = 1e-3;
  int waves = 10;
  SimulationOptions simulation;        ///< speed is overwritten per case
  int threads = 0;                     ///< 0 = one per hardware thread
  /// Paper protocol: simulate only the grid points that can hold the sensitive wavelength
  /// (0 = every point, the paper's full sweep). A point is simulated if its steady response is
  /// at least this fraction of the steady peak at that speed, and transient_bound times its
  /// steady response reaches the largest a_max simulated so far at that speed; the argmax's grid
  /// neighbours always are (the refinement needs them). docs/commands.md, "Pruned sweep".
  double prune_fraction = 0.2;
  /// The largest a_max / steady response a 10-wave sine's entry transient gives at any grid
  /// point (1.71 measured over 40-200 m at 200-400 km/h for the CRH380, docs/commands.md): a
  /// point whose steady response times this is below a simulated a_max cannot be the argmax.
  double transient_bound = 2.0;
  /// Paper protocol: the amplitude sweep first simulates only its smallest and largest
  /// amplitudes (the sweep amplitude's run is reused); the others only if a_max / amplitude
  /// differs over those by more than this fraction, a run did not converge, or k between those
  /// ratios could round the management amplitude differently. 0 = every amplitude.
  double amplitude_tolerance = 1e-3;
  /// Runs that refine the sensitive wavelength between the grid points around the argmax, at
  /// the steady peak and 0.5 m either side (docs/commands.md, "Refined sensitive wavelength"):
  /// 0 = no refinement, or 3.
  int refine_evaluations = 3;
  /// Called after each evaluation (from worker threads, serialised): runs done, runs planned
  /// (the plan grows when the pruned sweep or the amplitude sweep needs more runs, and shrinks
  /// when the refinement stops early).
  std::function<void(std::size_t done, std::size_t planned)> on_progress;
  std::string Validate() const;
};

struct SweepPoint {
  double speed_ms;
  double wavelength_m;
  double a_max_ms2;         ///< the protocol's value; NaN if not simulated or the run is not used
  double steady_a_max_ms2;  ///< the frequency response's steady amplitude at the sweep amplitude
  bool simulated = true;    ///< false: pruned (far below the peak), see ThresholdOptions
  /// The run's status (SimulationResult): ok; outside_model (it left the model's range of
  /// validity, docs/model.md) or not_converged: the run is not used. ok when not simulated.
  RunStatus status = RunStatus::kOk;
  /// Simulated and ended ok: a candidate for the sensitive wavelength.
  bool used() const { return simulated && Usable(status); }
};

struct ThresholdRowResult {
  double speed_ms;
  /// The row's wavelength: the continuous one (Search::kContinuous) or the grid point's.
  double sensitive_wavelength_m;
  double sensitive_wavelength_grid_m;        ///< the grid point of the largest a_max (the paper's)
  double sensitive_wavelength_continuous_m;  ///< refined between the grid points around it
  double a_max_ms2;                 ///< at the sensitive wavelength and the sweep amplitude
  double linear_factor_per_s2;      ///< k: slope of a_max against amplitude [m/s^2 per m]
  double linearity_r2;              ///< of the fit through the origin
  double management_amplitude_m;    ///< [a] / k
  double management_amplitude_rounded_m;
  /// The rounded amplitude made monotone: the smallest of this and every lower speed's, so
  /// that the table never allows more at a higher speed (MonotoneAmplitudes).
  double management_amplitude_monotone_m;
  double a_max_at_rounded_ms2;      ///< k times the rounded amplitude
  /// [a] / k at the grid point and at the continuous wavelength: the row's own search's from its
  /// amplitude fit (= management_amplitude_m), the other's from its runs at the sweep amplitude
  /// (a_max is linear in the amplitude to 1e-4). NaN when the other was not run.
  double management_amplitude_grid_m;
  double management_amplitude_continuous_m;
  /// When the two differ by more than kSearchDifference: one line saying why (else empty).
  std::string search_difference;
  /// (amplitude m, a_max); a_max NaN if not simulated (ThresholdOptions::amplitude_tolerance)
  /// or the run is not used (outside the model or not converged).
  std::vector<std::pair<double, double>> amplitude_sweep;
};

/// The relative difference between the grid's and the continuous management amplitude above
/// which both are reported, with the reason (ThresholdRowResult::search_difference).
inline constexpr double kSearchDifference = 0.05;

struct Regression {
  double a_max_per_wavelength;  ///< equation 6: a_max = c lambda_s, through the origin [m/s^2 per m]
  double a_max_r2;
  double k_slope;               ///< equation 7: k = s v + c0, SI: [1/s^2 per m/s]
  double k_intercept;           ///< [1/s^2]
  double k_r2;
};

struct ThresholdResult {
  std::string vehicle;
  std::vector<ThresholdRowResult> rows;
  std::vector<SweepPoint> sweep;
  Regression regression{};
  std::vector<std::string> warnings;  ///< e.g. runs not used (and why), argmax at the grid edge
};

/// Throws ConfigError on invalid options, NumericalError if a run cannot be used.
ThresholdResult ComputeThresholds(const VehicleParameters& vehicle, const ThresholdOptions& options);

/// The management amplitude rounded to the step: nearest, or floor.
double RoundAmplitude(double amplitude_m, Rounding rounding, double step_m);

/// Fills management_amplitude_monotone_m: per speed, in increasing speed, the smallest rounded
/// amplitude of all speeds up to it.
void MonotoneAmplitudes(std::vector<ThresholdRowResult>& rows);

/// With several vehicles on one line: per speed the longest sensitive wavelength and the
/// smallest management amplitude (the paper's Table 4 point).
std::vector<ThresholdRowResult> Envelope(const std::vector<ThresholdResult>& results);

}  // namespace trackwave::vtsdm
