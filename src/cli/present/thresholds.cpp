// SPDX-License-Identifier: GPL-3.0-or-later
#include "present/thresholds.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "present/csv.hpp"
#include "present/json.hpp"
#include "present/numbers.hpp"
#include "present/table.hpp"
#include "trackwave/core/units.hpp"

namespace trackwave::cli {

namespace {

using units::MsToKmh;
using units::MToMm;
using Row = vtsdm::ThresholdRowResult;
using present::Fixed;
using present::Format;
using present::Shortest;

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
  present::PrintJson(ctx.out, j);
}

void PresentCsvRows(const std::string& title, const std::vector<Row>& rows, bool monotone, std::ostream& out) {
  present::CsvWriter csv(out);
  csv.Comment(title);
  std::vector<std::string> header{"speed_kmh", "sensitive_wavelength_m", "a_max_ms2", "linear_factor_ms2_per_mm",
                                  "management_amplitude_mm", "management_amplitude_rounded_mm",
                                  "sensitive_wavelength_continuous_m"};
  if (monotone) header.push_back("management_amplitude_monotone_mm");
  for (const char* h : {"sensitive_wavelength_grid_m", "management_amplitude_grid_mm", "management_amplitude_continuous_mm"})
    header.push_back(h);
  csv.Row(header);
  for (const auto& r : rows) {
    std::vector<std::string> f{Shortest(MsToKmh(r.speed_ms)), Shortest(r.sensitive_wavelength_m), Fixed(r.a_max_ms2, 4),
                               Fixed(r.linear_factor_per_s2 * 1e-3, 5), Fixed(MToMm(r.management_amplitude_m), 3),
                               Shortest(MToMm(r.management_amplitude_rounded_m)),
                               Shortest(r.sensitive_wavelength_continuous_m)};
    if (monotone) f.push_back(Shortest(MToMm(r.management_amplitude_monotone_m)));
    f.push_back(Shortest(r.sensitive_wavelength_grid_m));
    f.push_back(Fixed(MToMm(r.management_amplitude_grid_m), 3));
    f.push_back(Fixed(MToMm(r.management_amplitude_continuous_m), 3));
    csv.Row(f);
  }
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

// Columns right-aligned to their widest cell (present::Table, as `runs` and `sections`).
void PresentTableRows(const std::string& title, const std::vector<Row>& rows, bool monotone, std::ostream& out) {
  const auto columns = Columns(monotone);
  std::vector<present::Column> headings;
  for (const auto* c : columns) headings.push_back({c->table, present::Align::kRight, 0, true});
  present::Table table(headings);
  for (const auto& r : rows) {
    std::vector<std::string> cells;
    for (const auto* c : columns) cells.push_back(c->cell(r));
    table.AddRow(cells);
  }
  out << title << "\n";
  table.Print(out);
}

void PresentRows(Format format, const std::string& title, const std::vector<Row>& rows, bool monotone,
                 std::ostream& out) {
  if (format == Format::kCsv) PresentCsvRows(title, rows, monotone, out);
  else if (format == Format::kMarkdown) PresentMarkdownRows(title, rows, monotone, out);
  else PresentTableRows(title, rows, monotone, out);
}

}  // namespace

void PresentThresholds(const app::ThresholdTables& tables, const ThresholdReport& report, const Context& ctx) {
  const auto& t = report.options;
  if (t.format == Format::kJson) return PresentJson(tables, report, ctx);
  const std::string note = t.format == Format::kCsv ? "# " : "";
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
    if (t.format != Format::kCsv) ctx.out << "\n";
  }
  if (!tables.envelope.empty())
    PresentRows(t.format, "envelope: longest sensitive wavelength, smallest amplitude", tables.envelope, t.monotone, ctx.out);
}

}  // namespace trackwave::cli
