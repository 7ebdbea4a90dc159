// SPDX-License-Identifier: GPL-3.0-or-later
// Runs the pipeline once on a file, for wall time and peak memory (tools/bench/run.sh):
//   /usr/bin/time -v build/tools/bench/pipeline_once FILE
//   build/tools/bench/pipeline_once FILE --stages   (resident memory and time after each stage)
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "pipeline.hpp"

namespace {
// Resident set now (not the peak), from /proc/self/statm, in MiB.
double ResidentMib() {
  long pages_total = 0, pages_resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages_total, &pages_resident) != 2) pages_resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1048576.0;
}
double PeakMib() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}
}  // namespace

int main(int argc, char** argv) {
  const bool stages = argc == 3 && std::strcmp(argv[2], "--stages") == 0;
  if (argc != 2 && !stages) {
    std::cerr << "usage: pipeline_once FILE [--stages]\n";
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto report = [&](const char* stage) {
    if (!stages) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%-10s %7.3f s  resident %6.1f MiB  peak %6.1f MiB\n", stage, s, ResidentMib(), PeakMib());
  };
  report("start");
  const double file_mib = static_cast<double>(std::filesystem::file_size(argv[1])) / 1048576.0;
  auto table = trackwave::io::ParseFile(argv[1], trackwave::io::CanonicalProfile());
  report("parsed");
  const auto record = trackwave::io::BuildRecord(std::move(table), trackwave::io::CanonicalProfile().repair);
  report("built");
  const std::size_t welch = bench::Welch(record);
  report("welch");
  const std::size_t work = welch + bench::Sections(record, bench::Table3());
  report("sections");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::size_t samples = 0;
  for (const auto& s : record.segments) samples += s.size() * s.channels.size();
  std::cout << "pipeline_seconds " << seconds << "\npeak_rss_mib " << PeakMib() << "\nfile_mib " << file_mib
            << "\nsamples_mib " << static_cast<double>(samples * sizeof(double)) / 1048576.0 << "\nwork " << work
            << "\n";
  return 0;
}
