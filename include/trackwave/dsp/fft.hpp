// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// A real-to-complex FFT of fixed size over FFTW (Frigo & Johnson 2005). Plans are made once
/// per size under a global lock (FFTW's planner is not thread-safe) and reused; each RealFft
/// owns its buffers, so instances can run on several threads. A plan comes from FFTW wisdom
/// when some has been imported (ImportFftWisdom) that knows the size, else from FFTW_ESTIMATE.
#include <complex>
#include <cstddef>
#include <string>
#include <vector>

namespace trackwave::dsp {

class RealFft {
 public:
  explicit RealFft(std::size_t n);
  ~RealFft();
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  std::size_t size() const { return n_; }
  /// The time-domain buffer of n samples (forward input, inverse output).
  double* real() { return real_; }
  /// The n/2+1 spectrum bins (forward output, inverse input).
  std::complex<double>* spectrum() { return reinterpret_cast<std::complex<double>*>(complex_); }
  /// X_k = sum_n x_n exp(-2 pi i k n / N), unnormalised.
  void Forward();
  /// x_n = sum_k X_k exp(+2 pi i k n / N), unnormalised (a round trip multiplies by N).
  void Inverse();

 private:
  std::size_t n_;
  double* real_;
  void* complex_;
  void* forward_;
  void* inverse_;
};

/// FFTW wisdom: the plans FFTW_MEASURE found fastest on a machine, as FFTW's text (kept in a
/// file by app::TuneFftWisdom, `trackwave tune-fft`). ESTIMATE's guess is up to about 1.8x
/// slower for the band-pass blocks (docs/performance.md). Transforms from either plan are the
/// same to rounding (about 1e-16 relative), not bit for bit.
///
/// Adds `wisdom` to FFTW's (call it before the first transform: later plans of the sizes it
/// knows come from it). False, and nothing changed, when FFTW cannot read it (not wisdom, or
/// another FFTW version's).
bool ImportFftWisdom(const std::string& wisdom);

struct TunedFft {
  std::size_t size;
  double estimate_s;  ///< a forward + inverse pair with FFTW_ESTIMATE's plans
  double measured_s;  ///< the same with FFTW_MEASURE's
};
struct FftTuning {
  std::vector<TunedFft> sizes;
  std::string wisdom;  ///< all of FFTW's wisdom afterwards: `known_wisdom` and these sizes
};

/// Times FFTW_ESTIMATE's plans for `sizes`, adds `known_wisdom` (if FFTW can read it), then
/// measures plans for `sizes` (FFTW_MEASURE: seconds per size at 65536 points). Call it before
/// any ImportFftWisdom (estimate_s would time the wisdom's plans). Throws ConfigError for a
/// size FFTW cannot take.
FftTuning TuneFft(const std::vector<std::size_t>& sizes, const std::string& known_wisdom);

/// The smallest size >= n whose factors are 2, 3, 5 and 7 (fast for FFTW).
std::size_t FastFftSize(std::size_t n);

}  // namespace trackwave::dsp
