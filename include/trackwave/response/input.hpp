// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Measured track geometry as the input of the vehicle model (docs/analysis.md, "Response
/// scoring"). One function used by every command that runs the model on a recording:
///  - per rail: the left and right longitudinal level drive the left and right wheels; the
///    lateral input is the mean of the two rails' alignment (the track centreline). A missing
///    level channel is derived from the other and the cross level (cross level = left - right).
///  - band: the same zero-phase Butterworth-magnitude band-pass as `filter` (dsp/bandpass.hpp,
///    order 4), masked samples bridged the way the filter bridges them (linearly between the
///    neighbouring valid samples, held at the ends); the samples bridged are marked. The
///    wheel-rail outputs get their own input, filtered to the wheel-rail band (by default the
///    response band from 3 m, kDefaultWheelMinWavelengthM), the carbody outputs this one.
///  - each segment on its own, in the direction the scored trains run: against the chainage,
///    the samples are reversed, left and right swap and the alignment changes sign (the
///    vehicle's left is the track's right).
///  - a raised-cosine taper over `lead_in_m` at both ends of each segment: the vehicle starts at
///    rest in static equilibrium on level rails and meets no step. Results inside the lead-in
///    or lead-out are not scored, nor those in the `settle_m` after the lead-in, where the
///    lightly damped carbody bounce is still building up its response (CarbodySettling).
/// Between samples the engines see the band-limited signal (frf: the FFT's trigonometric
/// interpolation; time: a natural cubic spline, C2).
#include <optional>
#include <string>
#include <vector>

#include "trackwave/core/record.hpp"
#include "trackwave/dsp/bandpass.hpp"
#include "trackwave/vtsdm/response_model.hpp"
#include "trackwave/vtsdm/vehicle.hpp"

