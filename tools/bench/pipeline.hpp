// SPDX-License-Identifier: GPL-3.0-or-later
// The benchmarked work, shared by pipeline_benchmark and pipeline_once: parse + validate a
// trackwave-csv file, Welch PSD of the 4 geometry channels, D1/D2/D3 (and sensitive-band)
// filtering with 200 m section statistics.
#pragma once
#include <string>

#include "trackwave/dsp/welch.hpp"
#include "trackwave/io/reader.hpp"
#include "trackwave/scoring/analysis.hpp"

namespace bench {

inline trackwave::scoring::ThresholdTable Table3() {
  return trackwave::scoring::ParseThresholdCsv(
      "speed_kmh,sensitive_wavelength_m,management_amplitude_mm\n250,80,5\n350,110,4\n500,150,3\n", "table3");
}

inline std::size_t Analyse(const trackwave::TrackRecord& rec, const trackwave::scoring::ThresholdTable& table);

/// From bytes in memory (steady-state benchmarks).
inline std::size_t RunPipeline(const std::string& bytes, const trackwave::io::ReaderProfile& profile,
                               const trackwave::scoring::ThresholdTable& table) {
  using namespace trackwave;
  return Analyse(io::BuildRecord(io::ParseTable(bytes, profile, "bench.csv"), profile.repair), table);
}

/// From the file, streamed, as `trackwave ingest` reads it.
inline std::size_t RunPipelineOnFile(const std::string& path, const trackwave::io::ReaderProfile& profile,
                                     const trackwave::scoring::ThresholdTable& table) {
  using namespace trackwave;
  return Analyse(io::BuildRecord(io::ParseFile(path, profile), profile.repair), table);
}

/// Welch PSD of the four geometry channels.
inline std::size_t Welch(const trackwave::TrackRecord& rec) {
  using namespace trackwave;
  std::size_t work = 0;
  for (Channel c : {Channel::kLlLeft, Channel::kLlRight, Channel::kAlLeft, Channel::kAlRight}) {
    std::vector<dsp::SignalPiece> pieces;
    for (const auto& s : rec.segments) pieces.push_back({s.channels.at(c).data(), s.size()});
    work += dsp::WelchPsd(pieces, 0.25, {1600, 800}).windows_used;
  }
  return work;
}

/// D1/D2/D3 and sensitive-band filtering with 200 m section statistics.
inline std::size_t Sections(const trackwave::TrackRecord& rec, const trackwave::scoring::ThresholdTable& table) {
  using namespace trackwave;
  scoring::SpeedSource speeds;
  const auto result = scoring::AnalyzeRecord(rec, table, {}, speeds, scoring::AnalysisOptions{});
  return result.stats.size();
}

inline std::size_t Analyse(const trackwave::TrackRecord& rec, const trackwave::scoring::ThresholdTable& table) {
  return Welch(rec) + Sections(rec, table);
}

}  // namespace bench
