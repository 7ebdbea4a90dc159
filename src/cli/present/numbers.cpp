// SPDX-License-Identifier: GPL-3.0-or-later
#include "present/numbers.hpp"

#include <fmt/format.h>

#include <cmath>

namespace trackwave::cli::present {

std::string Fixed(double v, int decimals) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : ""; }

std::string Shortest(double v) { return std::isfinite(v) ? fmt::format("{:g}", v) : ""; }

std::string General(double v, int digits) { return std::isfinite(v) ? fmt::format("{:.{}g}", v, digits) : ""; }

}  // namespace trackwave::cli::present
