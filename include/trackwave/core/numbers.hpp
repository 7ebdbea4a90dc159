// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Numbers from text, one rule everywhere: the whole text is one finite decimal number.
#include <optional>
#include <string_view>

namespace trackwave {

/// The value of `text` when all of it is one finite number in decimal or scientific notation
/// (an optional sign, "+" included; no spaces, units or other trailing characters: "200 m" and
/// "1e400" are not numbers), as std::from_chars reads it; otherwise nullopt.
std::optional<double> ParseReal(std::string_view text);

}  // namespace trackwave
