// SPDX-License-Identifier: GPL-3.0-or-later
// Measured geometry as model input for `simulate --input / --run` (response::SimulateRecord over
// response::PrepareInput): masked samples bridged, not read as zero; each rail driven by its own
// level; the lateral input the mean of the rails' alignment; each segment on its own; maxima over
// the window outside the lead-in and lead-out.
#include <gtest/gtest.h>

#include <cmath>

#include "../vtsdm/sample_vehicle.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/response/input.hpp"
#include "trackwave/response/simulate.hpp"

namespace trackwave::response {
namespace {

using vtsdm::testing::Crh380;

constexpr double kH = 0.25;

// One segment from `start` of n samples: level left/right and alignment left/right given by
// functions of the chainage [m -> m].
template <class L, class R, class AL, class AR>
Segment MakeSegment(double start, std::size_t n, L ll, R lr, AL al, AR ar) {
  Segment s;
  s.start_chainage_m = start;
  s.spacing_m = kH;
  for (Channel c : {Channel::kLlLeft, Channel::kLlRight, Channel::kAlLeft, Channel::kAlRight}) s.channels[c].resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = s.ChainageAt(i);
    s.channels[Channel::kLlLeft][i] = ll(x);
    s.channels[Channel::kLlRight][i] = lr(x);
    s.channels[Channel::kAlLeft][i] = al(x);
    s.channels[Channel::kAlRight][i] = ar(x);
  }
  return s;
}

TrackRecord OneSegment(Segment s) {
  TrackRecord r;
  r.segments.push_back(std::move(s));
  return r;
}

// A 110 m, 4 mm level wave with a 23 m, 1 mm one on top, both rails (a defect-like profile).
double Level(double x) {
  return 4e-3 * std::sin(2 * units::kPi * x / 110) + 1e-3 * std::sin(2 * units::kPi * x / 23 + 0.4);
}
double Zero(double) { return 0.0; }

vtsdm::SimulationOptions RigidAt(double kmh) {
  vtsdm::SimulationOptions o;
  o.speed_ms = units::KmhToMs(kmh);
  o.flexible_track = false;
  return o;
}

InputOptions Band(double lo, double hi) {
  InputOptions io;
  io.band = dsp::Band{"test", lo, hi};
  return io;
}

TEST(SimulateInput, MaskedSamplesAreBridgedNotReadAsZero) {
  // 3 m masked on a 4 mm crest (chainage 2007.5 m: 110 m wave at its crest) inside the window
  // (3 km: lead-in 200 m and 1009 m of settling at 350 km/h, lead-out 200 m).
  auto seg = MakeSegment(0, 12001, Level, Level, Zero, Zero);
  const std::size_t i0 = static_cast<std::size_t>(2006 / kH), count = 12;
  Segment masked = seg, zeroed = seg;
  for (std::size_t i = i0; i < i0 + count; ++i)
    for (Channel c : {Channel::kLlLeft, Channel::kLlRight}) {
      masked.channels[c][i] = std::nan("");
      zeroed.channels[c][i] = 0.0;  // what the old SimulateProfile path did with a masked sample
    }
  const auto io = Band(1.5, 200);
  const auto o = RigidAt(350);
  const auto clean = SimulateRecord(Crh380(), OneSegment(seg), io, o);
  const auto bridged = SimulateRecord(Crh380(), OneSegment(masked), io, o);
  const auto as_zero = SimulateRecord(Crh380(), OneSegment(zeroed), io, o);
  ASSERT_EQ(bridged.segments.size(), 1u);
  EXPECT_EQ(bridged.segments[0].bridged_samples, static_cast<long long>(count));
  EXPECT_EQ(bridged.segments[0].bridged_in_window, static_cast<long long>(count));
  // Bridged linearly across 3 m of a 110 m crest (sagitta 4 mm (1 - cos(pi 3/110)) = 15 um) and
  // a 23 m wave (1 mm (1 - cos(pi 3/23)) = 84 um): a 0.1 mm, 3 m dent, which at 350 km/h (32 Hz)
  // still moves the unloading ratio by about 0.025 (measured 0.024). The step to zero that the
  // old path made is 4-5 mm deep and moves it by more than 0.2 (checked below), so 0.05 tells
  // the two apart (a factor of 2 above the bridge, 4 below the pit); the carbody (below 2 Hz)
  // hardly feels either.
  const double du_bridged = std::abs(bridged.segments[0].unloading_ratio.value - clean.segments[0].unloading_ratio.value);
  const double du_zero = std::abs(as_zero.segments[0].unloading_ratio.value - clean.segments[0].unloading_ratio.value);
  EXPECT_LT(du_bridged, 0.05) << "zero-filled moves it by " << du_zero;
  EXPECT_NEAR(bridged.segments[0].acc_z[0].value, clean.segments[0].acc_z[0].value,
              0.03 * clean.segments[0].acc_z[0].value);
  // The test can fail: reading the masked samples as 0 is a 5 mm pit that the wheels feel.
  EXPECT_GT(du_zero, 0.2) << "zero-filled unloading " << as_zero.segments[0].unloading_ratio.value << " clean "
                          << clean.segments[0].unloading_ratio.value;
}

TEST(SimulateInput, EachRailIsDrivenByItsOwnLevel) {
  // Pure cross level (left up where right is down) rolls the vehicle and hardly moves the
  // carbody centre vertically; the same wave on both rails bounces it. If one channel drove
  // both rails the two runs would give the same vertical acceleration.
  auto minus = [](double x) { return -Level(x); };
  const auto io = Band(1.5, 200);
  const auto o = RigidAt(300);
  const auto sym = SimulateRecord(Crh380(), OneSegment(MakeSegment(0, 8001, Level, Level, Zero, Zero)), io, o);
  const auto anti = SimulateRecord(Crh380(), OneSegment(MakeSegment(0, 8001, Level, minus, Zero, Zero)), io, o);
  ASSERT_GT(sym.segments[0].acc_z[0].value, 0.2);
  // The centre lies on the vehicle's plane of symmetry: its vertical motion under an
  // antisymmetric input is zero in the linear model; the Hertz springs' nonlinearity leaves
  // of the order of 1e-3 of the symmetric response. 5 % is far from both.
  EXPECT_LT(anti.segments[0].acc_z[0].value, 0.05 * sym.segments[0].acc_z[0].value);
  const auto prepared = PrepareInput(OneSegment(MakeSegment(0, 4001, Level, minus, Zero, Zero)), io);
  double worst = 0, size = 0;
  for (std::size_t k = 0; k < prepared.segments[0].input.size(); ++k) {
    worst = std::max(worst, std::abs(prepared.segments[0].input.left_m[k] + prepared.segments[0].input.right_m[k]));
    size = std::max(size, std::abs(prepared.segments[0].input.left_m[k]));
  }
  EXPECT_GT(size, 3e-3);
  EXPECT_LT(worst, 1e-12);
}

TEST(SimulateInput, LateralInputIsTheMeanOfTheRailsAlignment) {
  auto a = [](double x) { return 3e-3 * std::sin(2 * units::kPi * x / 90); };
  auto half = [&](double x) { return 0.5 * a(x); };
  const auto io = Band(1.5, 200);
  const auto one_rail = PrepareInput(OneSegment(MakeSegment(0, 4001, Level, Level, a, Zero)), io);
  const auto centre = PrepareInput(OneSegment(MakeSegment(0, 4001, Level, Level, half, half)), io);
  const auto& x = one_rail.segments[0].input.lateral_m;
  const auto& y = centre.segments[0].input.lateral_m;
  ASSERT_EQ(x.size(), y.size());
  double worst = 0, size = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    worst = std::max(worst, std::abs(x[k] - y[k]));
    size = std::max(size, std::abs(x[k]));
  }
  EXPECT_NEAR(size, 1.5e-3, 0.05e-3);  // the mean of 3 mm and 0
  EXPECT_LT(worst, 1e-12);             // the filter is linear: mean before or after is the same
}

