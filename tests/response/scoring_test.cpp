// SPDX-License-Identifier: GPL-3.0-or-later
// Response scoring (response::ScoreResponse): the `auto` engine, and the measured carbody
// acceleration beside the predicted one.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../vtsdm/sample_vehicle.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/dsp/generator.hpp"
#include "trackwave/dsp/spectra.hpp"
#include "trackwave/response/scoring.hpp"

namespace trackwave::response {
namespace {

using vtsdm::testing::Crh380;

constexpr double kH = 0.25;

// 4 km of track: a 0.3 mm, 23 m background wave on both rails and, between 1700 and 2500 m, a
// Hann-windowed 110 m wave of 5 mm (the sensitive wavelength at 350 km/h): the sections over
// it exceed the watch level (0.8 m/s^2), the others stay far below it.
TrackRecord DefectRecord() {
  Segment s;
  s.start_chainage_m = 0;
  s.spacing_m = kH;
  const std::size_t n = 16001;
  for (Channel c : {Channel::kLlLeft, Channel::kLlRight, Channel::kAlLeft, Channel::kAlRight}) s.channels[c].resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = s.ChainageAt(i);
    double z = 0.3e-3 * std::sin(2 * units::kPi * x / 23);
    if (x > 1700 && x < 2500) z += 5e-3 * 0.5 * (1 - std::cos(2 * units::kPi * (x - 1700) / 800)) * std::sin(2 * units::kPi * x / 110);
    s.channels[Channel::kLlLeft][i] = s.channels[Channel::kLlRight][i] = z;
    s.channels[Channel::kAlLeft][i] = s.channels[Channel::kAlRight][i] = 0.5e-3 * std::sin(2 * units::kPi * x / 70);
  }
  TrackRecord r;
  r.segments.push_back(std::move(s));
  return r;
}

ResponseOptions Options(Engine e, bool flexible) {
  ResponseOptions o;
  o.vehicle = Crh380();
  o.vehicle_name = "crh380";
  o.engine = e;
  o.flexible_track = flexible;
  o.track_name = flexible ? "flexible" : "rigid";
  o.speeds.fixed_speed_ms = units::KmhToMs(350);
  o.input.band = dsp::Band{"1.5-200m", 1.5, 200};
  return o;
}

TEST(ResponseScoring, ASectionWhoseLevelIsMissingOverTheDefectIsNoDataNotOk) {
  // Both rails' level missing over 1800-2340 m, where the 5 mm defect is: the model would run
  // over the straight line that bridges the dropout and call the track good.
  TrackRecord r = DefectRecord();
  auto& seg = r.segments[0];
  for (std::size_t i = 0; i < seg.size(); ++i) {
    const double x = seg.ChainageAt(i);
    if (x >= 1800 && x < 2340)
      seg.channels[Channel::kLlLeft][i] = seg.channels[Channel::kLlRight][i] = std::nan("");
  }
  const auto res = ScoreResponse(r, Options(Engine::kFrf, false));
  int checked = 0;
  for (const auto& s : res.sections) {
    if (s.section_start_m == 1800 || s.section_start_m == 2000) {  // all bridged
      EXPECT_EQ(s.status, SectionStatus::kNoData) << s.section_start_m << ": " << s.reason;
      EXPECT_NE(s.reason.find("bridged over missing geometry: 0 % measured, at least 50 % needed"), std::string::npos)
          << s.reason;
      ++checked;
    }
    if (s.section_start_m == 2200) {  // 140 of 200 m bridged: 30 % measured
      EXPECT_EQ(s.status, SectionStatus::kNoData) << s.reason;
      ++checked;
    }
    if (s.section_start_m == 2400) {  // measured again
      EXPECT_EQ(s.status, SectionStatus::kScored) << s.reason;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 4);
}

TEST(ResponseScoring, AutoRerunsExactlyTheWatchSectionsWithTheTimeEngine) {
  const TrackRecord r = DefectRecord();
  // Flexible track: there frf (rigid rails) and time differ by about 1 %, so the test can tell
  // whose values a section carries.
  const auto frf = ScoreResponse(r, Options(Engine::kFrf, true));
  const auto time = ScoreResponse(r, Options(Engine::kTime, true));
  const auto aut = ScoreResponse(r, Options(Engine::kAuto, true));
  ASSERT_EQ(aut.sections.size(), frf.sections.size());
  int rerun = 0, scored = 0;
  for (std::size_t k = 0; k < aut.sections.size(); ++k) {
    const auto& a = aut.sections[k];
    const auto& f = frf.sections[k];
    const auto& t = time.sections[k];
    ASSERT_EQ(a.status, f.status) << a.section_start_m;
    if (a.status != SectionStatus::kScored) continue;
    ++scored;
    if (f.severity > 0) {
      ++rerun;
      EXPECT_EQ(a.engine, "time") << a.section_start_m;
      EXPECT_DOUBLE_EQ(a.frf_max_acc_z_ms2, f.max_acc_z_ms2[0]);
      // The time engine over a window of the segment (lead-in and the vehicle's memory on each
      // side) against over the whole segment: the same to the start transient left after the
      // settling length, below 1e-3 of the response (the window's design); 0.2 % covers it with
      // the Newton tolerance, and is 5 times below the frf-time difference checked next.
      EXPECT_NEAR(a.max_acc_z_ms2[0], t.max_acc_z_ms2[0], 2e-3 * t.max_acc_z_ms2[0]) << a.section_start_m;
      // Unloading carries the wheel-on-track modes, which the windowed run meets with another
      // start of the flexible track's moving mesh: measured 0.0025 of 0.08; 0.005 allowed.
      EXPECT_NEAR(a.max_unloading_ratio, t.max_unloading_ratio, 5e-3) << a.section_start_m;
      EXPECT_GT(a.max_rail_deflection_m, 0);  // flexible track values, not the frf engine's 0
      EXPECT_GT(std::abs(f.max_acc_z_ms2[0] - t.max_acc_z_ms2[0]), std::abs(a.max_acc_z_ms2[0] - t.max_acc_z_ms2[0]))
          << a.section_start_m;
    } else {
      EXPECT_EQ(a.engine, "frf") << a.section_start_m;
      EXPECT_EQ(a.max_acc_z_ms2[0], f.max_acc_z_ms2[0]) << a.section_start_m;
      EXPECT_EQ(a.max_acc_y_ms2[0], f.max_acc_y_ms2[0]) << a.section_start_m;
      EXPECT_EQ(a.frf_max_acc_z_ms2, 0);
    }
  }
  // The record is built so that some, not all, sections reach the watch level.
  EXPECT_GE(rerun, 2);
  EXPECT_LE(rerun, scored - 5);
  EXPECT_EQ(aut.findings.size(), static_cast<std::size_t>(rerun) - static_cast<std::size_t>(std::count_if(
                                      aut.sections.begin(), aut.sections.end(),
                                      [](const SectionResponse& s) { return s.status == SectionStatus::kScored && s.severity == 0 && s.frf_max_acc_z_ms2 > 0; })));
}

TEST(ResponseScoring, MeasuredCarbodyAccelerationIsComparedWithThePrediction) {
  TrackRecord r = DefectRecord();
  // First a known signal: a 0.3 m/s^2, 110 m sine. The measured channel is band-filtered like
  // the geometry (1.5-200 m, order 4): at 110 m the gain is 1/sqrt(1 + (110/200)^8) = 0.9958, so
  // the section maximum is 0.2987 m/s^2; 0.5 % covers the sampled peak (0.25 m of 110 m: 2.6e-4).
  const std::size_t n = r.segments[0].size();
  auto& acc = r.segments[0].channels[Channel::kAccZ];
  acc.resize(n);
  for (std::size_t i = 0; i < n; ++i) acc[i] = 0.3 * std::sin(2 * units::kPi * r.segments[0].ChainageAt(i) / 110);
  const auto known = ScoreResponse(r, Options(Engine::kFrf, false));
  int checked = 0;
  for (const auto& s : known.sections) {
    if (s.status != SectionStatus::kScored) {
      EXPECT_FALSE(s.measured_max_acc_z_ms2.has_value());
      continue;
    }
    ASSERT_TRUE(s.measured_max_acc_z_ms2.has_value()) << s.section_start_m;
    EXPECT_NEAR(*s.measured_max_acc_z_ms2, 0.2987, 0.005 * 0.2987) << s.section_start_m;
    EXPECT_FALSE(s.measured_max_acc_y_ms2.has_value());  // no acc_y channel
    ++checked;
  }
  EXPECT_GE(checked, 10);

  // Then the prediction itself, halved, as the "measurement": the section maximum is half the
  // predicted one and the correlation 1; negated, -1. The predicted series is band-limited
  // (the input is), so the filter changes it by its pass-band ripple only: 3 % and 0.99.
  const auto& series = known.series.at(0);
  ASSERT_EQ(series.acc_z_ms2.size(), n);
  for (double sign : {0.5, -0.5}) {
    for (std::size_t i = 0; i < n; ++i) acc[i] = sign * series.acc_z_ms2[i];
    const auto m = ScoreResponse(r, Options(Engine::kFrf, false));
    for (const auto& s : m.sections) {
      if (s.status != SectionStatus::kScored) continue;
      ASSERT_TRUE(s.measured_max_acc_z_ms2 && s.measured_corr_z) << s.section_start_m;
      EXPECT_NEAR(*s.measured_max_acc_z_ms2, 0.5 * s.max_acc_z_ms2[0], 0.03 * 0.5 * s.max_acc_z_ms2[0])
          << s.section_start_m;
      if (sign > 0) EXPECT_GT(*s.measured_corr_z, 0.99) << s.section_start_m;
      else EXPECT_LT(*s.measured_corr_z, -0.99) << s.section_start_m;
    }
  }
}

TEST(ResponseScoring, MeanComfortIsGivenWhereTheSectionHoldsFiveMinutes) {
  // Default 200 m sections at 350 km/h last 2 s: N_MV is null with the reason. A 10 km section
  // (the longest sections allowed) at 100 km/h (9.8 km scored, 353 s) holds one 5-minute period.
  const TrackRecord r = DefectRecord();
  const auto short_sections = ScoreResponse(r, Options(Engine::kFrf, false));
  for (const auto& s : short_sections.sections) {
    if (s.status != SectionStatus::kScored) continue;
    EXPECT_TRUE(std::isnan(s.n_mv));
    EXPECT_NE(s.n_mv_reason.find("needs 300 s"), std::string::npos) << s.n_mv_reason;
  }
  TrackRecord longer;
  Segment seg;
  seg.spacing_m = kH;
  const std::size_t n = 41601;  // 0-10 400 m
  for (Channel c : {Channel::kLlLeft, Channel::kLlRight, Channel::kAlLeft, Channel::kAlRight}) seg.channels[c].resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = seg.ChainageAt(i);
    // 1 Hz vertical and 0.8 Hz lateral at 100 km/h: whole periods in every 5 s interval.
    const double v = units::KmhToMs(100);
    seg.channels[Channel::kLlLeft][i] = 2e-3 * std::sin(2 * units::kPi * x / v);
    seg.channels[Channel::kLlRight][i] = 2e-3 * std::sin(2 * units::kPi * x / v + 0.5);
    seg.channels[Channel::kAlLeft][i] = seg.channels[Channel::kAlRight][i] = 1e-3 * std::sin(2 * units::kPi * 0.8 * x / v);
  }
  longer.segments.push_back(seg);
  auto o = Options(Engine::kFrf, false);
  o.speeds.fixed_speed_ms = units::KmhToMs(100);
  o.sections.section_m = 10000;
  const auto a = ScoreResponse(longer, o);
  ASSERT_FALSE(a.sections.empty());
  const auto& s = a.sections[0];
  ASSERT_EQ(s.status, SectionStatus::kScored) << s.reason;
  ASSERT_TRUE(std::isfinite(s.n_mv)) << s.n_mv_reason;
  EXPECT_DOUBLE_EQ(s.n_mv, 6 * std::hypot(s.a_zp95_ms2, s.a_yp95_ms2));
  // Steady sinusoids of whole periods in 5 s: every 5-s value equals the section's weighted
  // r.m.s., so a_P95 does too (an interval is 556 samples = 5.004 s: 1 % covers the rest).
  EXPECT_NEAR(s.a_zp95_ms2, s.wb_rms_z_ms2, 0.01 * s.wb_rms_z_ms2);
  EXPECT_NEAR(s.a_yp95_ms2, s.wd_rms_y_ms2, 0.01 * s.wd_rms_y_ms2);
}

// A stationary random track (TB/T 3352 ballastless level and alignment spectra, 1.5-200 m; the
// rails share 80 % of their level variance) of `length_m` from chainage 0.
TrackRecord RandomTrack(double length_m, std::uint64_t seed) {
  const std::size_t n = static_cast<std::size_t>(length_m / kH) + 1;
  const auto& level = dsp::FindSpectrumModel("cn-ballastless-level");
  const auto& align = dsp::FindSpectrumModel("cn-ballastless-alignment");
  auto gen = [&](const dsp::SpectrumModel& m, std::uint64_t k) {
    return dsp::GenerateIrregularity([&](double f) { return m.Density(f); }, n, kH, 1 / 200.0, 1 / 1.5, seed * 10 + k);
  };
  const auto c = gen(level, 0), l = gen(level, 1), r = gen(level, 2), a = gen(align, 3);
  Segment s;
  s.spacing_m = kH;
  for (Channel ch : {Channel::kLlLeft, Channel::kLlRight, Channel::kAlLeft, Channel::kAlRight}) s.channels[ch].resize(n);
  const double p = std::sqrt(0.8), q = std::sqrt(0.2);
  for (std::size_t i = 0; i < n; ++i) {
    s.channels[Channel::kLlLeft][i] = p * c[i] + q * l[i];
    s.channels[Channel::kLlRight][i] = p * c[i] + q * r[i];
    s.channels[Channel::kAlLeft][i] = s.channels[Channel::kAlRight][i] = a[i];
  }
  TrackRecord rec;
  rec.segments.push_back(std::move(s));
  return rec;
}

TrackRecord CutFrom(const TrackRecord& r, double from_m) {
  TrackRecord c = r;
  auto& s = c.segments[0];
  const auto i0 = static_cast<std::size_t>(std::llround((from_m - s.start_chainage_m) / s.spacing_m));
  for (auto& [ch, x] : s.channels) x.erase(x.begin(), x.begin() + static_cast<long>(i0));
  s.start_chainage_m = from_m;
  return c;
}

// The first scored section after a lead-in used to read about half the acceleration of the
// track further on: the CRH380's carbody bounce (0.92 Hz, damping ratio 0.038) builds up with a
// time constant of 4.5 s, 440 m at 350 km/h, and a 200 m lead-in left it at 40-70 % of its
// steady response (the first 200 m section after a 200 m taper averaged 0.73 of the same
// section of an uncut record over 8 seeds, 0.35-1.24). Sections are now scored from 10.4 s (2.3
// time constants, 90 % built up) after the lead-in.
TEST(ResponseScoring, FirstScoredSectionAfterALeadInReadsAsTheTrackFurtherOn) {
  auto o = Options(Engine::kFrf, false);
  o.input.band.reset();  // the default band, as a user gets it
  double sum = 0, sum_median = 0;
  const int seeds = 8;
  for (int seed = 1; seed <= seeds; ++seed) {
    const TrackRecord full = RandomTrack(10000, seed);
    const TrackRecord cut = CutFrom(full, 4000);
    const auto a = ScoreResponse(full, o), b = ScoreResponse(cut, o);
    ASSERT_GT(b.settle_m, 900);
    std::vector<double> rest;
    const SectionResponse* first = nullptr;
    for (const auto& s : b.sections)
      if (s.status == SectionStatus::kScored && s.valid_fraction == 1.0) {
        if (!first) first = &s;
        else rest.push_back(s.max_acc_z_ms2[0]);
      }
    ASSERT_TRUE(first);
    EXPECT_GE(first->section_start_m, 4000 + b.lead_in_m + b.settle_m - 200);
    const SectionResponse* same = nullptr;
    for (const auto& s : a.sections)
      if (s.section_start_m == first->section_start_m) same = &s;
    ASSERT_TRUE(same && same->status == SectionStatus::kScored);
    const double ratio = first->max_acc_z_ms2[0] / same->max_acc_z_ms2[0];
    std::nth_element(rest.begin(), rest.begin() + static_cast<long>(rest.size() / 2), rest.end());
    const double to_median = first->max_acc_z_ms2[0] / rest[rest.size() / 2];
    std::printf("seed %d: first scored section %.0f m: %.3f of the uncut record's, %.3f of the median section\n", seed,
                first->section_start_m, ratio, to_median);
    // 90 % built up: the transient left is at most 10 % of the bounce's share of the response.
    EXPECT_NEAR(ratio, 1.0, 0.1) << "seed " << seed;
    sum += ratio;
    sum_median += to_median;
  }
  EXPECT_NEAR(sum / seeds, 1.0, 0.03);
  // Against the median of the following sections (the section maximum of a random track varies
  // by +-50 % from section to section, so only the mean over the seeds is tested): before, the
  // first section after the lead-in averaged 0.79 of the median (9 seeds).
  EXPECT_NEAR(sum_median / seeds, 1.0, 0.15);
}

TEST(ResponseScoring, SectionsWhoseRunLeftTheModelAreMarkedOutsideModelNotNotConverged) {
  // A flange clearance of 1 um: the 0.5 mm alignment wave moves every wheelset further than
  // that relative to the track (by tenths of a millimetre), so each time-engine run leaves the
  // model's range of validity (docs/model.md) and its sections must read outside_model, with
  // the run's message as the reason, counted apart from not_converged. Before, they read
  // not_converged.
  const TrackRecord r = DefectRecord();
  for (Engine e : {Engine::kTime, Engine::kAuto}) {
    auto o = Options(e, false);
    o.vehicle.flange_clearance_m = 1e-6;
    const auto a = ScoreResponse(r, o);
    long long outside = 0, scored = 0;
    for (const auto& s : a.sections) {
      EXPECT_NE(s.status, SectionStatus::kNotConverged) << s.section_start_m << ": " << s.reason;
      if (s.status == SectionStatus::kScored) ++scored;
      if (s.status != SectionStatus::kOutsideModel) continue;
      ++outside;
      EXPECT_EQ(s.reason.rfind("time engine: wheelset ", 0), 0u) << s.reason;
      EXPECT_NE(s.reason.find("beyond the flange clearance of 0.0 mm"), std::string::npos) << s.reason;
    }
    EXPECT_EQ(a.outside_model_sections, outside);
    EXPECT_EQ(a.not_converged_sections, 0);
    if (e == Engine::kTime) {
      EXPECT_GE(outside, 5);  // every section past the lead-in and settling length
      EXPECT_EQ(scored, 0);
    } else {
      // auto: only the sections at or above the watch level go to the time engine.
      EXPECT_GE(outside, 2);
      EXPECT_GE(scored, 5);
    }
    bool warned = false;
    for (const auto& w : a.warnings)
      warned |= w.find(fmt::format("{} sections not scored (outside_model)", outside)) != std::string::npos;
    EXPECT_TRUE(warned) << ::testing::PrintToString(a.warnings);
  }
  // Newton failing inside the clearance stays not_converged, counted on its own.
  auto o = Options(Engine::kTime, false);
  o.newmark.max_iterations = 1;
  const auto a = ScoreResponse(r, o);
  long long not_converged = 0;
  for (const auto& s : a.sections) {
    EXPECT_NE(s.status, SectionStatus::kOutsideModel) << s.section_start_m << ": " << s.reason;
    not_converged += s.status == SectionStatus::kNotConverged;
  }
  EXPECT_GE(not_converged, 5);
  EXPECT_EQ(a.not_converged_sections, not_converged);
  EXPECT_EQ(a.outside_model_sections, 0);
}

TEST(ResponseScoring, ARecordWithoutSegmentsIsAnErrorAsInTheGeometryAnalysis) {
  // One section grid for both scorings (scoring::MakeSectionGrid): no samples, no sections.
  EXPECT_THROW(ScoreResponse(TrackRecord{}, Options(Engine::kFrf, false)), InputError);
}

}  // namespace
}  // namespace trackwave::response