namespace trackwave::response {

/// The default response band: the run's resolvable range intersected with 1.5-200 m.
inline constexpr double kDefaultMinWavelengthM = 1.5;
inline constexpr double kDefaultMaxWavelengthM = 200.0;

/// The default lower band edge of the wheel-rail outputs (wheel load, unloading ratio, Q/P,
/// wheel lift, rail deflection): 3 m, where EN 13848-1's D1 range, the shortest wavelengths
/// track geometry inspection is specified and validated for, starts. Below it a recording car's
/// longitudinal level is its measurement noise floor rather than the track (0.1 mm rms of
/// white noise at 0.25 m is 5e-3 mm^2/(1/m), 3.3 times the TB/T 3352 level spectrum at 1.5 m
/// and 0.29 times it at 3 m), and the wheel-rail force, which weights the input by the
/// frequency squared, would be that noise (docs/model.md "Wheel-rail outputs"). The carbody
/// outputs keep the response band: they hardly see these wavelengths and must not change.
inline constexpr double kDefaultWheelMinWavelengthM = 3.0;

/// The track a measured input runs on unless a command is told otherwise, in every command that
/// runs the model over a recording (analyze --vehicle, simulate --input / --run): rigid rails,
/// the frf engine's, so that the same file with the same options gives the same section values
/// whichever command computes them. The flexible slab track is `--track flexible`.
inline constexpr const char* kDefaultMeasuredTrack = "rigid";

/// The wheel-rail forces are low-pass filtered at 20 Hz, as EN 14363 (and UIC 518) process the
/// measured vertical wheel force Q for its assessment: content above it is the wheel's local
/// response to single samples (a recording's noise floor), not the track's loading. On a spatial
/// input at speed v the filter is a wavelength, v / 20 Hz (4.9 m at 350 km/h, 3.5 m at 250 km/h),
/// applied as the wheel-rail band's lower edge: the model is linear in its input to first order,
/// so low-passing the input low-passes each wheel's force (docs/model.md "Wheel-rail outputs").
inline constexpr double kWheelForceLowpassHz = 20.0;
/// Q/P is then taken as a sliding mean over 2 m, as EN 14363's (Y/Q)_2m: a single sample never
/// makes a maximum. The mean is of the largest Q/P over the wheels at each sample, which is at
/// least the largest wheel's own mean (conservative).
inline constexpr double kQOverPSlidingMeanM = 2.0;

/// How the wheel-rail outputs are processed, for the outputs to state (JSON "wheel_processing").
inline constexpr const char* kWheelProcessing =
    "input band-passed to wheel_band_m (zero-phase Butterworth magnitude, order 8), its lower edge the largest of "
    "the run's resolved short end, 3 m and speed / 20 Hz (the wheel forces' 20 Hz low-pass of EN 14363, at the "
    "slowest section speed; a --response-band given is used as given); Q/P as its 2 m sliding mean (EN 14363 "
    "(Y/Q)2m)";

struct InputOptions {
  std::optional<dsp::Band> band;             ///< default: DefaultResponseBand(record)
  /// The band of the wheel-rail outputs; default: `band` if given (the user's band wins), else
  /// DefaultWheelBand(DefaultResponseBand(record)).
  std::optional<dsp::Band> wheel_band;
  /// The speed [m/s] that turns the wheel forces' kWheelForceLowpassHz into the wheel-rail band's
  /// lower edge (speed / 20 Hz, when above the band's own): the slowest section speed of a run
  /// (faster sections keep somewhat more than 20 Hz: conservative); unset: no such edge. Not
  /// applied when `band` or `wheel_band` is given: the user's band wins.
  std::optional<double> wheel_lowpass_speed_ms;
  std::optional<TravelDirection> travel;     ///< default: the record's own direction
  std::optional<double> lead_in_m;           ///< default: the band's longest wavelength
  int filter_order = 4;                      ///< as `filter`
  /// The wheel-rail input's own band-pass order (when it has its own band): 8, so that its lower
  /// edge acts as the wheel forces' low-pass and not as a slope that lets a recording's noise
  /// floor through (order 4 keeps 42 % of the amplitude at 1.2 times the cut-off frequency, order
  /// 8 keeps 21 %; on generated TB/T 3352 track with 0.1 mm of noise at 350 km/h the largest
  /// unloading rose 14 % through order 4 and less than 10 % through order 8).
  int wheel_filter_order = 8;
  /// Length after the lead-in whose results are not scored either: the carbody's build-up at
  /// the running speed (CarbodySettling x speed; set by the scoring, which knows the vehicle).
  double settle_m = 0;
};

/// How long the carbody takes to build up its response to a stationary track after the lead-in:
/// ln(1 / tolerance) time constants 1 / (zeta omega) of its slowest vertical mode (bounce or
/// pitch, from ModalAnalysis). The CRH380 bounce (0.92 Hz, damping ratio 0.038, time constant
/// 4.6 s) gives 10.5 s at 10 %: 1020 m at 350 km/h. The lateral carbody modes are damped by the
/// creep forces at speed and need no settling (test ResponseScoring.FirstScoredSection*).
inline constexpr double kSettleTolerance = 0.1;
struct CarbodySettling {
  double time_s = 0;
  std::string mode;  ///< the slowest mode's label
  double frequency_hz = 0, damping_ratio = 0;
};
CarbodySettling CarbodySettlingTime(const vtsdm::AssembledVehicle& vehicle, double tolerance = kSettleTolerance);

/// One segment prepared as model input.
struct PreparedSegment {
  std::size_t segment_index = 0;     ///< in the record
  double first_chainage_m = 0;       ///< chainage of input sample 0
  double direction = 1;              ///< +1: travel with the chainage, -1: against it
  double lead_in_m = 0;              ///< taper length at each end
  double settle_m = 0;               ///< not scored after the lead-in either (InputOptions::settle_m)
  vtsdm::RailInput input;            ///< in the travel frame, in the response band
  /// The same in the wheel-rail band; empty when that band is the response band (then the
  /// wheel-rail outputs come from `input` too).
  vtsdm::RailInput wheel_input;
  bool separate_wheel_input() const { return !wheel_input.left_m.empty(); }
  std::vector<unsigned char> bridged;  ///< 1 where a masked sample was bridged (any input channel)
  double ChainageAt(double u_m) const { return first_chainage_m + direction * u_m; }
  double length_m() const { return input.spacing_m * static_cast<double>(input.size() - 1); }
};

struct PreparedInput {
  dsp::Band band;        ///< the response band: the carbody outputs
  dsp::Band wheel_band;  ///< the wheel-rail outputs
  TravelDirection travel = TravelDirection::kIncreasing;
  bool has_lateral = false;
  std::vector<PreparedSegment> segments;
  std::vector<std::string> warnings;  ///< channels derived or missing, segments too short
};

/// The run's resolvable range (max(2 spacing, metadata wavelength_min_m) to min(longest
/// segment, metadata wavelength_max_m)) intersected with 1.5-200 m. Throws InputError when empty.
dsp::Band DefaultResponseBand(const TrackRecord& record);

/// The default wheel-rail band for a response band: its lower edge raised to
/// kDefaultWheelMinWavelengthM (the response band itself when its upper edge is not above that).
dsp::Band DefaultWheelBand(const dsp::Band& response_band);

/// The wheel-rail outputs (unloading ratio, Q/P, minimum wheel load, rail deflection, wheel
/// lift) of `wheel`, the engine's run over PreparedSegment::wheel_input, into `carbody`, its run
/// over the response band's input, whose carbody accelerations stay. A run that did not complete
/// makes the result's status its own (the carbody run's first).
void TakeWheelOutputs(vtsdm::ResponseSeries& carbody, vtsdm::ResponseSeries&& wheel);

/// The wheel-rail band with the wheel forces' 20 Hz low-pass at `speed_ms` as its lower edge
/// (kWheelForceLowpassHz): [max(band min, speed / 20 Hz), band max], the band itself when that
/// edge is not below the band's upper edge or the speed is not positive.
dsp::Band WheelForceBand(const dsp::Band& wheel_band, double speed_ms);

/// EN 14363's (Y/Q)_2m: the Q/P series replaced by its centred sliding mean over
/// kQOverPSlidingMeanM (on the series' grid of `spacing_m`; the ends average what there is).
/// Every engine's series passes through it before its maxima are taken.
void SmoothQOverP(vtsdm::ResponseSeries& series, double spacing_m);

/// Throws InputError when the record has no longitudinal level, ConfigError on a bad band.
PreparedInput PrepareInput(const TrackRecord& record, const InputOptions& options = {});

/// "increasing" / "decreasing"; throws ConfigError otherwise.
TravelDirection ParseTravel(const std::string& text);

}  // namespace trackwave::response
