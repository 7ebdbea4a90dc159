// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Modal analysis of the vehicle on rigid rails. The contact points are held to the rails by a
/// stiff spring (1e8 N/m) instead of the Hertz and creep forces, as at standstill.
#include <string>
#include <vector>

#include "trackwave/vtsdm/assembled_vehicle.hpp"

namespace trackwave::vtsdm {

struct Mode {
  std::string label;       ///< "carbody bounce", "carbody pitch", "bogie 1 roll", ...
  double frequency_hz;     ///< undamped natural frequency
  double damping_ratio;    ///< modal damping phi^T C phi / (2 omega phi^T M phi)
  std::string dominant_dof;  ///< the degree of freedom with the largest kinetic energy
  double dominant_energy_fraction;
};

/// Modes sorted by frequency.
std::vector<Mode> ModalAnalysis(const AssembledVehicle& vehicle);

}  // namespace trackwave::vtsdm
