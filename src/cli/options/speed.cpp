// SPDX-License-Identifier: GPL-3.0-or-later
#include "options/speed.hpp"

#include <fmt/format.h>

#include "usage_error.hpp"

namespace trackwave::cli {

double CheckSpeedKmh(double v_kmh, const char* option, const char* variable, const char* unit) {
  if (!(v_kmh > kMinSpeedKmh && v_kmh < kMaxSpeedKmh))
    throw UsageError(fmt::format("{} {}: expected {:g} < {} < {:g}{}", option, v_kmh, kMinSpeedKmh, variable,
                                 kMaxSpeedKmh, unit));
  return v_kmh;
}

}  // namespace trackwave::cli
