// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/dsp/fft.hpp"

#include <fftw3.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "trackwave/core/error.hpp"

namespace trackwave::dsp {

namespace {

// Owners of FFTW's plans and buffers: released on every path, exceptions included.
struct PlanDestroy {
  void operator()(fftw_plan p) const { fftw_destroy_plan(p); }
};
using PlanPtr = std::unique_ptr<std::remove_pointer_t<fftw_plan>, PlanDestroy>;
struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};
template <class T>
std::unique_ptr<T, FftwFree> FftwAlloc(std::size_t count) {
  std::unique_ptr<T, FftwFree> p(static_cast<T*>(fftw_malloc(sizeof(T) * count)));
  if (!p) throw std::bad_alloc();
  return p;
}

struct Plans {
  PlanPtr forward;
  PlanPtr inverse;
};

// FFTW's planner state: it is not thread-safe, so plans are made, and wisdom read, under one
// lock. `wise`: wisdom was imported (ImportFftWisdom), so a size it knows gets its measured plan.
struct Planner {
  std::mutex mutex;
  std::map<std::size_t, Plans> cache;
  bool wise = false;
};
Planner& ThePlanner() {
  static Planner planner;
  return planner;
}

// A plan from the wisdom if it has one for this transform, else FFTW_ESTIMATE's.
template <typename MakePlan>
PlanPtr Plan(bool wise, MakePlan make) {
  if (wise)
    if (fftw_plan p = make(FFTW_MEASURE | FFTW_WISDOM_ONLY)) return PlanPtr(p);
  return PlanPtr(make(FFTW_ESTIMATE));
}

// One pair of plans per size, made once and kept for the process: planning (and computing its
// twiddle factors) costs more than a transform of the same size. Plans are executed on each
// RealFft's own buffers through FFTW's new-array interface, which is thread-safe; fftw_malloc
// gives every buffer the alignment the plans were made for.
const Plans& PlansFor(std::size_t n) {
  Planner& planner = ThePlanner();
  std::lock_guard<std::mutex> lock(planner.mutex);
  auto it = planner.cache.find(n);
  if (it != planner.cache.end()) return it->second;
  if (n == 0 || n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::invalid_argument("RealFft: size " + std::to_string(n) + " out of FFTW's range");
  auto real = FftwAlloc<double>(n);
  auto complex = FftwAlloc<fftw_complex>(n / 2 + 1);
  const int size = static_cast<int>(n);
  Plans p{Plan(planner.wise, [&](unsigned flags) { return fftw_plan_dft_r2c_1d(size, real.get(), complex.get(), flags); }),
          Plan(planner.wise, [&](unsigned flags) { return fftw_plan_dft_c2r_1d(size, complex.get(), real.get(), flags); })};
  if (!p.forward || !p.inverse) throw std::runtime_error("FFTW could not plan a transform of size " + std::to_string(n));
  return planner.cache.emplace(n, std::move(p)).first->second;
}

// A forward and an inverse plan of `n` points made with `flags`, on their own buffers
// (FFTW_MEASURE overwrites its arrays while it plans), for timing.
struct TimedPair {
  std::unique_ptr<double, FftwFree> real;
  std::unique_ptr<fftw_complex, FftwFree> complex;
  PlanPtr forward, inverse;
  TimedPair(std::size_t n, unsigned flags) : real(FftwAlloc<double>(n)), complex(FftwAlloc<fftw_complex>(n / 2 + 1)) {
    const int size = static_cast<int>(n);
    forward.reset(fftw_plan_dft_r2c_1d(size, real.get(), complex.get(), flags));
    inverse.reset(fftw_plan_dft_c2r_1d(size, complex.get(), real.get(), flags));
    if (!forward || !inverse) throw std::runtime_error("FFTW could not plan a transform of size " + std::to_string(n));
    for (std::size_t k = 0; k < n; ++k) real.get()[k] = static_cast<double>((k * 7919) % 1000) * 1e-3;
  }
  // Seconds per forward + inverse: the least over 5 rounds of about 20 ms (the least is the
  // figure other work on the machine disturbs least).
  double Seconds() {
    using Clock = std::chrono::steady_clock;
    double best = 1e300;
    for (int round = 0; round < 5; ++round) {
      const auto t0 = Clock::now();
      std::size_t pairs = 0;
      double elapsed = 0;
      do {
        fftw_execute(forward.get());
        fftw_execute(inverse.get());
        ++pairs;
        elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      } while (elapsed < 0.02 || pairs < 2);
      best = std::min(best, elapsed / static_cast<double>(pairs));
    }
    return best;
  }
};

}  // namespace

RealFft::RealFft(std::size_t n) : n_(n) {
  const Plans& p = PlansFor(n);
  auto real = FftwAlloc<double>(n);
  auto complex = FftwAlloc<fftw_complex>(n / 2 + 1);
  forward_ = p.forward.get();
  inverse_ = p.inverse.get();
  real_ = real.release();
  complex_ = complex.release();
}

RealFft::~RealFft() {
  fftw_free(real_);
  fftw_free(complex_);
}

void RealFft::Forward() {
  fftw_execute_dft_r2c(static_cast<fftw_plan>(forward_), real_, static_cast<fftw_complex*>(complex_));
}
// c2r destroys its input; callers refill the spectrum before each inverse.
void RealFft::Inverse() {
  fftw_execute_dft_c2r(static_cast<fftw_plan>(inverse_), static_cast<fftw_complex*>(complex_), real_);
}

bool ImportFftWisdom(const std::string& wisdom) {
  Planner& planner = ThePlanner();
  std::lock_guard<std::mutex> lock(planner.mutex);
  if (!fftw_import_wisdom_from_string(wisdom.c_str())) return false;
  planner.wise = true;
  return true;
}

FftTuning TuneFft(const std::vector<std::size_t>& sizes, const std::string& known_wisdom) {
  FftTuning out;
  Planner& planner = ThePlanner();
  std::lock_guard<std::mutex> lock(planner.mutex);
  for (std::size_t n : sizes)
    if (n == 0 || n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw ConfigError("FFT size " + std::to_string(n) + ": expected 1 to " + std::to_string(std::numeric_limits<int>::max()));
  // FFTW_ESTIMATE's plans first: once wisdom is loaded an ESTIMATE request gets its plan too.
  for (std::size_t n : sizes) out.sizes.push_back({n, TimedPair(n, FFTW_ESTIMATE).Seconds(), 0.0});
  if (!known_wisdom.empty()) fftw_import_wisdom_from_string(known_wisdom.c_str());  // unreadable: replaced
  for (auto& t : out.sizes) t.measured_s = TimedPair(t.size, FFTW_MEASURE).Seconds();  // adds it to the wisdom
  char* text = fftw_export_wisdom_to_string();
  if (!text) throw std::runtime_error("FFTW could not export its wisdom");
  out.wisdom = text;
  fftw_free(text);
  return out;
}

std::size_t FastFftSize(std::size_t n) {
  for (std::size_t m = std::max<std::size_t>(n, 1);; ++m) {
    std::size_t r = m;
    for (std::size_t p : {2, 3, 5, 7})
      while (r % p == 0) r /= p;
    if (r == 1) return m;
  }
}

}  // namespace trackwave::dsp
