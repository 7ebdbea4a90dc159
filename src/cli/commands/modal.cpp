// SPDX-License-Identifier: GPL-3.0-or-later
// trackwave modal: the natural frequencies, damping ratios and mode labels of a vehicle.
#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "commands/vtsdm.hpp"
#include "common.hpp"
#include "options/vehicle_track.hpp"
#include "present/json.hpp"
#include "trackwave/vtsdm/modal.hpp"

namespace trackwave::cli {

namespace {

void PresentModes(const params::LoadedVehicle& vehicle, const std::vector<vtsdm::Mode>& modes, present::Format format,
                  std::ostream& out) {
  if (format == present::Format::kJson) {
    nlohmann::json arr = nlohmann::json::array();
    for (const auto& m : modes)
      arr.push_back({{"label", m.label}, {"frequency_hz", m.frequency_hz}, {"damping_ratio", m.damping_ratio},
                     {"dominant_dof", m.dominant_dof}, {"dominant_energy_fraction", m.dominant_energy_fraction}});
    present::PrintJson(out, {{"vehicle", vehicle.params.name}, {"inputs", {{"vehicle", VehicleJson(vehicle)}}}, {"modes", arr}});
    return;
  }
  out << fmt::format("{}: {} modes (rigid track, contact linearised at the static wheel load)\n", vehicle.params.name,
                     modes.size());
  std::size_t width = 0;
  for (const auto& m : modes) width = std::max(width, m.label.size());
  for (const auto& m : modes)
    out << fmt::format("  {:<{}} {:8.3f} Hz  damping {:5.3f}  ({} {:.0f} %)\n", m.label, width, m.frequency_hz,
                       m.damping_ratio, m.dominant_dof, 100 * m.dominant_energy_fraction);
}

}  // namespace

ModalOptions ParseModal(const std::vector<std::string>& args, Context& ctx) {
  const CommandSpec spec{"modal", "natural frequencies, damping ratios and mode labels of the vehicle",
                         "trackwave modal --vehicle V [--format table|json]",
                         "trackwave modal --vehicle sample_data/vehicles/crh380.toml --format json"};
  po::options_description opts("Options");
  opts.add_options()("vehicle", po::value<std::string>()->required(), "vehicle file (TOML)");
  present::AddFormatOption(opts, present::Summary());
  auto vm = ParseArgs(spec, args, opts, nullptr, ctx);
  ModalOptions o;
  o.format = present::FormatFromArgs(vm, present::Summary());
  o.vehicle_file = vm["vehicle"].as<std::string>();
  return o;
}

int RunModal(const std::vector<std::string>& args, Context& ctx) {
  const ModalOptions o = ParseModal(args, ctx);
  const auto vehicle = LoadVehicle(o.vehicle_file);
  PresentModes(vehicle, vtsdm::ModalAnalysis(vtsdm::AssembledVehicle(vehicle.params)), o.format, ctx.out);
  return 0;
}

}  // namespace trackwave::cli
