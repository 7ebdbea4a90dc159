// SPDX-License-Identifier: GPL-3.0-or-later
// The two response engines against each other, against the steady-state frequency response and
// against closed forms, on generated and on the bundled measured-looking data.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numeric>

#include "generated_track.hpp"
#include "sample_vehicle.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/dsp/generator.hpp"
#include "trackwave/dsp/spectra.hpp"
#include "trackwave/io/profile.hpp"
#include "trackwave/io/reader.hpp"
#include "trackwave/response/frf_engine.hpp"
#include "trackwave/response/input.hpp"
#include "trackwave/vtsdm/frequency_response.hpp"
#include "trackwave/vtsdm/simulation.hpp"
#include "trackwave/vtsdm/response_model.hpp"

namespace trackwave::response {
namespace {

using vtsdm::testing::Crh380;
using testing::GeneratedTrack;
using Complex = std::complex<double>;

// Largest |x| over [i0, i1).
double MaxAbs(const std::vector<double>& x, std::size_t i0, std::size_t i1) {
  double m = 0;
  for (std::size_t i = i0; i < i1; ++i) m = std::max(m, std::abs(x[i]));
  return m;
}

double Correlation(const std::vector<double>& a, const std::vector<double>& b, std::size_t i0, std::size_t i1) {
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  const double n = static_cast<double>(i1 - i0);
  for (std::size_t i = i0; i < i1; ++i) {
    sa += a[i];
    sb += b[i];
    saa += a[i] * a[i];
    sbb += b[i] * b[i];
    sab += a[i] * b[i];
  }
  return (sab - sa * sb / n) / std::sqrt((saa - sa * sa / n) * (sbb - sb * sb / n));
}

TEST(ResponseEngines, ModalTransferEqualsDirectSolve) {
  const vtsdm::LinearisedVehicle lv(vtsdm::AssembledVehicle(Crh380()), units::KmhToMs(350));
  constexpr int kCells = vtsdm::kResponseOutputs * vtsdm::kResponseInputs;
  std::vector<std::vector<Complex>> modal, direct;
  std::vector<double> scale(vtsdm::kResponseOutputs, 0.0);  // each output's peak over frequency
  for (double kappa = 0.002; kappa < 2; kappa *= 1.1) {
    modal.emplace_back(kCells);
    direct.emplace_back(kCells);
    lv.Transfer(kappa, modal.back().data());
    lv.TransferDirect(kappa, direct.back().data());
    for (int c = 0; c < kCells; ++c) scale[c / 3] = std::max(scale[c / 3], std::abs(direct.back()[c]));
  }
  for (std::size_t f = 0; f < modal.size(); ++f) {
    const double kappa = 0.002 * std::pow(1.1, static_cast<double>(f));
    // Modal superposition and the direct solve differ by rounding only. Where an output is
    // small its modal contributions cancel, so the error is stated against its peak: seen
    // 1.3e-7 up to 0.7 cycles/m (the 1.5 m band edge: 65 Hz at 350 km/h); above, the w^2 of an
    // acceleration amplifies the rounding floor (1.6e-3 at 1.7 cycles/m, where the band-pass
    // has taken the input down by a factor 40 and the track spectrum by 100 more).
    const double tol = kappa <= 0.7 ? 1e-6 : 1e-2;
    for (int c = 0; c < kCells; ++c)
      ASSERT_LE(std::abs(modal[f][c] - direct[f][c]), tol * scale[c / 3]) << "kappa " << kappa << " cell " << c;
  }
}

TEST(ResponseEngines, TransferMatchesSteadyStateFrequencyResponse) {
  const auto veh = Crh380();
  const double v = units::KmhToMs(350);
  const vtsdm::LinearisedVehicle lv(vtsdm::AssembledVehicle(veh), v);
  std::vector<Complex> t(vtsdm::kResponseOutputs * vtsdm::kResponseInputs);
  for (double lambda : {20.0, 60.0, 110.0, 180.0}) {
    lv.Transfer(1 / lambda, t.data());
    // Both rails alike: the sum of the left and right columns.
    const double z = std::abs(t[vtsdm::kOutAccZ * 3 + 0] + t[vtsdm::kOutAccZ * 3 + 1]);
    EXPECT_NEAR(z / vtsdm::VerticalAccelerationPerAmplitude(vtsdm::AssembledVehicle(veh), v, lambda), 1.0, 1e-9) << lambda;
    const double y = std::abs(t[vtsdm::kOutAccY * 3 + 2]);
    EXPECT_NEAR(y / vtsdm::LateralAccelerationPerAmplitude(vtsdm::AssembledVehicle(veh), v, lambda), 1.0, 1e-9) << lambda;
  }
}

// Per 200 m section outside the 200 m lead-in/out: max |acc_z| of the two engines within 5 %,
// and the series correlated at 0.98 or better.
void ExpectEnginesAgree(const vtsdm::RailInput& in, double speed_kmh, bool flexible) {
  const auto veh = Crh380();
  const double v = units::KmhToMs(speed_kmh);
  const auto frf = ApplyFrf(vtsdm::LinearisedVehicle(vtsdm::AssembledVehicle(veh), v), in);
  vtsdm::SimulationOptions o;
  o.speed_ms = v;
  o.flexible_track = flexible;
  const auto time = vtsdm::SimulateTrackInput(vtsdm::AssembledVehicle(veh), in, o);
  ASSERT_EQ(time.status, vtsdm::RunStatus::kOk) << time.message;
  const std::size_t per = static_cast<std::size_t>(200 / in.spacing_m);
  const std::size_t i0 = per, i1 = in.size() - per;
  for (std::size_t s = i0; s + per <= i1; s += per) {
    const double a = MaxAbs(frf.acc_z[0], s, s + per), b = MaxAbs(time.acc_z[0], s, s + per);
    EXPECT_NEAR(a / b, 1.0, 0.05) << speed_kmh << " km/h, section at " << s * in.spacing_m << " m: frf " << a
                                  << " time " << b;
  }
  EXPECT_GE(Correlation(frf.acc_z[0], time.acc_z[0], i0, i1), 0.98);
  EXPECT_GE(Correlation(frf.acc_y[0], time.acc_y[0], i0, i1), 0.98);
}

TEST(ResponseEngines, AgreeOnGeneratedTbt3352TrackAt250And350) {
  const auto in = GeneratedTrack(1800, 0.25, 3352);
  ExpectEnginesAgree(in, 250, false);
  ExpectEnginesAgree(in, 350, false);
  ExpectEnginesAgree(in, 350, true);
}

}  // namespace
}  // namespace trackwave::response

