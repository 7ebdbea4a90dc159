// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/compare/alignment.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "trackwave/core/error.hpp"
#include "trackwave/dsp/generator.hpp"
#include "trackwave/dsp/spectra.hpp"
#include "trackwave/io/reader.hpp"

namespace trackwave::compare {
namespace {

constexpr double kH = 0.25;

/// A track: independent TB/T 3352 irregularities on each rail, sampled at kH from 0 m.
struct Truth {
  std::vector<double> ll_left, ll_right, al_left, al_right;
  double At(const std::vector<double>& v, double x) const {
    const double t = x / kH;
    const auto i = static_cast<std::size_t>(std::floor(t));
    const double f = t - static_cast<double>(i);
    return v[i] * (1 - f) + v[i + 1] * f;
  }
};

Truth MakeTruth(double length_m, std::uint64_t seed) {
  const auto& level = dsp::FindSpectrumModel("cn-ballastless-level");
  const auto& align = dsp::FindSpectrumModel("cn-ballastless-alignment");
  const auto n = static_cast<std::size_t>(length_m / kH) + 2;
  auto gen = [&](const dsp::SpectrumModel& m, std::uint64_t s) {
    return dsp::GenerateIrregularity([&](double f) { return m.Density(f); }, n, kH, 1.0 / 250.0, 1.0 / 2.0, s);
  };
  return {gen(level, seed), gen(level, seed + 1), gen(align, seed + 2), gen(align, seed + 3)};
}

/// A run recorded with an odometer reading x_rec(x) of true chainage x, on the uniform recorded
/// grid from rec_start to rec_end, with fresh white measurement noise of `noise_m` rms.
TrackRecord Record(const Truth& t, const std::function<double(double)>& true_of_recorded, double rec_start,
                   double rec_end, double noise_m, std::uint64_t noise_seed) {
  dsp::GaussianSource g(noise_seed);
  Segment s;
  s.start_chainage_m = rec_start;
  s.spacing_m = kH;
  const auto n = static_cast<std::size_t>(std::llround((rec_end - rec_start) / kH)) + 1;
  for (auto c : {Channel::kLlLeft, Channel::kLlRight, Channel::kAlLeft, Channel::kAlRight}) s.channels[c].resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = true_of_recorded(s.ChainageAt(i));
    s.channels[Channel::kLlLeft][i] = t.At(t.ll_left, x) + noise_m * g.Next();
    s.channels[Channel::kLlRight][i] = t.At(t.ll_right, x) + noise_m * g.Next();
    s.channels[Channel::kAlLeft][i] = t.At(t.al_left, x) + noise_m * g.Next();
    s.channels[Channel::kAlRight][i] = t.At(t.al_right, x) + noise_m * g.Next();
  }
  TrackRecord r;
  r.segments.push_back(std::move(s));
  return r;
}

// The case: an odometer 13 m ahead that reads 0.05 % long, with new noise, mapped back
// within 0.25 m (one sample) along 10 km.
TEST(Alignment, OdometerAheadAndLongMappedBackAlong10km) {
  const Truth t = MakeTruth(12000, 11);
  const TrackRecord ref = Record(t, [](double x) { return x; }, 500, 11500, 0.2e-3, 100);
  // x_rec = x + 13 + 0.0005 (x - 1000): the run starts at true 1000 m.
  auto true_of = [](double xr) { return (xr - 13.0 + 0.0005 * 1000.0) / 1.0005; };
  const TrackRecord run = Record(t, true_of, 1013, 11018, 0.2e-3, 200);
  const Alignment a = AlignRuns(run, ref);
  EXPECT_GT(a.correlation, 0.8);
  EXPECT_GE(a.correction.points.size(), 35u);
  double worst = 0;
  for (double xr = 1013; xr <= 11018; xr += 1) {
    const double expected = true_of(xr) - xr;
    worst = std::max(worst, std::abs(a.correction.OffsetAt(xr) - expected));
  }
  EXPECT_LT(worst, 0.25) << "worst error of the mapped chainage [m]";
  // offset_m is the median correction: -13 m at the start growing to -18 m at the end.
  EXPECT_NEAR(a.offset_m, -15.5, 0.5);
}

// The threads (grids by channel, the two tracking directions) change nothing: one thread gives
// the same correction to the bit.
TEST(Alignment, OneThreadGivesTheSameCorrection) {
  const Truth t = MakeTruth(12000, 11);
  const TrackRecord ref = Record(t, [](double x) { return x; }, 500, 11500, 0.2e-3, 100);
  auto true_of = [](double xr) { return (xr - 13.0 + 0.0005 * 1000.0) / 1.0005; };
  const TrackRecord run = Record(t, true_of, 1013, 11018, 0.2e-3, 200);
  AlignmentOptions serial;
  serial.threads = 1;
  const Alignment a = AlignRuns(run, ref), b = AlignRuns(run, ref, serial);
  ASSERT_EQ(a.correction.points.size(), b.correction.points.size());
  for (std::size_t k = 0; k < a.correction.points.size(); ++k) {
    EXPECT_EQ(a.correction.points[k].chainage_m, b.correction.points[k].chainage_m);
    EXPECT_EQ(a.correction.points[k].offset_m, b.correction.points[k].offset_m);
  }
  EXPECT_EQ(a.windows_tried, b.windows_tried);
  EXPECT_EQ(a.windows_rejected, b.windows_rejected);
}

// Gaps, a masked stretch and a run that covers only part of the reference.
TEST(Alignment, GapsMaskedSamplesAndPartialOverlap) {
  const Truth t = MakeTruth(9000, 21);
  const TrackRecord ref = Record(t, [](double x) { return x; }, 3000, 8800, 0.2e-3, 1);
  TrackRecord run = Record(t, [](double xr) { return xr - 7.5; }, 200, 6000, 0.2e-3, 2);
  // Mask 300 m and split off a gap of 50 m.
  auto& s = run.segments.front();
  for (auto& [c, v] : s.channels)
    for (std::size_t i = 16000; i < 17200; ++i) v[i] = std::nan("");
  Segment tail;
  tail.spacing_m = kH;
  const std::size_t cut = 20000, resume = 20200;
  tail.start_chainage_m = s.ChainageAt(resume);
  for (auto& [c, v] : s.channels) {
    tail.channels[c].assign(v.begin() + static_cast<long>(resume), v.end());
    v.resize(cut);
  }
  run.segments.push_back(std::move(tail));
  const Alignment a = AlignRuns(run, ref);
  for (const auto& p : a.correction.points) {
    EXPECT_GE(p.chainage_m, 3000 - 250 - 500);  // windows where the reference exists, and one window beyond
    EXPECT_NEAR(p.offset_m, -7.5, 0.1) << "at " << p.chainage_m;
  }
  EXPECT_NEAR(a.offset_m, -7.5, 0.05);
}

// A run against the kilometre direction, exported in the vehicle frame as recording cars do
// (rails swapped, lateral signs flipped, chainage decreasing, its odometer counting down from
// 4 m behind with 0.05 % short), read by the reader and aligned with a forward run.
TEST(Alignment, RunAgainstKilometreDirectionAligns) {
  const Truth t = MakeTruth(7000, 31);
  const TrackRecord ref = Record(t, [](double x) { return x; }, 200, 6800, 0.2e-3, 5);
  dsp::GaussianSource g(6);
  std::string csv = "# direction: decreasing\nchainage_m,ll_left_mm,ll_right_mm,al_left_mm,al_right_mm\n";
  // The car starts at true 6500 m and moves towards 500 m; its recorded chainage is
  // x_rec = 6504 - 0.9995 (6500 - x), so x = 6500 - (6504 - x_rec) / 0.9995.
  auto true_of = [](double xr) { return 6500.0 - (6504.0 - xr) / 0.9995; };
  for (double xr = 6504.0; xr >= 6504.0 - 5997.0; xr -= kH) {
    const double x = true_of(xr);
    auto mm = [&](double v) { return 1e3 * (v + 0.2e-3 * g.Next()); };
    csv += fmt::format("{:.2f},{:.4f},{:.4f},{:.4f},{:.4f}\n", xr, mm(t.At(t.ll_right, x)), mm(t.At(t.ll_left, x)),
                       mm(-t.At(t.al_right, x)), mm(-t.At(t.al_left, x)));
  }
  io::ReaderProfile profile = io::CanonicalProfile();
  profile.repair.vehicle_frame = true;  // as the built-in recording-car profiles
  const TrackRecord run = io::BuildRecord(io::ParseTable(csv, profile, "reverse.csv"), profile.repair);
  ASSERT_EQ(run.travel_direction, TravelDirection::kDecreasing);
  const Alignment a = AlignRuns(run, ref);
  double worst = 0;
  for (double xr = 507; xr <= 6504; xr += 5) worst = std::max(worst, std::abs(a.correction.OffsetAt(xr) - (true_of(xr) - xr)));
  EXPECT_LT(worst, 0.25);
  EXPECT_GT(a.correlation, 0.8);
}

TEST(Alignment, RefusesUnrelatedTrack) {
  const Truth a = MakeTruth(6000, 41), b = MakeTruth(6000, 51);
  const TrackRecord ref = Record(a, [](double x) { return x; }, 100, 5900, 0.2e-3, 7);
  const TrackRecord run = Record(b, [](double x) { return x; }, 100, 5900, 0.2e-3, 8);
  try {
    AlignRuns(run, ref);
    FAIL() << "unrelated runs aligned";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("below the threshold 0.50"), std::string::npos) << e.what();
  }
}