TEST(SimulateInput, EachSegmentIsRunOnItsOwnAndMaximaLieInItsWindow) {
  TrackRecord r;
  r.segments.push_back(MakeSegment(0, 6401, Level, Level, Zero, Zero));
  r.segments.push_back(MakeSegment(2000, 6401, Level, Level, Zero, Zero));
  const auto io = Band(1.5, 150);
  const auto m = SimulateRecord(Crh380(), r, io, RigidAt(250));
  ASSERT_EQ(m.segments.size(), 2u);
  for (std::size_t s = 0; s < 2; ++s) {
    const auto& run = m.segments[s];
    const double start = r.segments[s].start_chainage_m, end = r.segments[s].end_chainage_m();
    EXPECT_EQ(run.lead_in_m, 150);  // default lead-in: the band's longest wavelength
    // and the carbody's settling: 10.4 s at 250 km/h (input.hpp, CarbodySettlingTime)
    EXPECT_NEAR(run.settle_m, m.settling.time_s * units::KmhToMs(250), 1e-9);
    EXPECT_NEAR(run.settle_m, 721, 5);
    EXPECT_NEAR(run.window_from_m, start + 150 + run.settle_m, kH);
    EXPECT_DOUBLE_EQ(run.window_to_m, end - 150);
    for (const Peak* p : {&run.acc_z[0], &run.acc_y[0], &run.unloading_ratio, &run.min_wheel_load_n}) {
      EXPECT_GE(p->chainage_m, run.window_from_m);
      EXPECT_LE(p->chainage_m, run.window_to_m);
    }
    EXPECT_EQ(run.status, vtsdm::RunStatus::kOk);
  }
  // The same track gives the same answer in each segment (shifted by 2000 m = 18.2 waves of 110 m
  // and 87 of 23 m: not the same phase, so only the order of magnitude).
  EXPECT_NEAR(m.segments[0].acc_z[0].value, m.segments[1].acc_z[0].value, 0.3 * m.segments[0].acc_z[0].value);
  // Against the chainage the window is reversed too.
  InputOptions dec = io;
  dec.travel = TravelDirection::kDecreasing;
  const auto d = SimulateRecord(Crh380(), r, dec, RigidAt(250));
  EXPECT_DOUBLE_EQ(d.segments[0].from_m, 1600);
  EXPECT_NEAR(d.segments[0].window_from_m, 1600 - 150 - d.segments[0].settle_m, kH);
  EXPECT_DOUBLE_EQ(d.segments[0].window_to_m, 150);
}

}  // namespace
}  // namespace trackwave::response
