// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// How the command line writes a number into a table or CSV cell: one place for the rules.
#include <string>

namespace trackwave::cli::present {

/// `v` with `decimals` digits after the point ({:.Nf}); "" when `v` is not finite (NaN: not
/// available, an empty CSV field).
std::string Fixed(double v, int decimals);
/// `v` in the shortest form ({:g}); "" when not finite.
std::string Shortest(double v);
/// `v` to `digits` significant digits in general form ({:.Ng}); "" when not finite.
std::string General(double v, int digits);

}  // namespace trackwave::cli::present
