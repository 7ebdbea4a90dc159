// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/app/item_policy.hpp"

#include "trackwave/core/error.hpp"

namespace trackwave::app {

bool IsItemError(const std::exception& e) {
  return dynamic_cast<const InputError*>(&e) || dynamic_cast<const ConfigError*>(&e) ||
         dynamic_cast<const NumericalError*>(&e);
}

}  // namespace trackwave::app
