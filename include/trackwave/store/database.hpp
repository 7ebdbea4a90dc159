// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The SQLite store: runs with their provenance and samples, threshold tables, analyses and
/// findings. WAL journal, 10 s busy timeout, foreign keys on; each write is one transaction.
/// Schema in db/*.sql, the applied scripts recorded by number in schema_migrations (docs/schema.md).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "trackwave/compare/alignment.hpp"
#include "trackwave/core/record.hpp"
#include "trackwave/store/sample_codec.hpp"
#include "trackwave/response/scoring.hpp"
#include "trackwave/scoring/analysis.hpp"
#include "trackwave/scoring/tables.hpp"

namespace SQLite {
class Database;
class Statement;
}

namespace trackwave::store {

/// The source_file of a planned run (db/027), "planned: plan P of run R": its plan and measured
/// run. Its metadata's measurement_system quotes it too; merge rewrites both under the new ids.
std::string PlannedRunSource(long long plan_id, long long run_id);

/// Where a run came from.
struct RunProvenance {
  std::string source_file;
  std::string source_sha256;
  long long source_bytes = 0;
  std::string profile;
  std::string config_json;
  double resolvable_min_wavelength_m = 0;
  double resolvable_max_wavelength_m = 0;
  /// A planned run (db/027, `plan --as-run`): the measured run and the plan applied; 0: a run
  /// ingested from a file.
  long long planned_from_run = 0, plan_id = 0;
};

struct RunSummary {
  long long id = 0;
  std::string source_file;
  std::string source_sha256;
  std::string ingested_at;
  std::string profile;
  std::string line;
  std::string track;
  std::string travel_direction;
  double chainage_start_m = 0;
  double chainage_end_m = 0;
  double spacing_m = 0;
  long long sample_count = 0;
  long long segment_count = 0;
  std::string channels;
  std::string recorded_date;  ///< YYYY-MM-DD, empty when unknown
  std::string vehicle;
  /// How the source wrote its chainage when it was not metres ("mile,yards": printed back as
  /// "100m 1204y", core/mileage.hpp); empty otherwise. From the run's metadata.
  std::string chainage_format;
  /// A planned run (db/027): the measured run it was derived from and the plan applied (0 for
  /// a measured run, and plan_id 0 too when the plan did not come along: merged by a trackwave
  /// whose merge did not carry plans).
  long long planned_from_run = 0, plan_id = 0;
  bool Planned() const { return planned_from_run > 0; }
};

/// A run's chainage correction onto the frame of root_run_id (see db/003_alignment_trends.sql).
struct StoredAlignment {
  long long run_id = 0;
  long long reference_run_id = 0;
  long long root_run_id = 0;
  std::string aligned_at;
  std::string method;
  std::string parameters_json;
  double offset_m = 0;
  double correlation = 0;
  compare::ChainageCorrection correction;
};

/// A stored analysis (without its statistics and findings).
struct StoredAnalysis {
  long long id = 0;
  long long run_id = 0;
  std::string analysed_at;
  std::string tool_version;
  std::optional<long long> threshold_table_id;
  std::optional<long long> limit_table_id;  ///< the defect limits scored against (none: NULL)
  std::string threshold_source;
  std::string config_json;
  std::vector<std::string> warnings;
  long long section_count = 0;
  std::string chainage_frame;   ///< "recorded" or "aligned"
  std::string filter_response;  ///< "single" or "squared"
  /// The threshold rows applied (AppliedThresholdsJson's text); empty for analyses stored
  /// before db/021.
  std::string thresholds_json;
};

/// The threshold rows an analysis applied, as stored (analyses.thresholds_json) and printed:
/// a JSON array of {speed_kmh, sensitive_wavelength_m, management_amplitude_mm, source, table,
/// table_sha256, model_check} (model_check null, or {vehicle, management_amplitude_mm,
/// sensitive_wavelength_m, acceleration_ms2, allowable_ms2, conservative}).
std::string AppliedThresholdsJson(const std::vector<scoring::AppliedThreshold>& applied);

/// What an analysis was computed on: its chainage frame and the band filter's response.
struct AnalysisLabels {
  std::string chainage_frame = "recorded";  ///< "recorded" or "aligned"
  std::string filter_response = "single";   ///< "single" or "squared"
};

/// A stored Welch PSD of one channel of a run (the `psd` table). Density in SI.
struct StoredPsd {
  Channel channel = Channel::kLlLeft;
  double spacing_m = 0;
  long long segment_samples = 0;
  long long overlap_samples = 0;
  double segment_m = 0;
  double overlap = 0;  ///< fraction of the window
  long long windows_used = 0;
  long long windows_skipped = 0;
  std::vector<double> frequency_cpm;
  std::vector<double> density;
};

/// What Database::MergeFrom did.
struct MergeCounts {
  long long runs_added = 0;
  long long runs_present = 0;  ///< same content hash already here: left as it is
  long long threshold_tables_added = 0;
  long long limit_tables_added = 0;
  long long response_scorings_added = 0;  ///< with the runs added: their analyses' response scorings
  long long plans_added = 0;    ///< adjustment plans (db/026) of the source's runs, with their rows
  long long plans_present = 0;  ///< the same plan of the same run already here: not copied again
  std::vector<std::string> tables_not_merged;  ///< tables of the source this build cannot place
};

struct StoredFinding {
  long long id;
  long long run_id;
  std::string line;
  std::string source_file;
  scoring::Finding finding;
};

/// A stored exceedance (db/022) with the run it is of.
struct StoredExceedance {
  long long id = 0;
  long long run_id = 0;
  std::string line;
  std::string track;
  std::string source_file;
  scoring::Exceedance exceedance;
};

/// Which stored exceedances to read: of one run, or of a line (and track); at or above a class.
struct ExceedanceQuery {
  std::optional<long long> run_id;
  std::optional<std::string> line;
  std::optional<std::string> track;
  int min_severity = 1;
};

/// A stored response scoring (db/004_response_scoring.sql).
struct StoredResponse {
  long long id = 0, analysis_id = 0, run_id = 0;
  std::string analysed_at, engine, vehicle, vehicle_sha256, track, travel_direction;
  double band_min_m = 0, band_max_m = 0, lead_in_m = 0, allowable_z_ms2 = 0, allowable_y_ms2 = 0;
  std::string config_json, warnings_json;
  std::vector<response::SectionResponse> sections;  ///< in chainage order
};

/// A fastener-adjustment plan (db/026_plans.sql): its rows and what made it.
struct StoredPlanRow {
  std::string plane;  ///< "vertical" or "lateral"
  int rail = 0;       ///< 0 left, 1 right
  double chainage_m = 0;
  double adjustment_m = 0;
};
struct StoredPlan {
  long long id = 0, run_id = 0;
  std::string created_at, tool_version;
  double from_m = 0, to_m = 0;
  std::string objective;  ///< "total" or "count"
  bool feasible = false;
  std::string inputs_json, summary_json;
  std::vector<StoredPlanRow> rows;
};

/// kReadWrite creates and migrates; kExisting (commands that update stored runs: analyze,
/// align, psd --store) migrates but never creates; kReadOnly (commands that only read) never
/// creates or changes the file and needs the current schema; kReadOnlyAnySchema (merge's
/// sources) reads a database of this or an older schema without changing it. Without create, a
/// missing file is "no such database FILE". Every mode refuses another program's SQLite
/// database (tables but no trackwave schema) without changing it, and every mode but kReadWrite
/// an empty one. Read-only opens work in a read-only directory (docs/schema.md).
enum class OpenMode { kReadWrite, kExisting, kReadOnly, kReadOnlyAnySchema };

/// The busy timeout in milliseconds: TRACKWAVE_BUSY_TIMEOUT_MS (whole milliseconds, 0 to
/// 3600000), else 10000. Throws ConfigError naming the variable and the value when it is set to
/// anything else.
int BusyTimeoutMs();

class Database;

/// One write transaction spanning several Database calls (BEGIN IMMEDIATE ... COMMIT): either
/// everything written through the database while it is open is stored, or nothing is. Each
/// Database write method is itself atomic (a savepoint), inside or outside one of these.
/// Destroyed without Commit() it rolls back.
class WriteTransaction {
 public:
  explicit WriteTransaction(Database& db);
  ~WriteTransaction();
  WriteTransaction(const WriteTransaction&) = delete;
  WriteTransaction& operator=(const WriteTransaction&) = delete;
  void Commit();

