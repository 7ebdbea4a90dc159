// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/vtsdm/assembled_vehicle.hpp"

#include "trackwave/vtsdm/vehicle_model.hpp"

namespace trackwave::vtsdm {

AssembledVehicle::AssembledVehicle(const VehicleParameters& params)
    : model_(std::make_shared<const VehicleModel>(AssembleVehicle(params))) {}

const VehicleParameters& AssembledVehicle::params() const { return model_->params; }

}  // namespace trackwave::vtsdm