TEST(Alignment, RefusesRunsThatDoNotOverlap) {
  const Truth t = MakeTruth(9000, 61);
  const TrackRecord ref = Record(t, [](double x) { return x; }, 100, 3000, 0.2e-3, 9);
  const TrackRecord run = Record(t, [](double x) { return x; }, 5000, 8900, 0.2e-3, 10);
  try {
    AlignRuns(run, ref);
    FAIL() << "disjoint runs aligned";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("do not overlap"), std::string::npos) << e.what();
  }
}

TEST(Alignment, CorrectionIsPiecewiseLinearAndInvertible) {
  ChainageCorrection c;
  c.points = {{1000, 2.0, 0.9}, {2000, 4.0, 0.9}};
  EXPECT_DOUBLE_EQ(c.OffsetAt(500), 2.0);
  EXPECT_DOUBLE_EQ(c.OffsetAt(1500), 3.0);
  EXPECT_DOUBLE_EQ(c.OffsetAt(2500), 4.0);
  EXPECT_NEAR(c.Invert(c.Apply(1234.5)), 1234.5, 1e-9);
  // Resampled on aligned chainage, a sample keeps its value at its corrected position.
  TrackRecord r;
  Segment s;
  s.start_chainage_m = 1000;
  s.spacing_m = 0.25;
  for (int i = 0; i <= 4000; ++i) s.channels[Channel::kLlLeft].push_back(1e-3 * (1000 + 0.25 * i));
  r.segments.push_back(s);
  const TrackRecord al = ApplyCorrection(r, c);
  const auto& seg = al.segments.front();
  EXPECT_DOUBLE_EQ(seg.start_chainage_m, 1002.0);
  for (std::size_t i = 0; i < seg.size(); i += 97)
    EXPECT_NEAR(seg.channels.at(Channel::kLlLeft)[i], 1e-3 * c.Invert(seg.ChainageAt(i)), 1e-12);
}

}  // namespace
}  // namespace trackwave::compare
