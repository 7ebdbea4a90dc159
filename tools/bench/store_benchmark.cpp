// SPDX-License-Identifier: GPL-3.0-or-later
// Google Benchmark of what the batch's single writer does per 100 km file: encoding the sample
// blobs, and storing an analysis (its section statistics and findings). The writer is the
// serial part of `trackwave batch --jobs N`, so its cost bounds how far files in parallel go.
//   build/tools/bench/store_benchmark --file build/bench/line_100km.csv
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <iostream>

#include "pipeline.hpp"
#include "trackwave/store/database.hpp"
#include "trackwave/store/sample_codec.hpp"

namespace {
trackwave::TrackRecord g_record;

void BM_EncodeRecord(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(trackwave::store::EncodeRecord(g_record));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * g_record.SampleCount() *
                                               g_record.segments.front().channels.size()));
}
BENCHMARK(BM_EncodeRecord)->Unit(benchmark::kMillisecond);

// The analysis of the batch's bench (D1-D3 and the sensitive band, 200 m sections, table 3),
// stored in a transaction that is rolled back, so that every iteration stores the same rows.
void BM_StoreAnalysis(benchmark::State& state) {
  using namespace trackwave;
  const auto dir = std::filesystem::temp_directory_path() / ("trackwave-store-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    store::Database db((dir / "bench.db").string());
    store::RunProvenance p;
    p.source_file = "line_100km.csv";
    p.source_sha256 = "0";
    const long long run_id = db.InsertRun(p, g_record, nullptr);
    scoring::SpeedSource speeds;
    const auto result = scoring::AnalyzeRecord(g_record, bench::Table3(), {}, speeds, scoring::AnalysisOptions{});
    for (auto _ : state) {
      store::WriteTransaction tx(db);
      benchmark::DoNotOptimize(db.StoreAnalysis(run_id, result, std::nullopt, "table3", "{}"));
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * result.stats.size()));
    state.counters["rows"] = static_cast<double>(result.stats.size());
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_StoreAnalysis)->Unit(benchmark::kMillisecond);
}  // namespace

int main(int argc, char** argv) {
  std::string file = "build/bench/line_100km.csv";
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--file") == 0) file = argv[i + 1];
  const auto profile = trackwave::io::CanonicalProfile();
  g_record = trackwave::io::BuildRecord(trackwave::io::ParseFile(file, profile), profile.repair);
  std::cerr << file << ": " << g_record.SampleCount() << " samples per channel\n";
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