 private:
  Database& db_;
  bool open_ = true;
};

/// One SQLite connection. A Database is used by one thread at a time (it may move between
/// threads, never be used by two at once): it is opened without SQLite's own mutex, whose lock
/// around every bind and step cost the batch's writer a tenth of its time. Threads that read in
/// parallel open a connection each.
class Database {
 public:
  /// Opens (or, read-write, creates) the database and migrates it to the current schema. Throws
  /// StorageError naming the file when it cannot be opened, is not a trackwave database or its
  /// schema is newer than this build knows; every later SQLite error is a StorageError naming
  /// the file too, and DatabaseBusyError when another connection holds the lock past the busy
  /// timeout (10 s, or TRACKWAVE_BUSY_TIMEOUT_MS).
  explicit Database(const std::string& path, OpenMode mode = OpenMode::kReadWrite);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  /// synchronous = FULL: a commit is on disk when Commit() returns, even across a power loss
  /// (the default, NORMAL, may lose the last commits then, never consistency). A batch of one
  /// file sets it because it moves the file out of its inbox once its commit has returned; with
  /// several files the batch syncs the log with SyncWal on a thread of its own instead.
  void RequireDurableCommits();

  /// Leaves checkpointing the write-ahead log to CheckpointWal() on another connection: with
  /// SQLite's automatic checkpoint (every 1000 pages, 64 MB here) the writer's commit would copy
  /// the log into the database itself, inside the batch's serial path.
  void DisableAutoCheckpoint();
  /// Keeps the write-ahead log file (the -wal beside the database) when the last connection
  /// closes, emptied by the closing checkpoint as always, instead of deleting it: the next
  /// batch overwrites its pages in place. Deleting a log of tens of megabytes costs the batch
  /// 10-15 ms at its end on an ext4 file system (its blocks are freed, and discarded with
  /// -o discard). The database file is complete without it once no connection is open.
  void KeepWalFile();
  /// Syncs the write-ahead log of the database at `path` (the -wal beside it) to disk, on a file
  /// descriptor of its own: with synchronous = NORMAL a commit is written to the log but not
  /// synced, and this makes every commit returned before the call durable, as FULL would have
  /// inside the commit. Uses no connection: safe on any thread. Throws StorageError when it
  /// cannot.
  static void SyncWal(const std::string& path);
  /// Copies what the write-ahead log holds into the database as far as readers allow (SQLite's
  /// PASSIVE checkpoint: never waits, never blocks a writer). False if it could not start.
  bool CheckpointWal();

