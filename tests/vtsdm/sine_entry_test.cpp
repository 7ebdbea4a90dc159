// SPDX-License-Identifier: GPL-3.0-or-later
// A sine enters from level track without a kink: the wheel outputs of a sine run come from the
// sine, not from a slope step where it starts (src/vtsdm/excitation.cpp).
#include <gtest/gtest.h>

#include <algorithm>

#include "sample_vehicle.hpp"
#include "trackwave/vtsdm/simulation.hpp"

namespace trackwave::vtsdm {
namespace {

using testing::Crh380;

struct Maxima {
  double whole_unloading = 0, window_unloading = 0;
};

Maxima RunSine(Direction direction, double wavelength_m) {
  SineExcitation sine;
  sine.wavelength_m = wavelength_m;
  sine.amplitude_m = 2e-3;
  sine.waves = 10;
  sine.direction = direction;
  SimulationOptions o;
  o.speed_ms = 350 / 3.6;
  o.record_every_s = o.newmark.dt_s;  // every step, as the summary's maxima
  const SimulationResult r = SimulateSine(AssembledVehicle(Crh380()), sine, o);
  EXPECT_EQ(r.status, vtsdm::RunStatus::kOk);
  Maxima m;
  m.whole_unloading = r.max_unloading_ratio;
  for (const auto& s : r.history) {
    if (s.lead_position_m < r.max_carbody_acc_window_start_m) continue;
    m.window_unloading = std::max(m.window_unloading, s.max_unloading_ratio);
  }
  return m;
}

TEST(SineEntry, RigidRailUnloadingComesFromTheSineNotItsStart) {
  // 110 m, 2 mm at 350 km/h on rigid rails: entered with a kink, the wheelsets rang at 159 Hz on
  // their Hertz springs and the run's maximum unloading was 0.177 at the entry against 0.044
  // over the last 3 waves. With the C2 entry the whole run's maximum is the sine's own, within
  // 5 % (the steady response varies that much from wave to wave at the 0.5 % damping of the
  // wheelset bounce).
  const Maxima m = RunSine(Direction::kVertical, 110);
  EXPECT_GT(m.window_unloading, 0.02);
  EXPECT_LT(m.whole_unloading, 1.05 * m.window_unloading);
}

}  // namespace
}  // namespace trackwave::vtsdm
