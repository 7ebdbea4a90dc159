// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The time-domain engines (private to vtsdm): the vehicle on rigid rails (simulation.cpp) and
// on the flexible slab track (flexible_stepper.cpp), both driven by a RunSpec and reporting
// through a Recorder. Run() validates the options and picks one.
#include "recorder.hpp"
#include "trackwave/vtsdm/simulation.hpp"
#include "trackwave/vtsdm/vehicle_model.hpp"

namespace trackwave::vtsdm::detail {

SimulationResult RunRigid(const VehicleModel& m, const RunSpec& spec, const SimulationOptions& o);
SimulationResult RunFlexible(const VehicleModel& m, const RunSpec& spec, const SimulationOptions& o);
SimulationResult Run(const VehicleModel& m, const RunSpec& spec, const SimulationOptions& o);

}  // namespace trackwave::vtsdm::detail
