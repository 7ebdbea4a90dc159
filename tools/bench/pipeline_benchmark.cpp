// SPDX-License-Identifier: GPL-3.0-or-later
// Google Benchmark of the ingest + analysis pipeline. Usage:
//   build/tools/bench/pipeline_benchmark --file build/bench/line_100km.csv
#include <benchmark/benchmark.h>

#include <cstring>
#include <iostream>

#include "pipeline.hpp"
#include "trackwave/dsp/bandpass.hpp"
#include "trackwave/io/file_bytes.hpp"

namespace {
std::string g_bytes;

void BM_ParseCsv(benchmark::State& state) {
  const auto profile = trackwave::io::CanonicalProfile();
  for (auto _ : state) benchmark::DoNotOptimize(trackwave::io::ParseTable(g_bytes, profile, "bench.csv"));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * g_bytes.size()));
}
BENCHMARK(BM_ParseCsv)->Unit(benchmark::kMillisecond);

// The file as the batch reads it: streamed from disk in 1 MiB chunks, hashed (SHA-256) on the
// reading thread, parsed by range(0) threads.
std::string g_path;
void BM_ParseFile(benchmark::State& state) {
  const auto profile = trackwave::io::CanonicalProfile();
  for (auto _ : state) {
    std::string sha;
    benchmark::DoNotOptimize(trackwave::io::ParseFile(g_path, profile, static_cast<unsigned>(state.range(0)), &sha));
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * g_bytes.size()));
}
BENCHMARK(BM_ParseFile)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->UseRealTime();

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
  g_path = file;
  g_bytes = trackwave::io::ReadFileBytes(file);
  std::cerr << file << ": " << g_bytes.size() << " bytes\n";
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
