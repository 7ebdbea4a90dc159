// SPDX-License-Identifier: GPL-3.0-or-later
// Google Benchmark of the time engine (issue 7 section 4) and of one threshold-table row
// (issue 11). Usage:
//   build/tools/bench/time_engine_benchmark [--benchmark_filter=...] [--benchmark_repetitions=3]
// The counter `realtime_x` is simulated seconds per CPU second of the benchmark thread (Google
// Benchmark divides rate counters by CPU time): the real-time factor on one core.
#include <benchmark/benchmark.h>

#include "sample_vehicle.hpp"

#include <cmath>

#include "trackwave/core/units.hpp"
#include "trackwave/dsp/generator.hpp"
#include "trackwave/dsp/spectra.hpp"
#include "trackwave/io/reader.hpp"
#include "trackwave/params/parameter_files.hpp"
#include "trackwave/vtsdm/response_model.hpp"
#include "trackwave/vtsdm/thresholds.hpp"

namespace {

using namespace trackwave;

using bench::Crh380;

// 2 km of TB/T 3352 ballastless-track irregularity at 0.25 m, 1.5-200 m: longitudinal level on
// each rail (independent seeds) and the centreline alignment, tapered in and out over 100 m.
const vtsdm::RailInput& Tbt3352Track() {
  static const vtsdm::RailInput in = [] {
    constexpr double kLength = 2000, kSpacing = 0.25, kTaper = 100;
    const std::size_t n = static_cast<std::size_t>(kLength / kSpacing) + 1;
    auto gen = [&](const char* model, std::uint64_t seed) {
      const auto& s = dsp::FindSpectrumModel(model);
      return dsp::GenerateIrregularity([&](double f) { return s.Density(f); }, n, kSpacing, 1 / 200.0, 1 / 1.5, seed);
    };
    vtsdm::RailInput r;
    r.spacing_m = kSpacing;
    r.left_m = gen("cn-ballastless-level", 1);
    r.right_m = gen("cn-ballastless-level", 2);
    r.lateral_m = gen("cn-ballastless-alignment", 3);
    for (std::size_t i = 0; i < n; ++i) {
      const double d = std::min(static_cast<double>(i), static_cast<double>(n - 1 - i)) * kSpacing;
      const double w = d >= kTaper ? 1.0 : 0.5 * (1 - std::cos(units::kPi * d / kTaper));
      r.left_m[i] *= w;
      r.right_m[i] *= w;
      r.lateral_m[i] *= w;
    }
    return r;
  }();
  return in;
}

// The full nonlinear model (Hertz with loss of contact, Kalker creep, Newmark) over the
// generated track at 350 km/h: flexible slab track (default CRTS III) or rigid rails.
void TimeEngine(benchmark::State& state, bool flexible) {
  vtsdm::SimulationOptions so;
  so.speed_ms = units::KmhToMs(350);
  so.flexible_track = flexible;
  double simulated = 0;
  for (auto _ : state) {
    const auto r = vtsdm::SimulateTrackInput(vtsdm::AssembledVehicle(Crh380()), Tbt3352Track(), so);
    if (!vtsdm::Usable(r.status)) state.SkipWithError(r.message.c_str());
    simulated += static_cast<double>(r.steps) * so.newmark.dt_s;
    benchmark::DoNotOptimize(r.acc_z[0].data());
  }
  state.counters["realtime_x"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["simulated_s"] = simulated / static_cast<double>(state.iterations());
}
void BM_TimeEngineFlexibleTbt3352At350(benchmark::State& state) { TimeEngine(state, true); }
void BM_TimeEngineRigidTbt3352At350(benchmark::State& state) { TimeEngine(state, false); }
BENCHMARK(BM_TimeEngineFlexibleTbt3352At350)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimeEngineRigidTbt3352At350)->Unit(benchmark::kMillisecond);

// One row of `trackwave thresholds --speeds 350` with the command's defaults: paper protocol,
// flexible track, 40-200 m at 2 mm (pruned sweep: 3 runs; refinement: up to 3), amplitudes 1-6 mm
// (the 2 mm run reused, 1 and 6 mm simulated); on one thread so that the CPU time is the work.
void BM_ThresholdRowPaperFlexible350(benchmark::State& state) {
  vtsdm::ThresholdOptions o;
  o.speeds_ms = {units::KmhToMs(350)};
  for (double l = 40; l <= 200; l += 10) o.wavelengths_m.push_back(l);
  for (double a = 1; a <= 6; a += 1) o.amplitudes_m.push_back(a * 1e-3);
  o.simulation.flexible_track = true;
  o.threads = 1;
  std::size_t runs = 0;
  o.on_progress = [&runs](std::size_t done, std::size_t) { runs = done; };
  for (auto _ : state) {
    const auto t = vtsdm::ComputeThresholds(Crh380(), o);
    benchmark::DoNotOptimize(t.rows.front().management_amplitude_rounded_m);
  }
  state.counters["runs"] = static_cast<double>(runs);
}
BENCHMARK(BM_ThresholdRowPaperFlexible350)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