namespace trackwave::response {
namespace {

// The bundled 12 km run, cut to 104 000-106 400 m (the 110 m long-wave defect and its
// surroundings), to keep the time engine's share of the suite short.
TrackRecord SampleSlice() {
  TrackRecord full = io::ReadRecordFile(std::string(TRACKWAVE_SOURCE_DIR) + "/sample_data/line_a_up.csv",
                                        io::CanonicalProfile());
  TrackRecord r = full;
  r.segments.clear();
  const Segment& s = full.segments.front();
  const auto i0 = static_cast<std::size_t>((104000 - s.start_chainage_m) / s.spacing_m);
  const auto i1 = static_cast<std::size_t>((106400 - s.start_chainage_m) / s.spacing_m);
  Segment cut;
  cut.start_chainage_m = s.ChainageAt(i0);
  cut.spacing_m = s.spacing_m;
  for (const auto& [c, v] : s.channels) cut.channels[c] = std::vector<double>(v.begin() + i0, v.begin() + i1);
  r.segments.push_back(cut);
  return r;
}

TEST(ResponseEngines, AgreeOnTheSampleRunAt250And350) {
  const auto prepared = PrepareInput(SampleSlice());
  ASSERT_EQ(prepared.segments.size(), 1u);
  EXPECT_EQ(prepared.band.min_wavelength_m, 1.5);
  EXPECT_EQ(prepared.band.max_wavelength_m, 200);
  ExpectEnginesAgree(prepared.segments[0].input, 250, false);
  ExpectEnginesAgree(prepared.segments[0].input, 350, false);
}

TEST(ResponseEngines, SmoothLongWaveProfileGivesSmallUnloadingOnTheFlexibleTrack) {
  InputOptions io;
  io.band = dsp::Band{"40-200m", 40, 200};
  const auto prepared = PrepareInput(SampleSlice(), io);
  vtsdm::SimulationOptions o;
  o.speed_ms = units::KmhToMs(300);
  o.flexible_track = true;
  const auto r = vtsdm::SimulateTrackInput(vtsdm::AssembledVehicle(Crh380()), prepared.segments[0].input, o);
  EXPECT_EQ(r.status, vtsdm::RunStatus::kOk) << r.message;
  const std::size_t n = r.unloading_ratio.size();
  const double unloading = MaxAbs(r.unloading_ratio, 0, n);
  // A 40-200 m profile of a few mm moves the wheels by fractions of a newton-per-kilonewton:
  // what remains is the fastener-passing of the discretely supported rail (about 0.03 on
  // level track, test below) and the long-wave load transfer.
  EXPECT_LT(unloading, 0.10);
  EXPECT_GT(MaxAbs(r.acc_z[0], 0, n), 0.2);  // the 6.5 mm 110 m defect drives the carbody
}

TEST(ResponseEngines, SlowRunReproducesTheStaticRailDeflection) {
  const auto veh = Crh380();
  vtsdm::RailInput in;
  in.spacing_m = 0.25;
  in.left_m.assign(400, 0.0);
  in.right_m = in.left_m;
  vtsdm::SimulationOptions o;
  o.speed_ms = units::KmhToMs(20);
  o.flexible_track = true;
  const auto r = vtsdm::SimulateTrackInput(vtsdm::AssembledVehicle(veh), in, o);
  ASSERT_EQ(r.status, vtsdm::RunStatus::kOk);
  const double p0 = vtsdm::LinearisedVehicle(vtsdm::AssembledVehicle(veh), o.speed_ms).static_wheel_load_n();
  const double over_fastener = vtsdm::StaticRailDeflection(o.track, p0, 0.0);
  const double mid_span = vtsdm::StaticRailDeflection(o.track, p0, 0.5 * o.track.fastener_spacing_m);
  const auto [lo, hi] = std::minmax_element(r.rail_deflection_m.begin() + 40, r.rail_deflection_m.end());
  // The deepest deflection under a wheel is the mid-span static one, the shallowest the
  // over-fastener one; the other wheel of the bogie (2.5 m away, where the rail's deflection
  // line has turned upwards) lifts both by a few per cent.
  EXPECT_NEAR(*hi / mid_span, 1.0, 0.06) << *hi << " vs " << mid_span;
  EXPECT_NEAR(*lo / over_fastener, 1.0, 0.06) << *lo << " vs " << over_fastener;
}

TEST(ResponseEngines, FlexibleAndRigidTrackDifferWhereTheyMust) {
  const auto prepared = PrepareInput(SampleSlice());
  const auto& in = prepared.segments[0].input;
  vtsdm::SimulationOptions o;
  o.speed_ms = units::KmhToMs(350);
  const auto rigid = vtsdm::SimulateTrackInput(vtsdm::AssembledVehicle(Crh380()), in, o);
  o.flexible_track = true;
  const auto flexible = vtsdm::SimulateTrackInput(vtsdm::AssembledVehicle(Crh380()), in, o);
  const std::size_t n = in.size();
  EXPECT_EQ(MaxAbs(rigid.rail_deflection_m, 0, n), 0.0);
  EXPECT_GT(MaxAbs(flexible.rail_deflection_m, 0, n), 0.4e-3);  // about 0.6 mm under a 70 kN wheel
  const double rigid_min = *std::min_element(rigid.min_wheel_load_n.begin(), rigid.min_wheel_load_n.end());
  const double flex_min = *std::min_element(flexible.min_wheel_load_n.begin(), flexible.min_wheel_load_n.end());
  EXPECT_GT(std::abs(rigid_min - flex_min) / rigid_min, 0.05) << rigid_min << " " << flex_min;
  // The carbody barely notices the track's flexibility at these wavelengths.
  EXPECT_NEAR(MaxAbs(flexible.acc_z[0], 0, n) / MaxAbs(rigid.acc_z[0], 0, n), 1.0, 0.05);
}

TEST(ResponseInput, AgainstTheChainageTheRailsSwapAndTheAlignmentTurns) {
  const TrackRecord r = SampleSlice();
  InputOptions inc, dec;
  inc.travel = TravelDirection::kIncreasing;
  dec.travel = TravelDirection::kDecreasing;
  const auto a = PrepareInput(r, inc), b = PrepareInput(r, dec);
  const auto& x = a.segments[0].input;
  const auto& y = b.segments[0].input;
  const std::size_t n = x.size();
  for (std::size_t k = 0; k < n; k += 997) {
    EXPECT_EQ(y.left_m[k], x.right_m[n - 1 - k]);
    EXPECT_EQ(y.lateral_m[k], -x.lateral_m[n - 1 - k]);
  }
  EXPECT_EQ(b.segments[0].ChainageAt(0), r.segments[0].end_chainage_m());
  EXPECT_EQ(x.left_m.front(), 0.0);  // tapered in
}

TEST(ResponseEngines, OverlapSaveMatchesOneTransform) {
  const auto in = GeneratedTrack(12000, 0.25, 7);  // longer than 3 memories: blocks of 8192 points
  const vtsdm::LinearisedVehicle lv(vtsdm::AssembledVehicle(Crh380()), units::KmhToMs(350));
  const auto one = ApplyFrf(lv, in, 1 << 20), blocks = ApplyFrf(lv, in, 8192);
  const auto ref = ApplyFrf(lv, in, 1 << 22, 1e-9);  // a memory of minutes: the exact linear convolution
  const double scale = MaxAbs(ref.acc_z[0], 0, in.size());
  for (std::size_t k = 0; k < in.size(); ++k) {
    // Blocks or one transform: the same result (seen: 2e-13 of the response).
    ASSERT_NEAR(blocks.acc_z[0][k], one.acc_z[0][k], 1e-9 * scale) << k;
    ASSERT_NEAR(blocks.acc_y[0][k], one.acc_y[0][k], 1e-9 * scale) << k;
    ASSERT_NEAR(blocks.unloading_ratio[k], one.unloading_ratio[k], 1e-9) << k;
    // Truncating the memory at 1e-5 of the impulse responses: vertically 1e-9 of the response
    // (seen: 5e-9); laterally a slow drift of the whole vehicle on its creep forces (decay
    // 0.017 /s) keeps a tail that wraps round: 1e-3 m/s^2 at most, 1 % of the lateral scale, 0.2 % of the
    // allowable.
    ASSERT_NEAR(one.acc_z[0][k], ref.acc_z[0][k], 1e-6 * scale) << k;
    ASSERT_NEAR(one.acc_y[0][k], ref.acc_y[0][k], 2e-3) << k;
  }
}

}  // namespace
}  // namespace trackwave::response