  /// The newest db/ script this build knows, and the newest applied to this database (by
  /// number: docs/schema.md; the applied scripts are listed in its schema_migrations table).
  static int CurrentSchemaVersion();
  int SchemaVersion() const;
  const std::string& path() const { return path_; }
  /// Whether this open created the file (kReadWrite on a path that did not exist).
  bool CreatedFile() const { return created_; }
  /// Removes the database file at `path` with its -wal, -shm and -journal (a database a failed
  /// command created; no connection to it may be open).
  static void RemoveFiles(const std::string& path);
  /// SQLite's read-only URI of `path` ("file:/abs/path?mode=ro", % ? # escaped).
  static std::string ReadOnlyUri(const std::string& path);

  std::optional<long long> FindRunByHash(const std::string& sha256) const;
  /// Inserts the run, its repairs, segments and samples in one transaction. `encoded`: the
  /// record's sample blobs, EncodeRecord(record), when the caller made them already.
  long long InsertRun(const RunProvenance& provenance, const TrackRecord& record,
                      const EncodedRecord* encoded = nullptr);
  std::optional<RunSummary> GetRun(long long id) const;
  /// Dates an undated run (recorded_date empty); a run's date once known is not changed.
  void SetRunDate(long long run_id, const std::string& date);
  std::vector<RunSummary> ListRuns(const std::optional<std::string>& line = std::nullopt) const;
  /// The measured runs (not planned ones, db/027) of a line: what trends, work orders,
  /// alignment and the report's choice of the latest run look at.
  std::vector<RunSummary> ListMeasuredRuns(const std::optional<std::string>& line = std::nullopt) const;
  /// Each (line, track) that has a stored run with a line name, once (track "" when none).
  std::vector<std::pair<std::string, std::string>> StoredLinesAndTracks() const;
  /// The stored record: segments, samples (SI), metadata and repairs.
  TrackRecord LoadRecord(long long run_id) const;

  /// All stored run hashes (for skipping files already ingested without reading them).
  std::vector<std::string> RunHashes() const;

