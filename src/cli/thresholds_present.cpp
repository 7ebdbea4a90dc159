// SPDX-License-Identifier: GPL-3.0-or-later
#include "thresholds_present.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "trackwave/core/units.hpp"

namespace trackwave::cli {

namespace {

using units::MsToKmh;
using units::MToMm;
using Row = vtsdm::ThresholdRowResult;

void PresentJson(const app::ThresholdTables& tables, const ThresholdReport& report, const Context& ctx) {
  const bool monotone = report.options.monotone;
  for (const auto& r : tables.results)
    for (const auto& w : r.warnings) ctx.Info(fmt::format("warning: {}: {}", r.vehicle, w));
  nlohmann::json j = app::ThresholdResultJson(tables.results.front(), monotone);
  j["grids"] = report.grids;
  j["inputs"] = report.inputs;
  if (tables.results.size() > 1) {
    nlohmann::json all = nlohmann::json::array(), env = nlohmann::json::array();
    for (const auto& r : tables.results) all.push_back(app::ThresholdResultJson(r, monotone));
    for (const auto& r : tables.envelope) env.push_back(app::ThresholdRowJson(r, monotone));
    j["vehicles"] = all;
    j["envelope"] = env;
  }
  ctx.out << j.dump(2) << "\n";
}

void PresentCsvRows(const std::string& title, const std::vector<Row>& rows, bool monotone, std::ostream& out) {
  out << "# " << title << "\nspeed_kmh,sensitive_wavelength_m,a_max_ms2,linear_factor_ms2_per_mm,"
      << "management_amplitude_mm,management_amplitude_rounded_mm,sensitive_wavelength_continuous_m"
      << (monotone ? ",management_amplitude_monotone_mm" : "")
      << ",sensitive_wavelength_grid_m,management_amplitude_grid_mm,management_amplitude_continuous_mm\n";
  for (const auto& r : rows)
    out << fmt::format("{:g},{:g},{:.4f},{:.5f},{:.3f},{:g},{:g}", MsToKmh(r.speed_ms), r.sensitive_wavelength_m,
                       r.a_max_ms2, r.linear_factor_per_s2 * 1e-3, MToMm(r.management_amplitude_m),
                       MToMm(r.management_amplitude_rounded_m), r.sensitive_wavelength_continuous_m)
        << (monotone ? fmt::format(",{:g}", MToMm(r.management_amplitude_monotone_m)) : "")
        << fmt::format(",{:g},{:.3f},{:.3f}", r.sensitive_wavelength_grid_m, MToMm(r.management_amplitude_grid_m),
                       MToMm(r.management_amplitude_continuous_m))
        << "\n";
}

// The columns Markdown and the table share: a heading for each and the cell of a row.
struct Column {
  const char* markdown;
  const char* table;
  std::string (*cell)(const Row&);
};
const Column kColumns[] = {
    {"speed (km/h)", "speed_kmh", [](const Row& r) { return fmt::format("{:g}", MsToKmh(r.speed_ms)); }},
    {"sensitive wavelength (m)", "wavelength_m", [](const Row& r) { return fmt::format("{:g}", r.sensitive_wavelength_m); }},
    {"refined (m)", "refined_m", [](const Row& r) { return fmt::format("{:g}", r.sensitive_wavelength_continuous_m); }},
    {"a_max (m/s²)", "a_max_ms2", [](const Row& r) { return fmt::format("{:.3f}", r.a_max_ms2); }},
    {"k (m/s² per mm)", "k_ms2_per_mm", [](const Row& r) { return fmt::format("{:.4f}", r.linear_factor_per_s2 * 1e-3); }},
    {"[a]/k (mm)", "a_over_k_mm", [](const Row& r) { return fmt::format("{:.2f}", MToMm(r.management_amplitude_m)); }},
    {"management amplitude (mm)", "amplitude_mm",
     [](const Row& r) { return fmt::format("{:g}", MToMm(r.management_amplitude_rounded_m)); }},
    {"monotone (mm)", "monotone_mm", [](const Row& r) { return fmt::format("{:g}", MToMm(r.management_amplitude_monotone_m)); }},
    {"grid λ (m)", "grid_wavelength_m", [](const Row& r) { return fmt::format("{:g}", r.sensitive_wavelength_grid_m); }},
    {"[a]/k at grid (mm)", "a_over_k_grid_mm",
     [](const Row& r) { return fmt::format("{:.2f}", MToMm(r.management_amplitude_grid_m)); }},
    {"[a]/k at peak (mm)", "a_over_k_peak_mm",
     [](const Row& r) { return fmt::format("{:.2f}", MToMm(r.management_amplitude_continuous_m)); }},
};
constexpr std::size_t kMonotoneColumn = 7;

std::vector<const Column*> Columns(bool monotone) {
  std::vector<const Column*> out;
  for (std::size_t i = 0; i < std::size(kColumns); ++i)
    if (i != kMonotoneColumn || monotone) out.push_back(&kColumns[i]);
  return out;
}

void PresentMarkdownRows(const std::string& title, const std::vector<Row>& rows, bool monotone, std::ostream& out) {
  const auto columns = Columns(monotone);
  out << "### " << title << "\n\n|";
  for (const auto* c : columns) out << " " << c->markdown << " |";
  out << "\n|";
  for (std::size_t i = 0; i < columns.size(); ++i) out << "---|";
  out << "\n";
  for (const auto& r : rows) {
    out << "|";
    for (const auto* c : columns) out << " " << c->cell(r) << " |";
    out << "\n";
  }
  out << "\n";
}

// Columns right-aligned to their widest cell, two spaces apart (as `runs` and `sections`).
void PresentTableRows(const std::string& title, const std::vector<Row>& rows, bool monotone, std::ostream& out) {
  const auto columns = Columns(monotone);
  std::vector<std::vector<std::string>> cells(1);
  for (const auto* c : columns) cells[0].push_back(c->table);
  for (const auto& r : rows) {
    cells.emplace_back();
    for (const auto* c : columns) cells.back().push_back(c->cell(r));
  }
  std::vector<std::size_t> width(columns.size(), 0);
  for (const auto& line : cells)
    for (std::size_t i = 0; i < line.size(); ++i) width[i] = std::max(width[i], line[i].size());
  out << title << "\n";
  for (const auto& line : cells) {
    for (std::size_t i = 0; i < line.size(); ++i) out << fmt::format("{}{:>{}}", i ? "  " : "", line[i], width[i]);
    out << "\n";
  }
}

void PresentRows(const std::string& format, const std::string& title, const std::vector<Row>& rows, bool monotone,
                 std::ostream& out) {
  if (format == "csv") PresentCsvRows(title, rows, monotone, out);
  else if (format == "markdown") PresentMarkdownRows(title, rows, monotone, out);
  else PresentTableRows(title, rows, monotone, out);
}

}  // namespace

void PresentThresholds(const app::ThresholdTables& tables, const ThresholdReport& report, const Context& ctx) {
  const auto& t = report.options;
  if (t.format == "json") return PresentJson(tables, report, ctx);
  const std::string note = t.format == "csv" ? "# " : "";
  for (const auto& r : tables.results) {
    PresentRows(t.format,
                fmt::format("{} ({} protocol, {} search, {} rounding to {:g} mm, [a] = {:g} m/s²)", r.vehicle, t.protocol,
                            t.search, t.rounding, t.round_mm, t.thresholds.allowable_acc_ms2),
                r.rows, t.monotone, ctx.out);
    const auto& g = r.regression;
    ctx.out << fmt::format("{}regression: a_max = {:.5f} lambda_s (R² {:.3f}); k = {:.6f} v' + {:.4f} (R² {:.3f})\n", note,
                           g.a_max_per_wavelength, g.a_max_r2, g.k_slope * 1e-3 / units::kKmhPerMetresPerSecond,
                           g.k_intercept * 1e-3, g.k_r2);
    for (const auto& w : r.warnings) ctx.out << note << "warning: " << w << "\n";
    if (t.format != "csv") ctx.out << "\n";
  }
  if (!tables.envelope.empty())
    PresentRows(t.format, "envelope: longest sensitive wavelength, smallest amplitude", tables.envelope, t.monotone, ctx.out);
}

}  // namespace trackwave::cli
