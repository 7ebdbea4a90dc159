// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>

#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/dsp/fft.hpp"
#include "trackwave/dsp/generator.hpp"

namespace trackwave::dsp {
namespace {

TEST(Fft, RoundTripRestoresSignal) {
  for (std::size_t n : {7u, 64u, 1000u}) {
    RealFft fft(n);
    GaussianSource g(n);
    std::vector<double> x(n);
    for (auto& v : x) v = g.Next();
    std::copy(x.begin(), x.end(), fft.real());
    fft.Forward();
    fft.Inverse();
    // Unnormalised pair: a round trip multiplies by N; double rounding keeps ~1e-15 per value.
    for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(fft.real()[i] / n, x[i], 1e-12);
  }
}

TEST(Fft, SinusoidLandsInItsBinAndParsevalHolds) {
  const std::size_t n = 256;
  RealFft fft(n);
  for (std::size_t i = 0; i < n; ++i) fft.real()[i] = 3.0 * std::cos(2 * units::kPi * 10 * i / n);
  double energy_t = 0;
  for (std::size_t i = 0; i < n; ++i) energy_t += fft.real()[i] * fft.real()[i];
  fft.Forward();
  EXPECT_NEAR(std::abs(fft.spectrum()[10]), 3.0 * n / 2, 1e-9);
  EXPECT_NEAR(std::abs(fft.spectrum()[11]), 0.0, 1e-9);
  // Parseval for a real signal: sum x^2 = (|X_0|^2 + 2 sum_{0<k<N/2} |X_k|^2 + |X_{N/2}|^2) / N.
  double energy_f = std::norm(fft.spectrum()[0]) + std::norm(fft.spectrum()[n / 2]);
  for (std::size_t k = 1; k < n / 2; ++k) energy_f += 2 * std::norm(fft.spectrum()[k]);
  EXPECT_NEAR(energy_f / n, energy_t, 1e-9 * energy_t);
}

// FFTW wisdom (`trackwave tune-fft`): text FFTW cannot read changes nothing; tuned wisdom is
// imported, and the plans it gives compute the same transform. Size 1280 is used by no other
// test in this binary, so its plan is made after the import.
TEST(FftWisdom, TunedPlansAreImportedAndTransformTheSame) {
  EXPECT_FALSE(ImportFftWisdom("not wisdom\n"));
  const std::size_t n = 1280;
  const auto tuning = TuneFft({n}, "");
  ASSERT_EQ(tuning.sizes.size(), 1u);
  EXPECT_EQ(tuning.sizes[0].size, n);
  EXPECT_GT(tuning.sizes[0].estimate_s, 0);
  EXPECT_GT(tuning.sizes[0].measured_s, 0);
  EXPECT_NE(tuning.wisdom.find("fftw_wisdom"), std::string::npos) << tuning.wisdom;
  ASSERT_TRUE(ImportFftWisdom(tuning.wisdom));
  EXPECT_THROW(TuneFft({0}, ""), ConfigError);

  // The spectrum of a sum of two cosines against the DFT written out.
  RealFft fft(n);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = std::cos(2 * units::kPi * 7 * i / n) + 0.5 * std::cos(2 * units::kPi * 101 * i / n + 0.3);
  std::copy(x.begin(), x.end(), fft.real());
  fft.Forward();
  for (std::size_t k : {0u, 7u, 100u, 101u, 640u}) {
    std::complex<double> sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += x[i] * std::polar(1.0, -2 * units::kPi * double(k * i % n) / n);
    // Sums of 1280 terms of size 1 round to about 1e-12 in either order.
    EXPECT_NEAR(std::abs(fft.spectrum()[k] - sum), 0.0, 1e-9) << "bin " << k;
  }
}

TEST(Fft, FastSizes) {
  EXPECT_EQ(FastFftSize(1), 1u);
  EXPECT_EQ(FastFftSize(11), 12u);
  EXPECT_EQ(FastFftSize(1021), 1024u);
  EXPECT_EQ(FastFftSize(49), 49u);
}

}  // namespace
}  // namespace trackwave::dsp
