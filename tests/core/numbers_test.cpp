// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/core/numbers.hpp"

#include <gtest/gtest.h>

namespace trackwave {
namespace {

TEST(ParseReal, ReadsWholeDecimalAndScientificNumbers) {
  EXPECT_EQ(ParseReal("200"), 200.0);
  EXPECT_EQ(ParseReal("-0.25"), -0.25);
  EXPECT_EQ(ParseReal("+1.5"), 1.5);
  EXPECT_EQ(ParseReal("1e-3"), 1e-3);
  EXPECT_EQ(ParseReal(".5"), 0.5);
}

// What std::stod took and dropped silently: units and other trailing text, space, a second sign.
TEST(ParseReal, RefusesAnythingButOneFiniteNumber) {
  for (const char* bad : {"", "200 m", "200m", " 200", "200 ", "1,5", "+-1", "++1", "-+1", "0x10", "nan", "inf",
                          "1e400", "-", "+", "e5", "1.2.3"})
    EXPECT_FALSE(ParseReal(bad).has_value()) << '"' << bad << '"';
}

}  // namespace
}  // namespace trackwave
