// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/vtsdm/vehicle.hpp"

#include <fmt/format.h>

#include <cmath>

#include "trackwave/core/error.hpp"

namespace trackwave::vtsdm {

double VehicleParameters::HertzConstant() const {
  // Zhai, Vehicle-Track Coupled Dynamics (2020), eq. 2.49, worn (LM-type) tread.
  return hertz_constant > 0 ? hertz_constant : 4.57e-8 * std::pow(wheel_radius_m, -0.149);
}

std::string VehicleParameters::Validate() const {
  // Zero is refused where the model would be singular (a mass matrix with a zero on its
  // diagonal, a body without support in some direction) and accepted for every spring and
  // damper that a vehicle can lack (docs/model.md, "Zero values").
  const char* kMassless = "a zero mass or inertia makes the mass matrix singular";
  const struct {
    const char* name;
    double value;
    const char* why;
  } required[] = {
      {"carbody.mass_kg", carbody.mass_kg, kMassless},
      {"carbody.roll_inertia_kgm2", carbody.roll_inertia_kgm2, kMassless},
      {"carbody.pitch_inertia_kgm2", carbody.pitch_inertia_kgm2, kMassless},
      {"carbody.yaw_inertia_kgm2", carbody.yaw_inertia_kgm2, kMassless},
      {"bogie.mass_kg", bogie.mass_kg, kMassless},
      {"bogie.roll_inertia_kgm2", bogie.roll_inertia_kgm2, kMassless},
      {"bogie.pitch_inertia_kgm2", bogie.pitch_inertia_kgm2, kMassless},
      {"bogie.yaw_inertia_kgm2", bogie.yaw_inertia_kgm2, kMassless},
      {"wheelset.mass_kg", wheelset.mass_kg, kMassless},
      {"wheelset.roll_inertia_kgm2", wheelset.roll_inertia_kgm2, kMassless},
      {"wheelset.yaw_inertia_kgm2", wheelset.yaw_inertia_kgm2, kMassless},
      {"wheelset.radius_m", wheel_radius_m, "the creep forces divide by the wheel radius"},
      {"primary.vertical_stiffness_mn_per_m", primary.vertical_stiffness_n_per_m,
       "the bogies would have no vertical support (singular stiffness)"},
      {"primary.lateral_stiffness_mn_per_m", primary.lateral_stiffness_n_per_m,
       "the bogies would have no lateral support (singular stiffness)"},
      {"secondary.vertical_stiffness_mn_per_m", secondary.vertical_stiffness_n_per_m,
       "the carbody would have no vertical support (singular stiffness)"},
      {"secondary.lateral_stiffness_mn_per_m", secondary.lateral_stiffness_n_per_m,
       "the carbody would have no lateral support (singular stiffness)"},
      {"geometry.primary_half_spacing_m", primary_half_spacing_m,
       "both primary springs on the centreline leave the bogie without roll support"},
      {"geometry.secondary_half_spacing_m", secondary_half_spacing_m,
       "both air springs on the centreline leave the carbody without roll support"},
      {"geometry.bogie_spacing_m", bogie_spacing_m, "the carbody would have no pitch support"},
      {"geometry.wheelset_spacing_m", wheelset_spacing_m, "the bogies would have no pitch support"},
      {"contact.half_spacing_m", contact_half_spacing_m, "the wheelsets would have no roll support"},
      {"contact.flange_clearance_m", flange_clearance_m,
       "a wheelset without lateral play would have its flange on the rail, which the model does not have"},
  };
  for (const auto& r : required)
    if (!(r.value > 0) || !std::isfinite(r.value))
      return fmt::format("{} = {}: expected a positive number ({})", r.name, r.value, r.why);
  if (!(equivalent_conicity > 0 && equivalent_conicity < 1))
    return fmt::format("contact.equivalent_conicity = {}: expected 0 < conicity < 1 (at zero conicity nothing steers "
                       "the wheelsets back to the track centre and the vehicle's lateral position is undetermined)",
                       equivalent_conicity);
  if (!(rail_crown_radius_m > 0))
    return fmt::format("contact.rail_crown_radius_m = {}: expected > 0 (the Hertz contact ellipse needs it)",
                       rail_crown_radius_m);
  if (wheelset_spacing_m >= bogie_spacing_m)
    return fmt::format("geometry.wheelset_spacing_m = {}: expected less than bogie_spacing_m = {}", wheelset_spacing_m,
                       bogie_spacing_m);
  return {};
}

}  // namespace trackwave::vtsdm