  /// `content_sha256` identifies the table by its content (app::ThresholdContentSha256).
  long long StoreThresholdTable(const scoring::ThresholdTable& table, const std::string& provenance_json,
                                const std::string& content_sha256 = {});
  /// The stored tables of model rows with this key (db/021), each with its provenance JSON.
  std::vector<std::pair<scoring::ThresholdTable, std::string>> LoadModelThresholdTables(const std::string& model_key) const;
  /// The newest stored table with this content hash.
  std::optional<long long> FindThresholdTableByContent(const std::string& content_sha256) const;
  /// Tables stored before schema version 2, whose content hash is not known yet.
  std::vector<long long> ThresholdTablesWithoutContentHash() const;
  void SetThresholdTableContentHash(long long id, const std::string& content_sha256);

  /// Defect-limit tables, one per content hash.
  long long StoreLimitTable(const std::string& name, const std::vector<scoring::DefectLimit>& limits,
                            const std::string& content_sha256, const std::string& provenance_json);
  std::optional<long long> FindLimitTableByContent(const std::string& content_sha256) const;
  std::vector<scoring::DefectLimit> LoadLimitTable(long long id) const;
  /// The table's name and provenance_json; empty when there is no table `id`.
  std::optional<std::pair<std::string, std::string>> LimitTableProvenance(long long id) const;

  /// Replaces the PSD of the same run, channel, window and overlap.
  long long StorePsd(long long run_id, const StoredPsd& psd);
  std::vector<StoredPsd> LoadPsds(long long run_id) const;
  /// By id, by name (the newest of that name), or the newest table when `key` is empty (a table
  /// of model rows is never the newest table: it is found by id, name or model key).
  std::optional<std::pair<long long, scoring::ThresholdTable>> LoadThresholdTable(const std::string& key) const;

  /// Replaces the run's previous analysis with this one, in one transaction.
  long long StoreAnalysis(long long run_id, const scoring::AnalysisResult& result,
                          std::optional<long long> threshold_table_id, const std::string& threshold_source,
                          const std::string& config_json,
                          std::optional<long long> limit_table_id = std::nullopt, const AnalysisLabels& labels = {});
  /// StoreAnalysis in steps, for a writer that stores an analysis while it is computed:
  /// BeginAnalysis replaces the run's analysis with a new row and returns its id, AddSectionStats
  /// stores statistics as they are ready (a channel's at a time, in any order), FinishAnalysis
  /// its findings, warnings and section count. Until FinishAnalysis the row is incomplete: the
  /// steps belong inside one transaction (WriteTransaction), which commits only complete ones.
  long long BeginAnalysis(long long run_id, std::optional<long long> threshold_table_id,
                          const std::string& threshold_source, const std::string& config_json,
                          std::optional<long long> limit_table_id, const AnalysisLabels& labels);
  void AddSectionStats(long long analysis_id, const std::vector<scoring::SectionStat>& stats);
  void FinishAnalysis(long long analysis_id, long long run_id, const scoring::AnalysisResult& result);

  /// Copies the runs of another trackwave database (same schema version) that are not here,
  /// by content hash, with their samples, repairs, analysis, findings and PSDs; threshold and
  /// limit tables are matched by content hash and added only when new. One transaction:
  /// merging the same source twice adds nothing. The source's threshold tables must carry
  /// content hashes (app::MergeDatabase fills them in).
  /// The source is attached read-only; messages name it `source_name` (default: its path).
  MergeCounts MergeFrom(const std::string& source_path, const std::string& source_name = {});
  /// Whether exactly the db/ scripts this build knows are applied.
  bool SchemaVersionIsCurrent() const;
  /// Writes a copy of the database (its committed state, log included) to the file `path`
  /// (SQLite's online backup); the copy is in rollback-journal mode until a writer opens it.
  void BackupTo(const std::string& path) const;

  std::vector<StoredFinding> QueryFindings(std::optional<long long> run_id, const std::optional<std::string>& line,
                                           int min_severity) const;

  // Exceedances (src/store/exceedances.cpp), stored by FinishAnalysis with the analysis.
  /// The exceedances of the runs' latest analyses, by run, then start chainage, then parameter.
  std::vector<StoredExceedance> QueryExceedances(const ExceedanceQuery& query) const;
  /// The limit kinds an analysis checked its run against (assessed or not applicable), in order.
  std::vector<scoring::LimitCheck> LoadLimitChecks(long long analysis_id) const;

