// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/vtsdm/vehicle.hpp"

#include <fmt/format.h>

#include <cmath>

#include "toml_reader.hpp"
#include "trackwave/core/error.hpp"

namespace trackwave::vtsdm {

namespace {

using detail::TomlReader;

constexpr double kMega = 1e6, kKilo = 1e3;

}  // namespace

double VehicleParameters::HertzConstant() const {
  // Zhai, Vehicle-Track Coupled Dynamics (2020), eq. 2.49, worn (LM-type) tread.
  return hertz_constant > 0 ? hertz_constant : 4.57e-8 * std::pow(wheel_radius_m, -0.149);
}

std::string VehicleParameters::Validate() const {
  auto positive = [](double v) { return v > 0 && std::isfinite(v); };
  const struct {
    const char* name;
    double value;
  } required[] = {
      {"carbody.mass_kg", carbody.mass_kg},
      {"carbody.roll_inertia_kgm2", carbody.roll_inertia_kgm2},
      {"carbody.pitch_inertia_kgm2", carbody.pitch_inertia_kgm2},
      {"carbody.yaw_inertia_kgm2", carbody.yaw_inertia_kgm2},
      {"bogie.mass_kg", bogie.mass_kg},
      {"bogie.roll_inertia_kgm2", bogie.roll_inertia_kgm2},
      {"bogie.pitch_inertia_kgm2", bogie.pitch_inertia_kgm2},
      {"bogie.yaw_inertia_kgm2", bogie.yaw_inertia_kgm2},
      {"wheelset.mass_kg", wheelset.mass_kg},
      {"wheelset.roll_inertia_kgm2", wheelset.roll_inertia_kgm2},
      {"wheelset.yaw_inertia_kgm2", wheelset.yaw_inertia_kgm2},
      {"wheelset.radius_m", wheel_radius_m},
      {"primary.vertical_stiffness_mn_per_m", primary.vertical_stiffness_n_per_m},
      {"primary.lateral_stiffness_mn_per_m", primary.lateral_stiffness_n_per_m},
      {"primary.longitudinal_stiffness_mn_per_m", primary.longitudinal_stiffness_n_per_m},
      {"secondary.vertical_stiffness_mn_per_m", secondary.vertical_stiffness_n_per_m},
      {"secondary.lateral_stiffness_mn_per_m", secondary.lateral_stiffness_n_per_m},
      {"geometry.primary_half_spacing_m", primary_half_spacing_m},
      {"geometry.secondary_half_spacing_m", secondary_half_spacing_m},
      {"geometry.bogie_spacing_m", bogie_spacing_m},
      {"geometry.wheelset_spacing_m", wheelset_spacing_m},
      {"contact.half_spacing_m", contact_half_spacing_m},
  };
  for (const auto& r : required)
    if (!positive(r.value)) return fmt::format("{} = {}: expected a positive number", r.name, r.value);
  if (!(equivalent_conicity > 0 && equivalent_conicity < 1))
    return fmt::format("contact.equivalent_conicity = {}: expected 0 < conicity < 1", equivalent_conicity);
  if (!(rail_crown_radius_m > 0)) return fmt::format("contact.rail_crown_radius_m = {}: expected > 0", rail_crown_radius_m);
  if (wheelset_spacing_m >= bogie_spacing_m)
    return fmt::format("geometry.wheelset_spacing_m = {}: expected less than bogie_spacing_m = {}", wheelset_spacing_m,
                       bogie_spacing_m);
  return {};
}

VehicleParameters ParseVehicleToml(const std::string& text, const std::string& origin) {
  const toml::table root = detail::ParseTomlFile(text, origin);
  VehicleParameters p;
  p.source = origin;
  p.name = root["name"].value_or(std::string("unnamed vehicle"));
  const TomlReader r(root, origin);
  for (auto [section, body] : {std::pair{"carbody", &p.carbody}, {"bogie", &p.bogie}, {"wheelset", &p.wheelset}}) {
    r.Number(section, "mass_kg", 1.0, body->mass_kg);
    r.Number(section, "roll_inertia_kgm2", 1.0, body->roll_inertia_kgm2);
    r.Number(section, "pitch_inertia_kgm2", 1.0, body->pitch_inertia_kgm2, std::string(section) != "wheelset");
    r.Number(section, "yaw_inertia_kgm2", 1.0, body->yaw_inertia_kgm2);
  }
  r.Number("wheelset", "radius_m", 1.0, p.wheel_radius_m);
  for (auto [section, s] : {std::pair{"primary", &p.primary}, {"secondary", &p.secondary}}) {
    r.Number(section, "vertical_stiffness_mn_per_m", kMega, s->vertical_stiffness_n_per_m);
    r.Number(section, "lateral_stiffness_mn_per_m", kMega, s->lateral_stiffness_n_per_m);
    r.Number(section, "longitudinal_stiffness_mn_per_m", kMega, s->longitudinal_stiffness_n_per_m);
    r.Number(section, "vertical_damping_kns_per_m", kKilo, s->vertical_damping_ns_per_m);
    r.Number(section, "lateral_damping_kns_per_m", kKilo, s->lateral_damping_ns_per_m);
    r.Number(section, "longitudinal_damping_kns_per_m", kKilo, s->longitudinal_damping_ns_per_m, false);
  }
  r.Number("secondary", "yaw_damper_kns_per_m", kKilo, p.yaw_damper_ns_per_m);
  r.Number("secondary", "yaw_damper_half_spacing_m", 1.0, p.yaw_damper_half_spacing_m);
  r.Number("secondary", "anti_roll_mnm_per_rad", kMega, p.anti_roll_stiffness_nm_per_rad);
  r.Number("geometry", "primary_half_spacing_m", 1.0, p.primary_half_spacing_m);
  r.Number("geometry", "secondary_half_spacing_m", 1.0, p.secondary_half_spacing_m);
  r.Number("geometry", "carbody_cg_above_secondary_m", 1.0, p.carbody_cg_above_secondary_m);
  r.Number("geometry", "secondary_above_bogie_cg_m", 1.0, p.secondary_above_bogie_cg_m);
  r.Number("geometry", "bogie_cg_above_primary_m", 1.0, p.bogie_cg_above_primary_m);
  r.Number("geometry", "bogie_spacing_m", 1.0, p.bogie_spacing_m);
  r.Number("geometry", "wheelset_spacing_m", 1.0, p.wheelset_spacing_m);
  r.Number("contact", "half_spacing_m", 1.0, p.contact_half_spacing_m, false);
  r.Number("contact", "hertz_constant_m_per_n23", 1.0, p.hertz_constant, false);
  r.Number("contact", "equivalent_conicity", 1.0, p.equivalent_conicity, false);
  r.Number("contact", "rail_crown_radius_m", 1.0, p.rail_crown_radius_m, false);
  r.Number("contact", "wheel_transverse_radius_m", 1.0, p.wheel_transverse_radius_m, false);
  if (auto why = p.Validate(); !why.empty()) throw ConfigError(origin + ": " + why);
  return p;
}

}  // namespace trackwave::vtsdm
