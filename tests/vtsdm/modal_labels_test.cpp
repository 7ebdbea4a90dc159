// SPDX-License-Identifier: GPL-3.0-or-later
// Mode labels: every label unique, coupled modes named by their pattern.
#include <gtest/gtest.h>

#include <set>

#include "sample_vehicle.hpp"
#include "trackwave/vtsdm/modal.hpp"

namespace trackwave::vtsdm {
namespace {

TEST(ModalLabels, EveryLabelIsUniqueAndCoupledModesNameTheirPattern) {
  // Before, "wheelset 1 yaw", "wheelset 4 bounce" and "wheelset 2 roll" each appeared twice.
  for (const char* file : {"crh380.toml", "manchester_benchmark.toml"}) {
    const auto v = params::LoadVehicleFile(std::string(TRACKWAVE_SOURCE_DIR) + "/sample_data/vehicles/" + file).params;
    const auto modes = ModalAnalysis(AssembledVehicle(v));
    ASSERT_EQ(modes.size(), 31u);
    std::set<std::string> labels;
    for (const auto& m : modes) EXPECT_TRUE(labels.insert(m.label).second) << file << ": " << m.label << " twice";
  }
  // The CRH380's four wheelset lateral modes: the two pair patterns times the bogies' phase.
  const auto modes = ModalAnalysis(AssembledVehicle(testing::Crh380()));
  int lateral = 0;
  for (const auto& m : modes)
    if (m.label.rfind("wheelsets lateral, pairs ", 0) == 0) ++lateral;
  EXPECT_EQ(lateral, 4);
}

}  // namespace
}  // namespace trackwave::vtsdm
