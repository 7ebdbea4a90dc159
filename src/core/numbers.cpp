// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/core/numbers.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace trackwave {

std::optional<double> ParseReal(std::string_view text) {
  // from_chars takes a "-" only: a "+" is taken here, once, and not before another sign.
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && (text.front() == '-' || text.front() == '+')) return std::nullopt;
  }
  double x = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

}  // namespace trackwave
