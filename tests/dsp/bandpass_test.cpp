// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>

#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/dsp/bandpass.hpp"
#include "trackwave/dsp/generator.hpp"
#include "trackwave/dsp/spectra.hpp"

namespace trackwave::dsp {
namespace {

// Amplitude of the filtered sinusoid over the middle of a long record, away from the ends.
double FilteredAmplitude(double lambda, const Band& band, double dx = 0.25) {
  const double length = 40 * band.max_wavelength_m;
  const auto n = static_cast<std::size_t>(length / dx);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = std::sin(2 * units::kPi * dx * i / lambda);
  const auto y = BandpassZeroPhase(x, dx, band);
  double peak = 0;
  for (std::size_t i = n / 4; i < 3 * n / 4; ++i) peak = std::max(peak, std::abs(y[i]));
  return peak;
}

TEST(Bandpass, StandardBands) {
  EXPECT_DOUBLE_EQ(StandardBand("D3", Channel::kLlLeft)->max_wavelength_m, 150.0);
  EXPECT_DOUBLE_EQ(StandardBand("D3", Channel::kAlRight)->max_wavelength_m, 200.0);
  EXPECT_DOUBLE_EQ(StandardBand("CN42", Channel::kLlLeft)->min_wavelength_m, 1.5);
  EXPECT_DOUBLE_EQ(ParseBand("55:220", Channel::kLlLeft).max_wavelength_m, 220.0);
  EXPECT_THROW(ParseBand("220:55", Channel::kLlLeft), ConfigError);
  EXPECT_THROW(ParseBand("D4", Channel::kLlLeft), ConfigError);
}

TEST(Bandpass, LabelsPrintTheRangeOnce) {
  EXPECT_EQ(StandardBand("D3", Channel::kLlLeft)->Label(), "D3 (70-150 m)");
  EXPECT_EQ(ParseBand("40:120", Channel::kLlLeft).Label(), "40-120 m");
  EXPECT_EQ(ParseBand("40:120", Channel::kLlLeft).name, "40-120m");  // the stored name is unchanged
  EXPECT_EQ(Band::Range(1.5, 200).Label(), "1.5-200 m");
  EXPECT_EQ((Band{"S110", 55, 220}).Label(), "S110 (55-220 m)");
}

TEST(Bandpass, GainAtEdgesAndInPassBand) {
  for (const char* name : {"D1", "D2", "D3"}) {
    const Band b = *StandardBand(name, Channel::kLlLeft);
    // Analytic gain: -3 dB at each edge (the other edge's factor is within 0.1 % of 1 for
    // these bands, whose edges are at least 2.1x apart: (1/2.1)^8 / 2 < 0.001).
    EXPECT_NEAR(BandpassGain(1.0 / b.max_wavelength_m, b), 1 / std::sqrt(2.0), 1e-3) << name;
    EXPECT_NEAR(BandpassGain(1.0 / b.min_wavelength_m, b), 1 / std::sqrt(2.0), 1e-3) << name;
    // Filtered sinusoids: the frequency-domain filter is exact for periodic inputs; a finite
    // record leaks slightly, 1 % covers it.
    EXPECT_NEAR(FilteredAmplitude(b.max_wavelength_m, b), BandpassGain(1.0 / b.max_wavelength_m, b), 0.01) << name;
    EXPECT_NEAR(FilteredAmplitude(b.min_wavelength_m, b), BandpassGain(1.0 / b.min_wavelength_m, b), 0.01) << name;
    const double mid = std::sqrt(b.min_wavelength_m * b.max_wavelength_m);
    EXPECT_NEAR(FilteredAmplitude(mid, b), BandpassGain(1.0 / mid, b), 0.01) << name;
    // Pass band: D1 and D2 are wide enough for a gain above 0.98 at their geometric centre; the
    // narrow D3 (edges 2.14x apart) keeps 0.955 there with 4th-order edges.
    EXPECT_GT(BandpassGain(1.0 / mid, b), std::string(name) == "D3" ? 0.95 : 0.98) << name;
    // An octave outside the band: 4th order gives 1/sqrt(1 + 2^8) = 0.062.
    EXPECT_NEAR(BandpassGain(0.5 / b.max_wavelength_m, b), 1 / std::sqrt(257.0), 2e-3) << name;
  }
}

TEST(Bandpass, ZeroPhaseKeepsPeakInPlaceAndMasks) {
  const double dx = 0.25;
  const std::size_t n = 8000;
  std::vector<double> x(n, 0.0);
  // A symmetric 10 m cosine bump at 1000 m: a zero-phase filter keeps it centred there.
  for (std::size_t i = 0; i < n; ++i) {
    const double s = i * dx - 1000.0;
    if (std::abs(s) < 5.0) x[i] = 0.5 * (1 + std::cos(units::kPi * s / 5.0));
  }
  x[100] = std::nan("");
  const auto y = BandpassZeroPhase(x, dx, *StandardBand("D1", Channel::kLlLeft));
  std::size_t imax = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isnan(y[i]) && y[i] > y[imax]) imax = i;
  EXPECT_EQ(imax, 4000u);
  EXPECT_TRUE(std::isnan(y[100]));
  EXPECT_FALSE(std::isnan(y[101]));
}

// Long records are filtered in overlap-save blocks. The blocks truncate the impulse response
// where its exponential part is below e^-30 (9e-14) and its 1/j^2 part (from the gain's corner
// at the Nyquist frequency) is about 1e-11, and they sample the gain on their own bins; so they
// must give the one-transform result to 2e-11 of the output's largest value (measured: D1 1.2e-11
// in the smallest blocks, 3.8e-12 in the default ones, the long-wave bands 1e-15), far below
// anything a millimetre-scale report shows. Bands reaching closer to the Nyquist wavelength
// have a larger corner: CN42 (1.5 m at 0.25 m spacing, measured 6.5e-11) is held to 1e-9.
TEST(Bandpass, BlocksMatchOneTransform) {
  const double dx = 0.25;
  const auto& model = FindSpectrumModel("cn-ballastless-level");
  auto x = GenerateIrregularity([&](double f) { return model.Density(f); }, 100003, dx, 1.0 / 250.0, 1.0 / 2.0, 7);
  for (std::size_t i = 40000; i < 40100; ++i) x[i] = std::nan("");  // a masked stretch across a block edge
  x[65536] = std::nan("");
  x[0] = std::nan("");
  const std::vector<Band> bands = {*StandardBand("D1", Channel::kLlLeft), *StandardBand("D2", Channel::kLlLeft),
                                   *StandardBand("D3", Channel::kLlLeft), ParseBand("55:220", Channel::kLlLeft)};
  const auto whole = BandpassZeroPhaseMany(x, dx, bands, 4, 0);
  // Default blocks (65536 points, two of them here) and small ones (many blocks, D1 alone).
  const auto blocks = BandpassZeroPhaseMany(x, dx, bands, 4);
  const auto small = BandpassZeroPhaseMany(x, dx, {bands[0]}, 4, 4096);
  auto compare = [&](const std::vector<double>& a, const std::vector<double>& b, const std::string& what,
                     double tolerance) {
    double scale = 0, worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(std::isnan(a[i]), std::isnan(b[i])) << what << " at " << i;
      if (std::isnan(a[i])) continue;
      scale = std::max(scale, std::abs(a[i]));
      worst = std::max(worst, std::abs(a[i] - b[i]));
    }
    EXPECT_LT(worst, tolerance * scale) << what << ": worst difference " << worst << " of " << scale;
  };
  for (std::size_t b = 0; b < bands.size(); ++b) compare(whole[b], blocks[b], bands[b].Label(), 2e-11);
  // The reflection padding follows the longest band of a call, so D1 alone has its own reference.
  compare(BandpassZeroPhaseMany(x, dx, {bands[0]}, 4, 0)[0], small[0], "D1 in small blocks", 2e-11);
  const Band cn42 = *StandardBand("CN42", Channel::kLlLeft);
  compare(BandpassZeroPhaseMany(x, dx, {cn42}, 4, 0)[0], BandpassZeroPhaseMany(x, dx, {cn42}, 4)[0], "CN42", 1e-9);
}

TEST(Bandpass, RejectsBandBelowNyquist) {
  std::vector<double> x(100, 0.0);
  EXPECT_THROW(BandpassZeroPhase(x, 1.0, Band{"x", 1.5, 42}), NumericalError);
}

}  // namespace
}  // namespace trackwave::dsp
