// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Use case: ingest a recording-car export with its provenance. Reading and repairing
/// (PrepareRun) needs no database, so a batch can do it on several threads and store on one.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "trackwave/core/record.hpp"
#include "trackwave/dsp/bandpass.hpp"
#include "trackwave/dsp/chord.hpp"
#include "trackwave/io/profile.hpp"
#include "trackwave/scoring/analysis.hpp"
#include "trackwave/store/database.hpp"

namespace trackwave::app {

/// Metadata given by the user (line, track, vehicle, ...): overrides the file's own.
using MetadataOverrides = std::map<std::string, std::string>;

/// How much of a standard band (EN 13848-1 D1-D3) a run resolves; D3 once per channel group
/// the run has (70-150 m longitudinal level, 70-200 m alignment).
struct BandResolution {
  dsp::Band band;
  std::string group;  ///< "longitudinal level", "alignment", or "" for D1/D2 (both groups)
  /// scoring::BandCoverage: the share of the band's octaves inside the range (analyze's measure).
  double coverage = 0;
  /// "resolved" (1), "partly resolved" (analysed with a warning), "not resolved" (below
  /// scoring::kMinBandCoverage: analyze shows n/a).
  const char* Coverage() const;
  bool Resolved() const { return coverage >= 1.0 - 1e-9; }
  std::string Label() const;  ///< "D1 (3-25 m)", "D3 alignment (70-200 m)"
};

/// The standard bands against `range`, for the channel groups `record` has.
std::vector<BandResolution> ResolvedBands(const dsp::WavelengthRange& range, const TrackRecord& record);

/// The bands not fully resolved, as ingest's `bands:` line names them ("D3 alignment (70-200 m)
/// partly resolved"); empty when every band is resolved.
std::vector<std::string> UnresolvedBands(const std::vector<BandResolution>& bands);
/// Every band as JSON: [{"band", "group", "wavelength_m": [min, max], "coverage", "coverage_share"}]
/// (ingest's and batch's --format json).
nlohmann::json BandsJson(const std::vector<BandResolution>& bands);

/// A file read, validated and repaired, with its provenance: ready to store.
struct PreparedRun {
  store::RunProvenance provenance;
  TrackRecord record;
  /// The record's sample blobs (store::EncodeRecord) when made before storing, e.g. on a
  /// batch worker rather than by the single writer; empty: the store encodes.
  store::EncodedRecord encoded;
  /// What the run resolves (stored as runs.resolvable_min/max_wavelength_m; may be Empty()).
  dsp::WavelengthRange resolvable{0, 0, ""};
  std::vector<BandResolution> bands;  ///< ResolvedBands(resolvable, record)
  /// What the geometry channels really contain (scoring::EstimateRecordContent), stored as run_content.
  std::vector<scoring::ChannelContent> content;
};

/// Reads, validates and repairs `path` with `profile`; no database. The SHA-256 of the file
/// is computed from the parse's reads unless `sha256` is given. The parse uses
/// `parse_threads` threads (0: the machine's cores). Throws InputError on bad data (naming the
/// file, line, column and value).
/// The content is estimated against `reference_spectrum` (dsp::ReferenceSpectrumFamilies).
/// `overrides["speed_unit"]` (--speed-unit km/h|m/s) is the unit of the file's speed channel:
/// applied and recorded as confirmed (app::ApplySpeedUnit); otherwise, with a line speed in
/// `line_speed` (a line-speed file or one speed), the channel is checked against it
/// (app::CheckSpeedUnit).
PreparedRun PrepareRun(const std::string& path, const io::ReaderProfile& profile,
                       const MetadataOverrides& overrides = {}, std::string sha256 = {},
                       unsigned parse_threads = 0, const scoring::SpeedSource& line_speed = {},
                       const std::string& reference_spectrum = scoring::AnalysisOptions::kDefaultReferenceSpectrum);

struct IngestOutcome {
  long long run_id = 0;
  bool duplicate = false;            ///< the same content was stored before: nothing added
  std::optional<PreparedRun> run;    ///< what was stored (empty for a duplicate)
  std::string dated;                 ///< a duplicate whose undated run --date dated: the date
};

/// A calendar date in the file name of `path` (YYYY-MM-DD, YYYY_MM_DD or YYYYMMDD, e.g.
/// 20170110.txt), as "YYYY-MM-DD": what an undated run's warning suggests for --date.
std::optional<std::string> DateInFileName(const std::string& path);

/// What ingest warns of for a new run, stored as `run_id`, without the file's name: each
/// suspect-data repair (io::IsWarning, e.g. suspect_units) and a run that resolves no wavelength.
std::vector<std::string> IngestWarnings(const PreparedRun& run, long long run_id);

/// Stores a prepared run (one savepoint; part of an enclosing store::WriteTransaction if one
/// is open). A run whose content hash is stored by now is a duplicate.
IngestOutcome StoreRun(store::Database& db, PreparedRun run);
/// The same without taking the run (IngestOutcome::run stays empty): for a caller that still
/// reads the record on another thread.
IngestOutcome StorePreparedRun(store::Database& db, const PreparedRun& run);

/// Ingests one file, read once: parsed and hashed in one pass. A file whose content hash is
/// stored is a duplicate (nothing built or added), also when `profile` cannot parse it. A new
/// run is stored with its content rows in one transaction: must not be called inside one.
IngestOutcome IngestFile(store::Database& db, const std::string& path, const io::ReaderProfile& profile,
                         const MetadataOverrides& overrides = {}, const scoring::SpeedSource& line_speed = {},
                         const std::string& reference_spectrum = scoring::AnalysisOptions::kDefaultReferenceSpectrum);
/// The content estimates beside the declared range, when some channel's content ends inside it:
/// "declared 1.5-200 m; content ends near 46 m (ll_left 46 m, ll_right 47 m): the export looks
/// high-pass filtered; ..."; empty otherwise.
std::string ContentWarning(const std::vector<scoring::ChannelContent>& content, const dsp::WavelengthRange& declared);
/// {channel: {reference_spectrum, effective_wavelength_max_m (null: the content does not end
/// before checked_max_wavelength_m), content_limited, checked_max_wavelength_m, level_ratio,
/// margin_db, reason}} (ingest, runs, sections and analyze --format json).
nlohmann::json ContentJson(const std::vector<scoring::ChannelContent>& content);

/// The effective reader profile as JSON text (stored with each run as its config_json).
std::string ProfileConfigJson(const io::ReaderProfile& profile);

}  // namespace trackwave::app
