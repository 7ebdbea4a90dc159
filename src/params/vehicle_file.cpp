// SPDX-License-Identifier: GPL-3.0-or-later
#include <fmt/format.h>

#include "schema.hpp"
#include "trackwave/params/parameter_files.hpp"

namespace trackwave::params {

namespace {

using vtsdm::VehicleParameters;
using V = VehicleParameters;
using detail::Need;
constexpr double kMega = 1e6, kKilo = 1e3;
constexpr Need kReq = Need::kRequired, kOpt = Need::kOptional;

// Every key of a vehicle file, in file order (docs/model.md, "Vehicle file").
const std::vector<detail::Field<V>>& VehicleSchema() {
  static const std::vector<detail::Field<V>> schema = [] {
    std::vector<detail::Field<V>> s;
    s.push_back(detail::Text<V>("", "name", [](V& p) -> std::string& { return p.name; }));
    for (const char* section : {"carbody", "bogie", "wheelset"}) {
      auto body = [section](V& p) -> vtsdm::BodyInertia& {
        return std::string(section) == "carbody" ? p.carbody : std::string(section) == "bogie" ? p.bogie : p.wheelset;
      };
      s.push_back(detail::Number<V>(section, "mass_kg", 1, kReq, [body](V& p) -> double& { return body(p).mass_kg; }));
      s.push_back(detail::Number<V>(section, "roll_inertia_kgm2", 1, kReq,
                                    [body](V& p) -> double& { return body(p).roll_inertia_kgm2; }));
      if (std::string(section) != "wheelset")
        s.push_back(detail::Number<V>(section, "pitch_inertia_kgm2", 1, kReq,
                                      [body](V& p) -> double& { return body(p).pitch_inertia_kgm2; }));
      s.push_back(detail::Number<V>(section, "yaw_inertia_kgm2", 1, kReq,
                                    [body](V& p) -> double& { return body(p).yaw_inertia_kgm2; }));
    }
    s.push_back(detail::Number<V>("wheelset", "radius_m", 1, kReq, [](V& p) -> double& { return p.wheel_radius_m; }));
    for (const char* section : {"primary", "secondary"}) {
      auto el = [section](V& p) -> vtsdm::SpringDamper& { return std::string(section) == "primary" ? p.primary : p.secondary; };
      s.push_back(detail::Number<V>(section, "vertical_stiffness_mn_per_m", kMega, kReq,
                                    [el](V& p) -> double& { return el(p).vertical_stiffness_n_per_m; }));
      s.push_back(detail::Number<V>(section, "lateral_stiffness_mn_per_m", kMega, kReq,
                                    [el](V& p) -> double& { return el(p).lateral_stiffness_n_per_m; }));
      s.push_back(detail::Number<V>(section, "longitudinal_stiffness_mn_per_m", kMega, kReq,
                                    [el](V& p) -> double& { return el(p).longitudinal_stiffness_n_per_m; }));
      s.push_back(detail::Number<V>(section, "vertical_damping_kns_per_m", kKilo, kReq,
                                    [el](V& p) -> double& { return el(p).vertical_damping_ns_per_m; }));
      s.push_back(detail::Number<V>(section, "lateral_damping_kns_per_m", kKilo, kReq,
                                    [el](V& p) -> double& { return el(p).lateral_damping_ns_per_m; }));
      s.push_back(detail::Number<V>(section, "longitudinal_damping_kns_per_m", kKilo, kOpt,
                                    [el](V& p) -> double& { return el(p).longitudinal_damping_ns_per_m; }));
    }
    s.push_back(detail::Number<V>("secondary", "yaw_damper_kns_per_m", kKilo, kReq,
                                  [](V& p) -> double& { return p.yaw_damper_ns_per_m; }));
    s.push_back(detail::Number<V>("secondary", "yaw_damper_half_spacing_m", 1, kReq,
                                  [](V& p) -> double& { return p.yaw_damper_half_spacing_m; }));
    s.push_back(detail::Number<V>("secondary", "anti_roll_mnm_per_rad", kMega, kReq,
                                  [](V& p) -> double& { return p.anti_roll_stiffness_nm_per_rad; }));
    const std::pair<const char*, double V::*> geometry[] = {
        {"primary_half_spacing_m", &V::primary_half_spacing_m},
        {"secondary_half_spacing_m", &V::secondary_half_spacing_m},
        {"carbody_cg_above_secondary_m", &V::carbody_cg_above_secondary_m},
        {"secondary_above_bogie_cg_m", &V::secondary_above_bogie_cg_m},
        {"bogie_cg_above_primary_m", &V::bogie_cg_above_primary_m},
        {"bogie_spacing_m", &V::bogie_spacing_m},
        {"wheelset_spacing_m", &V::wheelset_spacing_m}};
    for (auto [key, member] : geometry)
      s.push_back(detail::Number<V>("geometry", key, 1, kReq, [member = member](V& p) -> double& { return p.*member; }));
    const std::pair<const char*, double V::*> contact[] = {
        {"half_spacing_m", &V::contact_half_spacing_m},
        {"hertz_constant_m_per_n23", &V::hertz_constant},
        {"equivalent_conicity", &V::equivalent_conicity},
        {"rail_crown_radius_m", &V::rail_crown_radius_m},
        {"wheel_transverse_radius_m", &V::wheel_transverse_radius_m},
        {"flange_clearance_m", &V::flange_clearance_m}};
    for (auto [key, member] : contact)
      s.push_back(detail::Number<V>("contact", key, 1, kOpt, [member = member](V& p) -> double& { return p.*member; }));
    s.push_back(detail::Flag<V>("model", "longitudinal_elements_in_pitch",
                                [](V& p) -> bool& { return p.longitudinal_elements_in_pitch; }));
    return s;
  }();
  return schema;
}

}  // namespace

VehicleParameters ParseVehicleToml(const std::string& text, const std::string& origin) {
  const toml::table root = detail::ParseTomlText(text, origin);
  detail::RefuseUnknownKeys(root, origin, VehicleSchema());
  VehicleParameters p;
  p.name = "unnamed vehicle";
  detail::ReadFields(root, origin, VehicleSchema(), p);
  p.source = origin;
  if (auto why = p.Validate(); !why.empty()) throw ConfigError(origin + ": " + why);
  return p;
}

nlohmann::json EffectiveVehicle(const VehicleParameters& vehicle) {
  nlohmann::json j = detail::Effective(VehicleSchema(), vehicle);
  // The Hertz constant as used (0 in a file means "from the wheel radius").
  j["contact"]["hertz_constant_m_per_n23"] = vehicle.HertzConstant();
  return j;
}

LoadedVehicle LoadVehicleFile(const std::string& path) {
  return detail::LoadFile<VehicleParameters>(path, "vehicle", ParseVehicleToml);
}

}  // namespace trackwave::params
