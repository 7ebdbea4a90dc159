// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The vehicle model assembled once from its parameters and shared read-only by every analysis
/// of that vehicle (modal.hpp, frequency_response.hpp, simulation.hpp, response_model.hpp): the
/// analyses take an AssembledVehicle, so that a sweep over speeds and wavelengths assembles the
/// matrices once, not once per point. The matrices (vehicle_model.hpp) stay out of this header.
#include <memory>

#include "trackwave/vtsdm/vehicle.hpp"

namespace trackwave::vtsdm {

struct VehicleModel;

class AssembledVehicle {
 public:
  /// Assembles the model (AssembleVehicle). Throws ConfigError if the parameters do not validate.
  explicit AssembledVehicle(const VehicleParameters& params);

  const VehicleParameters& params() const;
  const VehicleModel& model() const { return *model_; }

 private:
  std::shared_ptr<const VehicleModel> model_;  ///< immutable: copies share it, threads may too
};

}  // namespace trackwave::vtsdm
