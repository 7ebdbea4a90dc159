// SPDX-License-Identifier: GPL-3.0-or-later
#include "present/findings.hpp"

#include <fmt/format.h>

#include <cmath>

#include "trackwave/core/numbers.hpp"
#include "trackwave/core/units.hpp"

namespace trackwave::cli::present {

nlohmann::json FindingJson(const scoring::Finding& f) {
  if (f.kind == "response")  // value and limit are accelerations
    return {{"kind", f.kind},          {"channel", Info(f.channel).name}, {"band", f.band},
            {"section_start_m", f.section_start_m}, {"section_end_m", f.section_end_m}, {"chainage_m", f.chainage_m},
            {"value_ms2", f.value_m},  {"limit_ms2", f.limit_m},       {"ratio", f.ratio},
            {"severity", f.severity},  {"severity_name", scoring::SeverityName(f.severity)},
            {"speed_kmh", units::MsToKmh(f.speed_ms)}, {"description", f.description}};
  nlohmann::json j{{"kind", f.kind},
                   {"channel", Info(f.channel).name},
                   {"band", f.band},
                   {"section_start_m", f.section_start_m},
                   {"section_end_m", f.section_end_m},
                   {"chainage_m", f.chainage_m},
                   {"value_mm", units::MToMm(f.value_m)},
                   {"limit_mm", units::MToMm(f.limit_m)},
                   {"ratio", f.ratio},
                   {"severity", f.severity},
                   {"severity_name", scoring::SeverityName(f.severity)},
                   {"speed_kmh", units::MsToKmh(f.speed_ms)},
                   {"description", f.description}};
  j["sensitive_wavelength_m"] = std::isnan(f.sensitive_wavelength_m) ? nlohmann::json() : nlohmann::json(f.sensitive_wavelength_m);
  return j;
}

std::string FindingLine(const scoring::Finding& f) {
  if (f.kind == "response")
    return fmt::format("  {:>6} {:<15} {:<9} {:>10.2f} m  {:>6} m/s2  allowable {} m/s2  ratio {:>4.2f}  {:.0f} km/h  {}",
                       scoring::SeverityName(f.severity), f.kind, Info(f.channel).name, f.chainage_m,
                       Significant(f.value_m), Significant(f.limit_m), f.ratio, units::MsToKmh(f.speed_ms), f.band);
  return fmt::format("  {:>6} {:<15} {:<9} {:>10.2f} m  {:>7.2f} mm  limit {:>5.2f} mm  ratio {:>4.2f}  {:.0f} km/h  {}",
                     scoring::SeverityName(f.severity), f.kind, Info(f.channel).name, f.chainage_m,
                     units::MToMm(f.value_m), units::MToMm(f.limit_m), f.ratio, units::MsToKmh(f.speed_ms), f.band);
}

}  // namespace trackwave::cli::present
