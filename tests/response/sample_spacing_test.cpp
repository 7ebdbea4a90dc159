// SPDX-License-Identifier: GPL-3.0-or-later
// The time engine's wheel outputs do not depend on the input's sample spacing: the same
// band-limited track sampled at 0.25 m and at 0.5 m gives the same largest unloading and
// smallest wheel load on the flexible track (src/vtsdm/track_input.cpp: the wheel outputs are
// peak-held onto the grid, so a wheel-load peak between two samples is not lost).
#include <gtest/gtest.h>

#include <algorithm>

#include "generated_track.hpp"
#include "../vtsdm/sample_vehicle.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/vtsdm/response_model.hpp"

namespace trackwave::response {
namespace {

vtsdm::RailInput Decimated(const vtsdm::RailInput& in, std::size_t factor) {
  vtsdm::RailInput out;
  out.spacing_m = in.spacing_m * static_cast<double>(factor);
  for (std::size_t i = 0; i < in.size(); i += factor) {
    out.left_m.push_back(in.left_m[i]);
    out.right_m.push_back(in.right_m[i]);
    out.lateral_m.push_back(in.lateral_m[i]);
  }
  return out;
}

struct Maxima {
  double unloading = 0, min_load_n = 1e300;
};

// Over 300-1300 m of carbody-centre position, outside the 200 m tapers.
Maxima Simulate(const vtsdm::RailInput& in, bool flexible, double kmh) {
  vtsdm::SimulationOptions o;
  o.speed_ms = units::KmhToMs(kmh);
  o.flexible_track = flexible;
  const auto r = vtsdm::SimulateTrackInput(vtsdm::testing::Crh380(), in, o);
  EXPECT_EQ(r.status, "ok") << r.message;
  Maxima m;
  for (std::size_t k = 0; k < in.size(); ++k) {
    const double u = in.spacing_m * static_cast<double>(k);
    if (u < 300 || u > 1300) continue;
    m.unloading = std::max(m.unloading, r.unloading_ratio[k]);
    m.min_load_n = std::min(m.min_load_n, r.min_wheel_load_n[k]);
  }
  return m;
}

TEST(SampleSpacing, FlexibleTrackWheelMaximaDoNotDependOnTheSpacing) {
  // TB/T 3352 over 3-200 m, sampled at 0.25 m and every second sample of it (0.5 m). Sampled
  // onto the grid, the wheel outputs lost the peaks between samples: the 45 Hz P2 oscillation
  // of the flexible track lasts 2.2 m at 350 km/h. Seen before the peak-hold: unloading
  // 0.979 and 0.932 of the 0.25 m value at 250 and 350 km/h; after it 0.999 and 1.000. Within
  // 1 %. (On rigid rails the spline's knots, passed at v / h = 194 Hz at 0.5 m and 350 km/h,
  // ring the wheelsets' undamped 159 Hz contact mode: +7-9 %; docs/model.md.)
  const auto fine = testing::GeneratedTrack(1600, 0.25, 4242, 3.0);
  const auto coarse = Decimated(fine, 2);
  for (double kmh : {250.0, 350.0}) {
    const Maxima a = Simulate(fine, true, kmh), b = Simulate(coarse, true, kmh);
    EXPECT_NEAR(b.unloading / a.unloading, 1.0, 0.01) << kmh;
    EXPECT_NEAR(b.min_load_n / a.min_load_n, 1.0, 0.01) << kmh;
  }
}

}  // namespace
}  // namespace trackwave::response
