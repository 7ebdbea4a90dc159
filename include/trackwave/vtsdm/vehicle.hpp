// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Parameters of a 4-axle vehicle (carbody, two bogies, four wheelsets), SI throughout. Read
/// from a vehicle file (TOML with units in the keys; docs/model.md, sample_data/vehicles/).
/// Stiffness and damping are per spring or damper: one each side of each wheelset (primary),
/// one each side of each bogie (secondary), as the reference paper's 0.92 Hz requires.
#include <string>

namespace trackwave::vtsdm {

struct BodyInertia {
  double mass_kg = 0;
  double roll_inertia_kgm2 = 0;   ///< about x (longitudinal)
  double pitch_inertia_kgm2 = 0;  ///< about y (lateral); unused for wheelsets
  double yaw_inertia_kgm2 = 0;    ///< about z (vertical)
};

/// One spring-damper element, per unit (per side).
struct SpringDamper {
  double longitudinal_stiffness_n_per_m = 0;
  double lateral_stiffness_n_per_m = 0;
  double vertical_stiffness_n_per_m = 0;
  double longitudinal_damping_ns_per_m = 0;
  double lateral_damping_ns_per_m = 0;
  double vertical_damping_ns_per_m = 0;
};

struct VehicleParameters {
  std::string name;
  BodyInertia carbody;
  BodyInertia bogie;
  BodyInertia wheelset;
  SpringDamper primary;    ///< per axle box spring, 2 per wheelset
  SpringDamper secondary;  ///< per air spring, 2 per bogie
  double yaw_damper_ns_per_m = 0;           ///< per damper, 2 per bogie, longitudinal
  double yaw_damper_half_spacing_m = 0;     ///< lateral half distance between yaw dampers
  double anti_roll_stiffness_nm_per_rad = 0;  ///< per bogie, carbody roll relative to bogie roll
  double primary_half_spacing_m = 0;    ///< d1
  double secondary_half_spacing_m = 0;  ///< d2
  double carbody_cg_above_secondary_m = 0;  ///< h1
  double secondary_above_bogie_cg_m = 0;    ///< h2
  double bogie_cg_above_primary_m = 0;      ///< h3
  double bogie_spacing_m = 0;     ///< d_b, between bogie centres
  double wheelset_spacing_m = 0;  ///< d_w, wheelbase of a bogie
  double wheel_radius_m = 0;      ///< R_w
  double contact_half_spacing_m = 0.7465;  ///< lateral half distance of the contact points
  /// Hertz constant G in delta = G P^(2/3) [m/N^(2/3)]; 0 = from the wheel radius by Zhai's
  /// formula for a worn tread, G = 4.57e-8 R^-0.149.
  double hertz_constant = 0;
  // Tangential contact (Kalker's linear theory) and contact geometry.
  double equivalent_conicity = 0.05;     ///< LMA on CHN60 at 1/40 cant (DEFAULT, docs/model.md)
  double rail_crown_radius_m = 0.3;      ///< CHN60 rail head crown radius R300
  double wheel_transverse_radius_m = 0;  ///< 0 = conical tread (no lateral curvature)
  /// Lateral play of a centred wheelset before a flange touches a rail: (track gauge - wheelset
  /// gauge) / 2. The model has no flange contact, so a run in which a wheelset moves further
  /// than this relative to the track is outside the model (status "outside_model"). DEFAULT:
  /// (1435 - (1353 + 2 x 32)) / 2 = 9 mm, the LMA wheelset (back to back 1353 mm, flange 32 mm)
  /// on 1435 mm gauge (docs/model.md, "Range of validity").
  double flange_clearance_m = 0.009;
  double steel_youngs_modulus_pa = 2.06e11;
  double steel_poisson = 0.25;           ///< Kalker's table used is for nu = 0.25
  /// The model has no longitudinal degrees of freedom. true: the bodies are held
  /// longitudinally, so a longitudinal spring or damper at a height offset (primary and
  /// secondary longitudinal, yaw dampers) also resists pitch; false: longitudinal elements act
  /// in yaw only. A modelling decision (docs/model.md, "Longitudinal elements and pitch").
  bool longitudinal_elements_in_pitch = true;
  std::string source;  ///< where the file came from

  /// Empty when every value is physical; otherwise names the first bad field and value.
  std::string Validate() const;
  double HertzConstant() const;
  double TotalMassKg() const { return carbody.mass_kg + 2 * bogie.mass_kg + 4 * wheelset.mass_kg; }
};

}  // namespace trackwave::vtsdm