  // Response scoring (src/store/response.cpp).
  /// Stores the response scoring of a stored analysis (replacing the analysis' previous one),
  /// its sections, its series and its findings (kind "response"), in one transaction.
  long long StoreResponse(long long analysis_id, long long run_id, const response::ResponseAnalysis& r,
                          const std::string& vehicle_sha256, const std::string& config_json);
  /// The response scoring of the run's latest analysis, if it has one.
  std::optional<StoredResponse> LoadResponse(long long run_id) const;
  std::vector<response::SegmentSeries> LoadResponseSeries(long long response_id) const;

  // Adjustment plans (src/store/plan.cpp).
  /// Stores the plan and its rows in one transaction; returns its id.
  long long StorePlan(const StoredPlan& plan);
  /// The run's newest plan (the latest created_at; of equal ones the last stored), with its rows:
  /// the same whichever order merges brought the plans in.
  std::optional<StoredPlan> LoadLatestPlan(long long run_id) const;

  // Alignment (src/store/alignment.cpp).
  /// Replaces the run's stored alignment, in one transaction.
  void StoreAlignment(const StoredAlignment& alignment);
  std::optional<StoredAlignment> LoadAlignment(long long run_id) const;

  // Content estimates (src/store/content.cpp).
  /// Replaces the run's content estimates (run_content) with these.
  void StoreRunContent(long long run_id, const std::vector<scoring::ChannelContent>& content);
  /// The run's content estimates in channel order; empty for a run that has none yet.
  std::vector<scoring::ChannelContent> LoadRunContent(long long run_id) const;
  /// An analysis's section quality (db/023; src/store/quality.cpp): stored by FinishAnalysis,
  /// read back in section order (parameters in scoring::kQualityParameters' order); empty for
  /// an analysis stored before it.
  void StoreSectionQuality(long long analysis_id, const std::vector<scoring::SectionQuality>& quality);
  std::vector<scoring::SectionQuality> LoadSectionQuality(long long analysis_id) const;

  // Stored analyses for trends and reports (src/store/history.cpp).
  std::optional<StoredAnalysis> LoadAnalysis(long long run_id) const;
  /// `near_edge_recorded`: set to whether the rows have near_edge (NULL in rows stored before
  /// db/019: read as false).
  std::vector<scoring::SectionStat> LoadSectionStats(long long analysis_id, bool* near_edge_recorded = nullptr) const;

 private:
  friend class WriteTransaction;
  void Migrate();                      // src/store/schema.cpp
  void CheckSchemaForReading() const;  // every known script applied, none unknown
  TrackRecord LoadRecordUnguarded(long long run_id) const;
  std::optional<std::pair<long long, scoring::ThresholdTable>> LoadThresholdTableUnguarded(const std::string& key) const;
  std::vector<StoredFinding> QueryFindingsUnguarded(std::optional<long long> run_id,
                                                    const std::optional<std::string>& line, int min_severity) const;
  std::string path_;
  bool created_ = false;
  std::unique_ptr<SQLite::Database> db_;
  /// AddSectionStats' statement of a full block of rows, prepared once: the batch's writer calls
  /// it once per channel. Declared after db_, so it is finalised before the connection closes.
  std::unique_ptr<SQLite::Statement> section_stats_block_;
};

/// A database opened read-write (created when missing) by a command that may fail or store
/// nothing: when this open created the file and Keep() was not called by the time it is
/// destroyed, the connection is closed and the file removed with its -wal and -shm, so that a
/// failed `ingest` or `merge` leaves no new empty database behind.
class CreatingDatabase {
 public:
  explicit CreatingDatabase(const std::string& path) { db_.emplace(path); }
  ~CreatingDatabase() {
    if (keep_ || !db_->CreatedFile()) return;
    const std::string path = db_->path();
    db_.reset();
    Database::RemoveFiles(path);
  }
  CreatingDatabase(const CreatingDatabase&) = delete;
  CreatingDatabase& operator=(const CreatingDatabase&) = delete;
  Database& db() { return *db_; }
  void Keep() { keep_ = true; }

 private:
  std::optional<Database> db_;
  bool keep_ = false;
};

/// Current UTC time as ISO 8601 ("2026-12-13T17:31:05Z").
std::string UtcNowIso8601();

}  // namespace trackwave::store
