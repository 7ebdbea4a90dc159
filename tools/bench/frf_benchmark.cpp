// SPDX-License-Identifier: GPL-3.0-or-later
// Google Benchmark of the `frf` response engine (issue 7, section 4): 100 km of a generated
// TB/T 3352 track (both rails' level and the alignment, 1.5-200 m, 0.25 m spacing) at 350 km/h,
// all outputs (carbody vertical and lateral acceleration at three points, wheel loads, creep
// forces); and the same with the wheel-rail outputs from their own band (BM_FrfTwoBands*,
// since 40c1d1a). One iteration is what a user pays per speed and segment: the linearised vehicle
// assembled (a 62-state eigen-decomposition) and applied by FFT. The counter
// real_time_factor is the running time covered (100 km / 350 km/h = 1029 s) per CPU second.
//   build/tools/bench/frf_benchmark [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include "generated_track.hpp"
#include "sample_vehicle.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/response/frf_engine.hpp"
#include "trackwave/response/input.hpp"

namespace {

using namespace trackwave;

const vtsdm::RailInput& Track100km() {
  static const auto in = response::testing::GeneratedTrack(100e3, 0.25, 3352);
  return in;
}

constexpr double kSpeedKmh = 350;

// One iteration: the vehicle linearised at 350 km/h, then `apply` on the 100 km.
template <class Apply>
void Run(benchmark::State& state, Apply apply) {
  static const auto vehicle = bench::Crh380();
  const auto& in = Track100km();
  const double v = units::KmhToMs(kSpeedKmh);
  double running_s = 0;
  for (auto _ : state) {
    const vtsdm::LinearisedVehicle lv(vtsdm::AssembledVehicle(vehicle), v);
    const auto r = apply(lv, in);
    benchmark::DoNotOptimize(r.acc_z[0].data());
    benchmark::DoNotOptimize(r.acc_y[0].data());
    running_s += in.spacing_m * static_cast<double>(in.size() - 1) / v;
  }
  // Google Benchmark divides a rate by the CPU time.
  state.counters["real_time_factor"] = benchmark::Counter(running_s, benchmark::Counter::kIsRate);
}

void BM_Frf100km350(benchmark::State& state) {
  Run(state, [](const auto& lv, const auto& in) { return response::ApplyFrf(lv, in); });
}
BENCHMARK(BM_Frf100km350)->Unit(benchmark::kMillisecond);

// The same with other FFT sizes (the default is response::kFrfBlockSize).
void BM_FrfBlock(benchmark::State& state) {
  const auto block = static_cast<std::size_t>(state.range(0));
  Run(state, [block](const auto& lv, const auto& in) { return response::ApplyFrf(lv, in, block); });
}
BENCHMARK(BM_FrfBlock)->Arg(16384)->Arg(65536)->Unit(benchmark::kMillisecond);

// Two bands, as `analyze --vehicle` runs them by default: the carbody outputs from the 1.5-200 m
// input, the wheel-rail outputs from the same track generated over 3-200 m (the work does not
// depend on the values). Before 40c1d1a: a pass over each band's input, the wheel-rail
// outputs of the second taken into the first. After: both in one pass (ApplyFrfBands).
const vtsdm::RailInput& WheelTrack100km() {
  static const auto in = response::testing::GeneratedTrack(100e3, 0.25, 3352, response::kDefaultWheelMinWavelengthM);
  return in;
}

void BM_FrfTwoBandsTwoPasses100km350(benchmark::State& state) {
  const auto& wheel = WheelTrack100km();
  Run(state, [&wheel](const auto& lv, const auto& in) {
    auto r = response::ApplyFrf(lv, in);
    response::TakeWheelOutputs(r, response::ApplyFrf(lv, wheel));
    return r;
  });
}
BENCHMARK(BM_FrfTwoBandsTwoPasses100km350)->Unit(benchmark::kMillisecond);

void BM_FrfTwoBandsOnePass100km350(benchmark::State& state) {
  const auto& wheel = WheelTrack100km();
  Run(state, [&wheel](const auto& lv, const auto& in) { return response::ApplyFrfBands(lv, in, wheel); });
}
BENCHMARK(BM_FrfTwoBandsOnePass100km350)->Unit(benchmark::kMillisecond);

// The reference path: every mode in one transform of the whole record, its memory cut at
// 1e-5 (77 s) as the engine did before the slow modes were split off.
void BM_FrfDirect100km350(benchmark::State& state) {
  Run(state, [](const auto& lv, const auto& in) { return response::ApplyFrfDirect(lv, in, 1e-5); });
}
BENCHMARK(BM_FrfDirect100km350)->Unit(benchmark::kMillisecond);

void BM_LinearisedVehicle350(benchmark::State& state) {
  static const auto vehicle = bench::Crh380();
  for (auto _ : state) {
    const vtsdm::LinearisedVehicle lv(vtsdm::AssembledVehicle(vehicle), units::KmhToMs(kSpeedKmh));
    benchmark::DoNotOptimize(lv.slowest_decay_per_s());
  }
}
BENCHMARK(BM_LinearisedVehicle350)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
