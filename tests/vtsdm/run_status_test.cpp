// SPDX-License-Identifier: GPL-3.0-or-later
// The run status's text form: printed by simulate and thresholds (JSON "status", tables), so
// each enumerator keeps its text, and nothing else parses.
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "trackwave/vtsdm/run_status.hpp"

namespace trackwave::vtsdm {
namespace {

TEST(RunStatus, TextFormsRoundTripAndAreThePrintedOnes) {
  const std::pair<RunStatus, std::string> forms[] = {
      {RunStatus::kOk, "ok"}, {RunStatus::kOutsideModel, "outside_model"}, {RunStatus::kNotConverged, "not_converged"}};
  for (const auto& [status, text] : forms) {
    EXPECT_EQ(ToString(status), text);
    const auto parsed = ParseRunStatus(text);
    ASSERT_TRUE(parsed.has_value()) << text;
    EXPECT_EQ(*parsed, status) << text;
  }
}

TEST(RunStatus, OnlyOkIsUsable) {
  EXPECT_TRUE(Usable(RunStatus::kOk));
  EXPECT_FALSE(Usable(RunStatus::kOutsideModel));
  EXPECT_FALSE(Usable(RunStatus::kNotConverged));
}

TEST(RunStatus, AnyOtherTextIsRefused) {
  for (const char* text : {"", "OK", "Ok", "ok ", " ok", "outside model", "outside-model", "not_converged\n",
                           "converged", "scored", "0"})
    EXPECT_FALSE(ParseRunStatus(text).has_value()) << "'" << text << "'";
}

}  // namespace
}  // namespace trackwave::vtsdm
