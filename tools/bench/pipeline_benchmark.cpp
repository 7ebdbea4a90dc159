// SPDX-License-Identifier: GPL-3.0-or-later
// Google Benchmark of the ingest + analysis pipeline. Usage:
//   build/tools/bench/pipeline_benchmark --file build/bench/line_100km.csv
#include <benchmark/benchmark.h>

#include <cstring>
#include <iostream>

#include "pipeline.hpp"
#include "trackwave/dsp/bandpass.hpp"

namespace {
std::string g_bytes;

void BM_ParseCsv(benchmark::State& state) {
  const auto profile = trackwave::io::CanonicalProfile();
  for (auto _ : state) benchmark::DoNotOptimize(trackwave::io::ParseTable(g_bytes, profile, "bench.csv"));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * g_bytes.size()));
}
BENCHMARK(BM_ParseCsv)->Unit(benchmark::kMillisecond);

void BM_ParseAndValidate(benchmark::State& state) {
  const auto profile = trackwave::io::CanonicalProfile();
  for (auto _ : state)
    benchmark::DoNotOptimize(trackwave::io::BuildRecord(trackwave::io::ParseTable(g_bytes, profile, "bench.csv"), profile.repair));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * g_bytes.size()));
}
BENCHMARK(BM_ParseAndValidate)->Unit(benchmark::kMillisecond);

void BM_BandpassD3(benchmark::State& state) {
  const auto profile = trackwave::io::CanonicalProfile();
  const auto rec = trackwave::io::BuildRecord(trackwave::io::ParseTable(g_bytes, profile, "bench.csv"), profile.repair);
  const auto& x = rec.segments[0].channels.at(trackwave::Channel::kLlLeft);
  const auto band = *trackwave::dsp::StandardBand("D3", trackwave::Channel::kLlLeft);
  for (auto _ : state) benchmark::DoNotOptimize(trackwave::dsp::BandpassZeroPhase(x, 0.25, band));
}
BENCHMARK(BM_BandpassD3)->Unit(benchmark::kMillisecond);

void BM_Pipeline(benchmark::State& state) {
  const auto profile = trackwave::io::CanonicalProfile();
  const auto table = bench::Table3();
  for (auto _ : state) benchmark::DoNotOptimize(bench::RunPipeline(g_bytes, profile, table));
}
BENCHMARK(BM_Pipeline)->Unit(benchmark::kMillisecond);
}  // namespace

int main(int argc, char** argv) {
  std::string file = "build/bench/line_100km.csv";
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--file") == 0) file = argv[i + 1];
  g_bytes = trackwave::io::ReadFileBytes(file);
  std::cerr << file << ": " << g_bytes.size() << " bytes\n";
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
