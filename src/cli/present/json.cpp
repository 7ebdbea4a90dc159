// SPDX-License-Identifier: GPL-3.0-or-later
#include "present/json.hpp"

#include <cmath>

namespace trackwave::cli::present {

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json Num(const std::optional<double>& v) { return v ? Num(*v) : nlohmann::json(); }

void PrintJson(std::ostream& out, const nlohmann::json& document) { out << document.dump(2) << "\n"; }

}  // namespace trackwave::cli::present
