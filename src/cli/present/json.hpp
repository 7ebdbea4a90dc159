// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// JSON output of the command line: numbers that may be missing, and one way to print a document.
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>

namespace trackwave::cli::present {

/// `v`, or null when it is not finite (NaN: not available; JSON has no NaN).
nlohmann::json Num(double v);
/// The value, or null when there is none or it is not finite.
nlohmann::json Num(const std::optional<double>& v);
/// The document indented by two spaces and a line break: every command's JSON output.
void PrintJson(std::ostream& out, const nlohmann::json& document);

}  // namespace trackwave::cli::present
