// SPDX-License-Identifier: GPL-3.0-or-later
// Google Benchmark of the vehicle-track model. Usage:
//   build/tools/bench/vtsdm_benchmark [--benchmark_filter=...]
// 2 km runs: 10 waves of 200 m at 350 km/h (20.6 s simulated, dt = 1 ms), one core.
#include <benchmark/benchmark.h>

#include "sample_vehicle.hpp"

#include "trackwave/core/units.hpp"
#include "trackwave/io/reader.hpp"
#include "trackwave/params/parameter_files.hpp"
#include "trackwave/vtsdm/frequency_response.hpp"
#include "trackwave/vtsdm/simulation.hpp"

namespace {

using namespace trackwave;

using bench::Crh380;

void Sine2km(benchmark::State& state, bool flexible) {
  vtsdm::SimulationOptions so;
  so.speed_ms = units::KmhToMs(350);
  so.flexible_track = flexible;
  so.on_sample = [](const vtsdm::SimulationSample&) {};
  double simulated = 0;
  const vtsdm::AssembledVehicle vehicle(Crh380());
  for (auto _ : state) {
    const auto r = vtsdm::SimulateSine(vehicle, vtsdm::SineExcitation{200.0, 2e-3, 10, 0.0}, so);
    simulated += static_cast<double>(r.steps) * so.newmark.dt_s;
    benchmark::DoNotOptimize(r.max_carbody_acc_ms2);
  }
  state.counters["simulated_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
void BM_RigidTrack2km(benchmark::State& state) { Sine2km(state, false); }
void BM_FlexibleTrack2km(benchmark::State& state) { Sine2km(state, true); }
BENCHMARK(BM_RigidTrack2km)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlexibleTrack2km)->Unit(benchmark::kMillisecond);

void BM_FrequencyResponseSweep(benchmark::State& state) {
  // 3 speeds x 17 wavelengths (40-200 m), as the steady protocol does.
  for (auto _ : state) {
    double sum = 0;
    const vtsdm::AssembledVehicle vehicle(Crh380());  // once per sweep, as ComputeThresholds does
    for (double kmh : {250.0, 350.0, 500.0})
      for (double l = 40; l <= 200; l += 10) sum += vtsdm::VerticalAccelerationPerAmplitude(vehicle, units::KmhToMs(kmh), l);
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_FrequencyResponseSweep)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
