// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/core/trace.hpp"
#include "trackwave/store/database.hpp"
#include "trackwave/store/sample_codec.hpp"


#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/format.h>
#include <sqlite3.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ctime>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <nlohmann/json.hpp>

#include "trackwave/core/error.hpp"
#include "trackwave/core/memory.hpp"
#include "trackwave/core/numbers.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/core/version.hpp"
#include "trackwave/io/file_bytes.hpp"
#include "sqlite_error.hpp"
#include "findings_rows.hpp"
#include "json_column.hpp"
#include "savepoint.hpp"
#include "sql_values.hpp"
#include "schema.hpp"

namespace trackwave::store {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Owner of an incremental blob handle.
class Blob {
 public:
  Blob(sqlite3* db, long long rowid) {
    rc_ = sqlite3_blob_open(db, "main", "segment_samples", "data", rowid, 0, &blob_);
  }
  ~Blob() { sqlite3_blob_close(blob_); }  // accepts nullptr
  Blob(const Blob&) = delete;
  Blob& operator=(const Blob&) = delete;
  /// SQLITE_OK or the error of the open or of the read.
  int Read(void* out, int bytes) {
    if (rc_ == SQLITE_OK) rc_ = sqlite3_blob_read(blob_, out, bytes, 0);
    return rc_;
  }

 private:
  sqlite3_blob* blob_ = nullptr;
  int rc_;
};

std::string Text(SQLite::Column c) { return c.isNull() ? std::string() : c.getString(); }

void BindOptionalText(SQLite::Statement& s, int index, const std::map<std::string, std::string>& meta,
                      const char* key) {
  auto it = meta.find(key);
  if (it == meta.end() || it->second.empty()) s.bind(index);
  else s.bind(index, it->second);
}

using detail::BindReal;
using detail::ReadReal;

std::optional<Channel> ParseChannel(const std::string& name) { return ChannelFromName(name); }

}  // namespace

std::string UtcNowIso8601() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

int BusyTimeoutMs() {
  const char* env = std::getenv("TRACKWAVE_BUSY_TIMEOUT_MS");
  if (!env) return 10000;
  // Whole milliseconds, digits only (no sign, no space): strtoll alone would take "-5" and " 7".
  const std::string text = env;
  bool digits = !text.empty() && text.size() <= 10;
  for (char c : text) digits = digits && c >= '0' && c <= '9';
  const long long v = digits ? std::stoll(text) : -1;
  if (v < 0 || v > 3600000)
    throw ConfigError(fmt::format("TRACKWAVE_BUSY_TIMEOUT_MS={}: expected whole milliseconds from 0 to 3600000 (1 h); "
                                  "unset it for the default of 10000 (10 s)", text));
  return static_cast<int>(v);
}

namespace {

// "file:" URI of `path` with `query` (SQLite's URI filenames: % ? # escaped).
std::string FileUri(const std::string& path, const std::string& query) {
  if (path.empty() || path == ":memory:") return path;  // SQLite's temporary and in-memory databases
  std::string uri = "file:";
  for (char c : std::filesystem::absolute(path).string()) {
    if (c == '%' || c == '?' || c == '#') uri += fmt::format("%{:02X}", static_cast<unsigned char>(c));
    else uri += c;
  }
  return uri + "?" + query;
}

std::uintmax_t FileSizeOr0(const std::string& path) {
  std::error_code ec;
  const auto n = std::filesystem::file_size(path, ec);
  return ec ? 0 : n;
}

// A read-only connection. SQLite reads a WAL database only through its -shm (and -wal) files,
// which it creates when they are missing: in a read-only directory (a backup on a read-only
// mount) it cannot, and says "attempt to write a readonly database" / "unable to open". With no
// write-ahead log beside the file (or an empty one), nobody can be writing it (a writer needs the
// log, and the directory lets nobody create it) and the file holds every commit: it is then
// opened as immutable (no locks, no -shm). A non-empty log holds commits the file lacks and
// SQLite cannot read it without a -shm: that is refused rather than read without them.
std::unique_ptr<SQLite::Database> OpenReadOnly(const std::string& path, int busy_ms) {
  const int flags = SQLite::OPEN_READONLY | SQLite::OPEN_NOMUTEX | SQLite::OPEN_URI;
  try {
    auto db = std::make_unique<SQLite::Database>(FileUri(path, "mode=ro"), flags, busy_ms);
    // Reading the schema now reports "not a database" here, not at the first query.
    db->execAndGet("SELECT count(*) FROM sqlite_master");
    return db;
  } catch (const SQLite::Exception& e) {
    const int code = e.getExtendedErrorCode();
    const bool cannot_make_shm = code == SQLITE_READONLY_DIRECTORY || (code & 0xff) == SQLITE_CANTOPEN ||
                                 (code & 0xff) == SQLITE_READONLY;
    if (!cannot_make_shm) throw;
    if (FileSizeOr0(path + "-wal") > 0)
      throw StorageError(fmt::format(
          "{}: cannot read it: its write-ahead log {}-wal holds commits not yet in the database file, and SQLite "
          "needs to create {}-shm to read them, which the directory does not allow (read-only). Copy the "
          "database with its -wal to a writable directory, or checkpoint it where it is written "
          "(sqlite3 DB 'PRAGMA wal_checkpoint(TRUNCATE)') before copying",
          path, path, path));
    auto db = std::make_unique<SQLite::Database>(FileUri(path, "immutable=1"), flags, busy_ms);
    db->execAndGet("SELECT count(*) FROM sqlite_master");
    return db;
  }
}

// The tables of the main schema, SQLite's own left out.
std::vector<std::string> UserTables(SQLite::Database& db) {
  SQLite::Statement q(db, "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite\\_%' "
                          "ESCAPE '\\' ORDER BY name");
  std::vector<std::string> out;
  while (q.executeStep()) out.push_back(q.getColumn(0).getString());
  return out;
}

// Whether `db` holds a trackwave schema: schema_migrations with trackwave's columns (other
// programs have tables of that name too: Rails, for one), or, from before that table, a runs
// table and a user_version. A trackwave database with tables dropped is still one (and its
// errors name the missing table).
bool HasTrackwaveSchema(SQLite::Database& db, const std::vector<std::string>& tables) {
  auto has = [&](const char* t) { return std::find(tables.begin(), tables.end(), t) != tables.end(); };
  if (has("schema_migrations")) {
    SQLite::Statement q(db, "SELECT count(*) FROM pragma_table_info('schema_migrations') WHERE name IN ('number', 'name')");
    q.executeStep();
    return q.getColumn(0).getInt() == 2;
  }
  return has("runs") && db.execAndGet("PRAGMA main.user_version").getInt() > 0;
}

// A file that holds bytes but does not begin with SQLite's header ("SQLite format 3" and a NUL)
// is no database. SQLite itself opens a file shorter than its header as an empty database, which a
// creating command would then overwrite: a 1-byte text file, for one. Refused without a change
// (and without quoting what it holds).
void RefuseANonSqliteFile(const std::string& path) {
  static constexpr char kHeader[] = "SQLite format 3";  // with its NUL: 16 bytes
  std::ifstream f(path, std::ios::binary);
  char head[sizeof kHeader] = {};
  f.read(head, sizeof head);
  const auto got = static_cast<std::size_t>(f.gcount());
  if (got > 0 && std::memcmp(head, kHeader, got) != 0)
    throw StorageError(fmt::format("{}: not a trackwave database: it is not an SQLite file (its first bytes are not "
                                   "SQLite's header); trackwave leaves it as it is: give a trackwave database or a "
                                   "new file name",
                                   path));
}

}  // namespace

void detail::RefuseForeignDatabase(SQLite::Database& db, const std::string& path, bool empty_is_new) {
  const auto tables = UserTables(db);
  if (tables.empty()) {
    if (empty_is_new) return;
    throw StorageError(fmt::format("{}: not a trackwave database: it is an empty SQLite database (no tables); only "
                                   "ingest, batch, merge --into and thresholds --db create one",
                                   path));
  }
  if (HasTrackwaveSchema(db, tables)) return;
  std::string names;
  for (std::size_t k = 0; k < tables.size() && k < 5; ++k) names += (k ? ", " : "") + tables[k];
  if (tables.size() > 5) names += fmt::format(" and {} more", tables.size() - 5);
  throw StorageError(fmt::format("{}: not a trackwave database: it is another program's SQLite database ({} table{}: "
                                 "{}) with no trackwave schema; trackwave leaves it as it is: give a trackwave "
                                 "database or a new file name",
                                 path, tables.size(), tables.size() == 1 ? "" : "s", names));
}

Database::Database(const std::string& path, OpenMode mode) : path_(path) {
  const bool read_only = mode == OpenMode::kReadOnly || mode == OpenMode::kReadOnlyAnySchema;
  const int busy_ms = BusyTimeoutMs();
  Guarded(path, "cannot open database", [&] {
    std::error_code ec;
    const bool exists = std::filesystem::exists(path, ec);
    if (mode != OpenMode::kReadWrite && !exists)
      throw StorageError(fmt::format("no such database {} (only ingest, batch, merge and thresholds --db create "
                                     "one)", path));
    // A FIFO would block SQLite's first read for ever; a device or a directory is no database.
    if (const std::string why = exists ? io::WhyNotARegularFile(path) : ""; !why.empty())
      throw StorageError(fmt::format("{}: {}: expected a database file", path, why));
    if (exists) RefuseANonSqliteFile(path);
    if (read_only) {
      // Readers never create, migrate or change a database.
      db_ = OpenReadOnly(path, busy_ms);
      db_->exec("PRAGMA query_only = ON");
      detail::RefuseForeignDatabase(*db_, path, false);
      return;
    }
    created_ = !exists;
    // A URI (also for a path that starts with "file:"): the connection takes URIs for merge's
    // read-only ATTACH of its sources.
    db_ = std::make_unique<SQLite::Database>(
        FileUri(path, mode == OpenMode::kExisting ? "mode=rw" : "mode=rwc"),
        (mode == OpenMode::kExisting ? SQLite::OPEN_READWRITE : SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE) |
            SQLite::OPEN_NOMUTEX | SQLite::OPEN_URI,
        busy_ms);
    // SQLite falls back to read-only when the file cannot be written: say so before any write.
    if (sqlite3_db_readonly(db_->getHandle(), "main") == 1)
      throw StorageError(fmt::format("{}: the database is read-only (file permissions or a read-only file system); "
                                     "this command writes to it", path));
    // Before the first change (journal mode, schema): another program's database stays as it
    // was; an empty file is a new database only for the commands that create one. A file this
    // connection has just created holds nothing to check, and reading its schema before the
    // page size is set cost a batch some 3 MB of peak memory (measured: 52.8 against 56.0 MB).
    if (exists) detail::RefuseForeignDatabase(*db_, path, mode == OpenMode::kReadWrite);
    db_->exec("PRAGMA foreign_keys = ON");
    // 64 KiB pages for a new database: sample blobs of megabytes are written in a sixteenth of
    // the page writes of the 4 KiB default (no effect on an existing database).
    db_->exec("PRAGMA page_size = 65536");
    db_->exec("PRAGMA journal_mode = WAL");
    db_->exec("PRAGMA synchronous = NORMAL");
  });
  if (mode == OpenMode::kReadOnlyAnySchema) {
    Guarded(path, "reading the schema version", [&] {
      detail::RefuseNewerSchema(path, detail::AppliedScriptNumbers(*db_, "main"),
                                db_->execAndGet("PRAGMA main.user_version").getInt());
    });
    return;
  }
  if (mode == OpenMode::kReadOnly) {
    CheckSchemaForReading();
    return;
  }
  trace::Mark("database opened");
  Migrate();
  trace::Mark("database migrated");
}

void Database::RemoveFiles(const std::string& path) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(path + suffix, ec);
}

void Database::BackupTo(const std::string& path) const {
  Guarded(path_, "copying the database to " + path, [&] {
    SQLite::Database to(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE | SQLite::OPEN_NOMUTEX);
    sqlite3_backup* b = sqlite3_backup_init(to.getHandle(), "main", db_->getHandle(), "main");
    if (!b) throw SQLite::Exception(to.getHandle(), sqlite3_errcode(to.getHandle()));
    sqlite3_backup_step(b, -1);
    if (sqlite3_backup_finish(b) != SQLITE_OK) throw SQLite::Exception(to.getHandle(), sqlite3_errcode(to.getHandle()));
  });
}

std::string Database::ReadOnlyUri(const std::string& path) {
  // As OpenReadOnly: immutable where SQLite could make no -shm and no log holds commits.
  const auto dir = std::filesystem::absolute(path).parent_path();
  const bool writable_dir = ::access(dir.c_str(), W_OK) == 0;
  return FileUri(path, !writable_dir && FileSizeOr0(path + "-wal") == 0 ? "immutable=1" : "mode=ro");
}

Database::~Database() {
  section_stats_block_.reset();  // statements before their connection
  db_.reset();
  trace::Mark("database closed");
}

void Database::RequireDurableCommits() { db_->exec("PRAGMA synchronous = FULL"); }

void Database::DisableAutoCheckpoint() { db_->exec("PRAGMA wal_autocheckpoint = 0"); }

void Database::KeepWalFile() {
  int keep = 1;
  if (sqlite3_file_control(db_->getHandle(), "main", SQLITE_FCNTL_PERSIST_WAL, &keep) != SQLITE_OK)
    throw StorageError(fmt::format("{}: cannot keep the write-ahead log file", path_));
}

void Database::SyncWal(const std::string& path) {
  const std::string wal = path + "-wal";
  const int fd = ::open(wal.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw StorageError(fmt::format("{}: cannot open to sync it: {}", wal, std::strerror(errno)));
  const int rc = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  if (rc != 0) throw StorageError(fmt::format("{}: cannot sync it to disk: {}", wal, std::strerror(saved)));
}

bool Database::CheckpointWal() {
  return sqlite3_wal_checkpoint_v2(db_->getHandle(), "main", SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr) == SQLITE_OK;
}

std::optional<long long> Database::FindRunByHash(const std::string& sha256) const {
  return Guarded(path_, "looking up a run by its SHA-256", [&]() -> std::optional<long long> {
    SQLite::Statement q(*db_, "SELECT id FROM runs WHERE source_sha256 = ?");
    q.bind(1, sha256);
    if (q.executeStep()) return q.getColumn(0).getInt64();
    return std::nullopt;
  });
}

namespace {

// The runs row of a record; returns its id.
long long InsertRunRow(SQLite::Database& db, const RunProvenance& p, const TrackRecord& rec) {
  SQLite::Statement ins(db, R"(INSERT INTO runs (source_file, source_sha256, source_bytes, ingested_at,
      tool_version, profile, config_json, line, track, recorded_date, vehicle, measurement_system,
      travel_direction, chainage_start_m, chainage_end_m, spacing_m, source_rows, sample_count, channels,
      resolvable_min_wavelength_m, resolvable_max_wavelength_m, metadata_json, planned_from_run, plan_id)
      VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?))");
  std::string channels;
  for (const auto& [c, v] : rec.segments.front().channels)
    channels += (channels.empty() ? "" : ",") + std::string(Info(c).name);
  nlohmann::json meta(rec.metadata);
  int i = 1;
  ins.bind(i++, p.source_file);
  ins.bind(i++, p.source_sha256);
  ins.bind(i++, static_cast<int64_t>(p.source_bytes));
  ins.bind(i++, UtcNowIso8601());
  ins.bind(i++, Version());
  ins.bind(i++, p.profile);
  ins.bind(i++, p.config_json);
  BindOptionalText(ins, i++, rec.metadata, "line");
  BindOptionalText(ins, i++, rec.metadata, "track");
  BindOptionalText(ins, i++, rec.metadata, "date");
  BindOptionalText(ins, i++, rec.metadata, "vehicle");
  BindOptionalText(ins, i++, rec.metadata, "measurement_system");
  ins.bind(i++, ToString(rec.travel_direction));
  ins.bind(i++, rec.segments.front().start_chainage_m);
  ins.bind(i++, rec.segments.back().end_chainage_m());
  ins.bind(i++, rec.segments.front().spacing_m);
  ins.bind(i++, static_cast<int64_t>(rec.source_rows));
  ins.bind(i++, static_cast<int64_t>(rec.SampleCount()));
  ins.bind(i++, channels);
  ins.bind(i++, p.resolvable_min_wavelength_m);
  ins.bind(i++, p.resolvable_max_wavelength_m);
  ins.bind(i++, meta.dump());
  for (long long id : {p.planned_from_run, p.plan_id})
    if (id > 0)
      ins.bind(i++, static_cast<int64_t>(id));
    else
      ins.bind(i++);
  ins.exec();
  return db.getLastInsertRowid();
}

void InsertRepairs(SQLite::Database& db, long long run_id, const std::vector<Repair>& repairs) {
  SQLite::Statement rep(db, "INSERT INTO repairs (run_id, seq, kind, count, detail) VALUES (?,?,?,?,?)");
  for (std::size_t k = 0; k < repairs.size(); ++k) {
    rep.bind(1, static_cast<int64_t>(run_id));
    rep.bind(2, static_cast<int64_t>(k + 1));
    rep.bind(3, repairs[k].kind);
    rep.bind(4, static_cast<int64_t>(repairs[k].count));
    rep.bind(5, repairs[k].detail);
    rep.exec();
    rep.reset();
  }
}

// One segment_samples row of segment `seg_id`: channel c's samples v as `enc` encodes them.
void InsertChannelSamples(SQLite::Statement& smp, long long seg_id, Channel c, const std::vector<double>& v,
                          const EncodedSamples& enc) {
  smp.bind(1, static_cast<int64_t>(seg_id));
  smp.bind(2, std::string(Info(c).name));
  const Quantity q = Info(c).quantity;
  const char* unit = q == Quantity::kLength  ? "m"
                     : q == Quantity::kSpeed ? "m/s"
                     : q == Quantity::kAngle ? "deg"
                                             : "m/s2";
  smp.bind(3, unit);
  if (enc.count(v) != v.size()) throw std::logic_error("InsertRun: encoded samples do not match the record");
  // x86-64 and aarch64 are little-endian: the numbers are stored as they lie in memory.
  smp.bindNoCopy(4, enc.data(v), static_cast<int>(enc.size_bytes(v)));
  smp.bind(5, ToString(enc.encoding));
  if (enc.encoding == SampleEncoding::kF64) {
    smp.bind(6);
    smp.bind(7);
  } else {
    smp.bind(6, enc.decimals);
    smp.bind(7, enc.scale);
  }
  if (enc.packing == SamplePacking::kPlain)
    smp.bind(8);
  else
    smp.bind(8, ToString(enc.packing));
  smp.exec();
  smp.reset();
}

// The segments of a record and their samples, compact where lossless (sample_codec.hpp): as
// `encoded` holds them, else encoded here.
void InsertSegments(SQLite::Database& db, long long run_id, const TrackRecord& rec, const EncodedRecord* encoded) {
  SQLite::Statement seg(
      db, "INSERT INTO segments (run_id, seq, start_chainage_m, spacing_m, sample_count) VALUES (?,?,?,?,?)");
  SQLite::Statement smp(db,
                        "INSERT INTO segment_samples (segment_id, channel, unit, data, encoding, decimals, scale, "
                        "packing) VALUES (?,?,?,?,?,?,?,?)");
  for (std::size_t k = 0; k < rec.segments.size(); ++k) {
    const auto& s = rec.segments[k];
    seg.bind(1, static_cast<int64_t>(run_id));
    seg.bind(2, static_cast<int64_t>(k + 1));
    seg.bind(3, s.start_chainage_m);
    seg.bind(4, s.spacing_m);
    seg.bind(5, static_cast<int64_t>(s.size()));
    seg.exec();
    seg.reset();
    const long long seg_id = db.getLastInsertRowid();
    for (const auto& [c, v] : s.channels) {
      EncodedSamples own;
      const EncodedSamples& enc = encoded ? encoded->at(k).at(c) : (own = EncodeSamples(v));
      InsertChannelSamples(smp, seg_id, c, v, enc);
    }
    trace::Mark("segment stored");
  }
}

}  // namespace

long long Database::InsertRun(const RunProvenance& p, const TrackRecord& rec, const EncodedRecord* encoded) {
  if (encoded && encoded->size() != rec.segments.size())
    throw std::logic_error("InsertRun: encoded samples do not match the record");
  try {
    Savepoint tx(*db_);
    const long long run_id = InsertRunRow(*db_, p, rec);
    InsertRepairs(*db_, run_id, rec.repairs);
    InsertSegments(*db_, run_id, rec, encoded);
    tx.Release();
    trace::Mark("run inserted");
    return run_id;
  } catch (const SQLite::Exception& e) {
    ThrowStorageError(path_, "storing run from " + p.source_file, e);
  }
}

namespace {
RunSummary ReadSummary(SQLite::Statement& q) {
  RunSummary r;
  r.id = q.getColumn(0).getInt64();
  r.source_file = Text(q.getColumn(1));
  r.source_sha256 = Text(q.getColumn(2));
  r.ingested_at = Text(q.getColumn(3));
  r.profile = Text(q.getColumn(4));
  r.line = Text(q.getColumn(5));
  r.track = Text(q.getColumn(6));
  r.travel_direction = Text(q.getColumn(7));
  r.chainage_start_m = q.getColumn(8).getDouble();
  r.chainage_end_m = q.getColumn(9).getDouble();
  r.spacing_m = q.getColumn(10).getDouble();
  r.sample_count = q.getColumn(11).getInt64();
  r.segment_count = q.getColumn(12).getInt64();
  r.channels = Text(q.getColumn(13));
  r.recorded_date = Text(q.getColumn(14));
  r.vehicle = Text(q.getColumn(15));
  r.chainage_format = Text(q.getColumn(16));
  r.planned_from_run = q.getColumn(17).isNull() ? 0 : q.getColumn(17).getInt64();
  r.plan_id = q.getColumn(18).isNull() ? 0 : q.getColumn(18).getInt64();
  return r;
}
constexpr const char* kSummarySelect =
    "SELECT id, source_file, source_sha256, ingested_at, profile, line, track, travel_direction, chainage_start_m, "
    "chainage_end_m, spacing_m, sample_count, (SELECT COUNT(*) FROM segments s WHERE s.run_id = runs.id), channels, "
    "recorded_date, vehicle, CASE WHEN json_valid(metadata_json) THEN json_extract(metadata_json, '$.chainage_format') "
    "END, planned_from_run, plan_id FROM runs";  // damaged metadata: reported by the reads that need it, not by every listing
}  // namespace

std::optional<RunSummary> Database::GetRun(long long id) const {
  return Guarded(path_, fmt::format("reading run {}", id), [&]() -> std::optional<RunSummary> {
    SQLite::Statement q(*db_, std::string(kSummarySelect) + " WHERE id = ?");
    q.bind(1, static_cast<int64_t>(id));
    if (q.executeStep()) return ReadSummary(q);
    return std::nullopt;
  });
}

void Database::SetRunDate(long long run_id, const std::string& date) {
  Guarded(path_, fmt::format("dating run {}", run_id), [&] {
    SQLite::Statement u(*db_, "UPDATE runs SET recorded_date = ? WHERE id = ? AND (recorded_date IS NULL OR recorded_date = '')");
    u.bind(1, date);
    u.bind(2, static_cast<int64_t>(run_id));
    if (u.exec() != 1) throw std::logic_error(fmt::format("run {} is not an undated run", run_id));
  });
}

namespace {
std::vector<RunSummary> SelectRuns(SQLite::Database& db, const std::optional<std::string>& line, bool measured_only) {
  std::string where = line ? " WHERE line = ?" : "";
  if (measured_only) where += (line ? " AND" : " WHERE") + std::string(" planned_from_run IS NULL");
  SQLite::Statement q(db, std::string(kSummarySelect) + where + " ORDER BY id");
  if (line) q.bind(1, *line);
  std::vector<RunSummary> out;
  while (q.executeStep()) out.push_back(ReadSummary(q));
  return out;
}
}  // namespace

std::vector<RunSummary> Database::ListRuns(const std::optional<std::string>& line) const {
  return Guarded(path_, "listing runs", [&] { return SelectRuns(*db_, line, false); });
}

std::vector<RunSummary> Database::ListMeasuredRuns(const std::optional<std::string>& line) const {
  return Guarded(path_, "listing the measured runs", [&] { return SelectRuns(*db_, line, true); });
}

std::vector<std::pair<std::string, std::string>> Database::StoredLinesAndTracks() const {
  return Guarded(path_, "listing the lines and tracks of the stored runs", [&] {
    SQLite::Statement q(*db_, "SELECT DISTINCT line, COALESCE(track, '') FROM runs WHERE line IS NOT NULL AND line <> ''");
    std::vector<std::pair<std::string, std::string>> out;
    while (q.executeStep()) out.emplace_back(q.getColumn(0).getString(), q.getColumn(1).getString());
    return out;
  });
}

TrackRecord Database::LoadRecord(long long run_id) const {
  return Guarded(path_, fmt::format("reading run {}", run_id), [&] { return LoadRecordUnguarded(run_id); });
}

namespace {

// The run-wide fields of run `run_id`'s record: metadata, direction, source rows and spacing.
void ReadRunFields(SQLite::Database& db, const std::string& path, long long run_id, TrackRecord& rec) {
  SQLite::Statement q(db,
                      "SELECT metadata_json, travel_direction, source_rows, resolvable_min_wavelength_m "
                      "FROM runs WHERE id = ?");
  q.bind(1, static_cast<int64_t>(run_id));
  if (!q.executeStep()) throw InputError(fmt::format("{}: no run with id {}", path, run_id));
  rec.metadata = detail::ParseJsonStringMap({path, "runs", run_id, "metadata_json"}, q.getColumn(0).getString());
  rec.travel_direction =
      q.getColumn(1).getString() == "decreasing" ? TravelDirection::kDecreasing : TravelDirection::kIncreasing;
  rec.source_rows = q.getColumn(2).getInt64();
  // Ingest stored max(2 x the spacing the file was recorded at, the system's wavelength_min_m):
  // the source spacing is half of it unless the system's minimum set it (then it is not known,
  // and does not change what the run resolves: 0, the segments').
  const double stored_min = q.getColumn(3).getDouble();
  const auto system_min =
      rec.metadata.count("wavelength_min_m") ? ParseReal(rec.metadata["wavelength_min_m"]) : std::nullopt;
  if (stored_min > 0 && !(system_min && *system_min >= stored_min)) rec.source_spacing_m = stored_min / 2;
}

std::vector<Repair> ReadRepairs(SQLite::Database& db, long long run_id) {
  SQLite::Statement q(db, "SELECT kind, count, detail FROM repairs WHERE run_id = ? ORDER BY seq");
  q.bind(1, static_cast<int64_t>(run_id));
  std::vector<Repair> repairs;
  while (q.executeStep())
    repairs.push_back({q.getColumn(0).getString(), q.getColumn(1).getInt64(), q.getColumn(2).getString()});
  return repairs;
}

struct SampleFormat {
  SampleEncoding encoding;
  SamplePacking packing = SamplePacking::kPlain;
};

// The encoding and packing columns (3 and 6) of a segment_samples row; `corrupt(why)` makes the
// error of a damaged row.
template <typename Corrupt>
SampleFormat ReadSampleFormat(SQLite::Statement& smp, const Corrupt& corrupt) {
  SampleFormat f;
  try {
    f.encoding = ParseSampleEncoding(smp.getColumn(3).getString());
  } catch (const std::invalid_argument& e) {
    throw corrupt(e.what());
  }
  if (!smp.getColumn(6).isNull()) {
    try {
      f.packing = ParseSamplePacking(smp.getColumn(6).getString());
    } catch (const std::invalid_argument& e) {
      throw corrupt(e.what());
    }
    if (f.encoding == SampleEncoding::kF64) throw corrupt("f64 samples cannot be packed");
  }
  return f;
}

// The n samples of the current segment_samples row of `smp` (channel, rowid, length(data),
// encoding, decimals, scale, packing), read from its blob and decoded.
template <typename Corrupt>
std::vector<double> ReadChannelSamples(sqlite3* handle, SQLite::Statement& smp, std::size_t n, const Corrupt& corrupt) {
  const auto bytes = static_cast<std::size_t>(smp.getColumn(2).getInt64());
  const SampleFormat f = ReadSampleFormat(smp, corrupt);
  const std::size_t width = BytesPerSample(f.encoding);
  if (f.packing == SamplePacking::kPlain && bytes != n * width)
    throw corrupt(fmt::format("{} bytes, expected {} ({} samples of {})", bytes, n * width, n, ToString(f.encoding)));
  if (bytes > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw corrupt("larger than SQLite's 2 GiB blob limit");
  std::vector<double> v;
  ReservePrefaulted(v, n);
  v.resize(n);
  Blob blob(handle, smp.getColumn(1).getInt64());
  if (f.encoding == SampleEncoding::kF64) {
    // Incremental blob I/O reads straight into the channel: no intermediate copy.
    if (const int rc = blob.Read(v.data(), static_cast<int>(bytes)); rc != SQLITE_OK) throw corrupt(sqlite3_errstr(rc));
    return v;
  }
  const int decimals = smp.getColumn(4).getInt();
  const double scale = smp.getColumn(5).getDouble();
  if (smp.getColumn(4).isNull() || smp.getColumn(5).isNull() || decimals < 0 || decimals > 6 || !(scale > 0))
    throw corrupt(fmt::format("{} without valid decimals and scale", ToString(f.encoding)));
  std::vector<char> raw(bytes);
  if (const int rc = blob.Read(raw.data(), static_cast<int>(bytes)); rc != SQLITE_OK) throw corrupt(sqlite3_errstr(rc));
  try {
    DecodeSamples(f.encoding, decimals, scale, raw.data(), n, v.data(), f.packing, bytes);
  } catch (const std::invalid_argument& e) {
    throw corrupt(e.what());
  }
  return v;
}

}  // namespace

TrackRecord Database::LoadRecordUnguarded(long long run_id) const {
  TrackRecord rec;
  ReadRunFields(*db_, path_, run_id, rec);
  rec.repairs = ReadRepairs(*db_, run_id);
  SQLite::Statement segs(*db_, "SELECT id, start_chainage_m, spacing_m, sample_count FROM segments WHERE run_id = ? ORDER BY seq");
  SQLite::Statement smp(*db_, "SELECT channel, rowid, length(data), encoding, decimals, scale, packing FROM segment_samples WHERE segment_id = ?");
  segs.bind(1, static_cast<int64_t>(run_id));
  while (segs.executeStep()) {
    Segment s;
    const long long id = segs.getColumn(0).getInt64();
    s.start_chainage_m = segs.getColumn(1).getDouble();
    s.spacing_m = segs.getColumn(2).getDouble();
    const auto n = static_cast<std::size_t>(segs.getColumn(3).getInt64());
    smp.bind(1, static_cast<int64_t>(id));
    while (smp.executeStep()) {
      auto ch = ParseChannel(smp.getColumn(0).getString());
      auto corrupt = [&](const std::string& why) {
        return StorageError(fmt::format("{}: run {} segment {}: sample blob for channel {}: {}", path_, run_id, id,
                                        smp.getColumn(0).getString(), why));
      };
      if (!ch) throw corrupt("unknown channel");
      s.channels[*ch] = ReadChannelSamples(db_->getHandle(), smp, n, corrupt);
    }
    smp.reset();
    rec.segments.push_back(std::move(s));
  }
  return rec;
}

long long Database::StoreThresholdTable(const scoring::ThresholdTable& t, const std::string& provenance_json,
                                        const std::string& content_sha256) {
  try {
    Savepoint tx(*db_);
    SQLite::Statement ins(*db_, "INSERT INTO threshold_tables (name, source, direction, created_at, provenance_json, "
                                "content_sha256, model_key) VALUES (?,?,?,?,?,?,?)");
    ins.bind(1, t.name);
    ins.bind(2, t.source);
    ins.bind(3, t.direction == scoring::ThresholdDirection::kVertical ? "vertical" : "lateral");
    ins.bind(4, UtcNowIso8601());
    ins.bind(5, provenance_json);
    if (content_sha256.empty()) ins.bind(6);
    else ins.bind(6, content_sha256);
    if (t.model_key.empty()) ins.bind(7);
    else ins.bind(7, t.model_key);
    ins.exec();
    const long long id = db_->getLastInsertRowid();
    SQLite::Statement row(*db_, "INSERT INTO threshold_rows (table_id, speed_kmh, sensitive_wavelength_m, management_amplitude_mm) VALUES (?,?,?,?)");
    for (const auto& r : t.rows) {
      row.bind(1, static_cast<int64_t>(id));
      row.bind(2, units::MsToKmh(r.speed_ms));
      row.bind(3, r.sensitive_wavelength_m);
      row.bind(4, units::MToMm(r.management_amplitude_m));
      row.exec();
      row.reset();
    }
    tx.Release();
    return id;
  } catch (const SQLite::Exception& e) {
    ThrowStorageError(path_, "storing threshold table " + t.name, e);
  }
}

std::optional<std::pair<long long, scoring::ThresholdTable>> Database::LoadThresholdTable(const std::string& key) const {
  return Guarded(path_, key.empty() ? std::string("reading the newest threshold table")
                                    : fmt::format("reading threshold table \"{}\"", key),
                 [&] { return LoadThresholdTableUnguarded(key); });
}

std::optional<std::pair<long long, scoring::ThresholdTable>> Database::LoadThresholdTableUnguarded(
    const std::string& key) const {
  std::optional<long long> id;
  {
    SQLite::Statement q(*db_, key.empty() ? "SELECT id FROM threshold_tables WHERE model_key IS NULL ORDER BY id DESC LIMIT 1"
                                          : "SELECT id FROM threshold_tables WHERE CAST(id AS TEXT) = ?1 OR name = ?1 "
                                            "ORDER BY id DESC LIMIT 1");
    if (!key.empty()) q.bind(1, key);
    if (q.executeStep()) id = q.getColumn(0).getInt64();
  }
  if (!id) return std::nullopt;
  scoring::ThresholdTable t;
  SQLite::Statement h(*db_, "SELECT name, source, direction, model_key FROM threshold_tables WHERE id = ?");
  h.bind(1, static_cast<int64_t>(*id));
  h.executeStep();
  t.name = h.getColumn(0).getString();
  if (!h.getColumn(3).isNull()) t.model_key = h.getColumn(3).getString();
  t.source = h.getColumn(1).getString();
  t.direction = h.getColumn(2).getString() == "lateral" ? scoring::ThresholdDirection::kLateral
                                                         : scoring::ThresholdDirection::kVertical;
  SQLite::Statement r(*db_, "SELECT speed_kmh, sensitive_wavelength_m, management_amplitude_mm FROM threshold_rows WHERE table_id = ? ORDER BY speed_kmh");
  r.bind(1, static_cast<int64_t>(*id));
  while (r.executeStep())
    t.rows.push_back({units::KmhToMs(r.getColumn(0).getDouble()), r.getColumn(1).getDouble(),
                      units::MmToM(r.getColumn(2).getDouble())});
  return std::make_pair(*id, t);
}

std::vector<std::pair<scoring::ThresholdTable, std::string>> Database::LoadModelThresholdTables(
    const std::string& model_key) const {
  return Guarded(path_, "reading the stored model threshold rows", [&] {
    std::vector<std::pair<long long, std::string>> ids;
    SQLite::Statement q(*db_, "SELECT id, provenance_json FROM threshold_tables WHERE model_key = ? ORDER BY id");
    q.bind(1, model_key);
    while (q.executeStep()) ids.emplace_back(q.getColumn(0).getInt64(), q.getColumn(1).getString());
    std::vector<std::pair<scoring::ThresholdTable, std::string>> out;
    for (const auto& [id, provenance] : ids)
      if (auto t = LoadThresholdTableUnguarded(std::to_string(id))) out.emplace_back(std::move(t->second), provenance);
    return out;
  });
}

std::string AppliedThresholdsJson(const std::vector<scoring::AppliedThreshold>& applied) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& a : applied) {
    nlohmann::json check;  // null: not checked against a model
    if (std::isfinite(a.acceleration_ms2))
      check = {{"vehicle", a.model_vehicle}, {"management_amplitude_mm", units::MToMm(a.model_amplitude_m)},
               {"sensitive_wavelength_m", a.model_wavelength_m}, {"acceleration_ms2", a.acceleration_ms2},
               {"allowable_ms2", a.allowable_ms2}, {"conservative", a.Conservative()}};
    out.push_back({{"speed_kmh", std::round(units::MsToKmh(a.row.speed_ms) * 1e6) / 1e6},
                   {"sensitive_wavelength_m", a.row.sensitive_wavelength_m},
                   {"management_amplitude_mm", units::MToMm(a.row.management_amplitude_m)},
                   {"source", a.source},
                   {"table", a.table},
                   {"table_sha256", a.table_sha256},
                   {"model_check", check}});
  }
  return out.dump();
}

long long Database::StoreAnalysis(long long run_id, const scoring::AnalysisResult& result,
                                  std::optional<long long> threshold_table_id, const std::string& threshold_source,
                                  const std::string& config_json, std::optional<long long> limit_table_id,
                                  const AnalysisLabels& labels) {
  try {
    Savepoint tx(*db_);
    const long long aid = BeginAnalysis(run_id, threshold_table_id, threshold_source, config_json, limit_table_id, labels);
    AddSectionStats(aid, result.stats);
    FinishAnalysis(aid, run_id, result);
    tx.Release();
    return aid;
  } catch (const SQLite::Exception& e) {
    ThrowStorageError(path_, fmt::format("storing the analysis of run {}", run_id), e);
  }
}

long long Database::BeginAnalysis(long long run_id, std::optional<long long> threshold_table_id,
                                  const std::string& threshold_source, const std::string& config_json,
                                  std::optional<long long> limit_table_id, const AnalysisLabels& labels) {
  try {
    SQLite::Statement del(*db_, "DELETE FROM analyses WHERE run_id = ?");
    del.bind(1, static_cast<int64_t>(run_id));
    del.exec();
    // Warnings and section count are those of the finished analysis (FinishAnalysis).
    SQLite::Statement ins(*db_, R"(INSERT INTO analyses (run_id, analysed_at, tool_version, threshold_table_id,
        threshold_source, config_json, warnings_json, section_count, limit_table_id, chainage_frame,
        filter_response) VALUES (?,?,?,?,?,?,?,?,?,?,?))");
    ins.bind(1, static_cast<int64_t>(run_id));
    ins.bind(2, UtcNowIso8601());
    ins.bind(3, Version());
    if (threshold_table_id) ins.bind(4, static_cast<int64_t>(*threshold_table_id));
    else ins.bind(4);
    ins.bind(5, threshold_source);
    ins.bind(6, config_json);
    ins.bind(7, "[]");
    ins.bind(8, static_cast<int64_t>(0));
    if (limit_table_id) ins.bind(9, static_cast<int64_t>(*limit_table_id));
    else ins.bind(9);
    ins.bind(10, labels.chainage_frame);
    ins.bind(11, labels.filter_response);
    ins.exec();
    return db_->getLastInsertRowid();
  } catch (const SQLite::Exception& e) {
    ThrowStorageError(path_, fmt::format("storing the analysis of run {}", run_id), e);
  }
}

void Database::AddSectionStats(long long analysis_id, const std::vector<scoring::SectionStat>& stats) {
  try {
    const long long aid = analysis_id;
    // Many rows per statement: a 100 km run has thousands of rows, and one statement step per
    // row cost the batch's single writer more than the rows themselves (store_benchmark).
    constexpr std::size_t kRowsPerInsert = 64;
    constexpr int kColumns = 15;
    auto insert_sql = [](std::size_t rows) {
      std::string sql = R"(INSERT INTO section_stats (analysis_id, channel, band, min_wavelength_m,
        max_wavelength_m, section_start_m, section_end_m, std_mm, peak_mm, peak_chainage_m, valid_fraction,
        speed_kmh, limit_mm, near_edge, assessable) VALUES )";
      for (std::size_t r = 0; r < rows; ++r) sql += r == 0 ? "(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)" : ",(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)";
      return sql;
    };
    std::optional<SQLite::Statement> rest;
    std::map<Channel, std::string> channel_names;
    for (std::size_t first = 0; first < stats.size(); first += kRowsPerInsert) {
      const std::size_t rows = std::min(kRowsPerInsert, stats.size() - first);
      if (rows == kRowsPerInsert && !section_stats_block_)
        section_stats_block_ = std::make_unique<SQLite::Statement>(*db_, insert_sql(rows));
      if (rows < kRowsPerInsert) rest.emplace(*db_, insert_sql(rows));
      SQLite::Statement& st = rows == kRowsPerInsert ? *section_stats_block_ : *rest;
      for (std::size_t r = 0; r < rows; ++r) {
        const auto& s = stats[first + r];
        const int b = static_cast<int>(r) * kColumns;
        st.bind(b + 1, static_cast<int64_t>(aid));
        // Bound without copies (SQLITE_STATIC): the strings outlive the step.
        auto name = channel_names.find(s.channel);
        if (name == channel_names.end()) name = channel_names.emplace(s.channel, std::string(Info(s.channel).name)).first;
        st.bindNoCopy(b + 2, name->second);
        st.bindNoCopy(b + 3, s.band);
        st.bind(b + 4, s.min_wavelength_m);
        st.bind(b + 5, s.max_wavelength_m);
        st.bind(b + 6, s.section_start_m);
        st.bind(b + 7, s.section_end_m);
        BindReal(st, b + 8, units::MToMm(s.std_m));
        BindReal(st, b + 9, units::MToMm(s.peak_m));
        BindReal(st, b + 10, s.peak_chainage_m);
        st.bind(b + 11, s.valid_fraction);
        BindReal(st, b + 12, units::MsToKmh(s.speed_ms));
        BindReal(st, b + 13, units::MToMm(s.limit_m));
        st.bind(b + 14, s.near_edge ? 1 : 0);
        if (s.assessable)
          st.bind(b + 15, *s.assessable ? 1 : 0);
        else
          st.bind(b + 15);
      }
      st.exec();
      st.reset();
    }
    // Its text bindings point into this call's strings: none is kept past it.
    if (section_stats_block_) section_stats_block_->clearBindings();
  } catch (const SQLite::Exception& e) {
    if (section_stats_block_) {
      section_stats_block_->tryReset();  // ready for the next call, whatever failed
      try {
        section_stats_block_->clearBindings();
      } catch (const SQLite::Exception&) {  // the error reported is the one above
      }
    }
    ThrowStorageError(path_, fmt::format("storing the section statistics of analysis {}", analysis_id), e);
  }
}

void Database::FinishAnalysis(long long analysis_id, long long run_id, const scoring::AnalysisResult& result) {
  try {
    detail::InsertFindings(*db_, analysis_id, run_id, result.findings, detail::FindingValueUnit::kMillimetres);
    detail::InsertExceedances(*db_, analysis_id, run_id, result.exceedances, result.limit_checks);
    SQLite::Statement up(*db_, "UPDATE analyses SET warnings_json = ?, section_count = ?, thresholds_json = ? WHERE id = ?");
    up.bind(1, nlohmann::json(result.warnings).dump());
    up.bind(2, static_cast<int64_t>(result.section_count));
    up.bind(3, AppliedThresholdsJson(result.thresholds));
    up.bind(4, static_cast<int64_t>(analysis_id));
    up.exec();
  } catch (const SQLite::Exception& e) {
    ThrowStorageError(path_, fmt::format("storing the analysis of run {}", run_id), e);
  }
  // The analysis estimated what the run's channels contain: a run stored before run_content
  // existed (db/020) gets its estimate here, and a new reference spectrum replaces the old one.
  if (!result.content.empty()) StoreRunContent(run_id, result.content);
  StoreSectionQuality(analysis_id, result.quality);
}

std::vector<StoredFinding> Database::QueryFindings(std::optional<long long> run_id,
                                                   const std::optional<std::string>& line, int min_severity) const {
  return Guarded(path_, "reading findings", [&] { return QueryFindingsUnguarded(run_id, line, min_severity); });
}

std::vector<StoredFinding> Database::QueryFindingsUnguarded(std::optional<long long> run_id,
                                                            const std::optional<std::string>& line,
                                                            int min_severity) const {
  std::string sql = R"(SELECT f.id, f.run_id, r.line, r.source_file, f.kind, f.channel, f.band, f.section_start_m,
      f.section_end_m, f.chainage_m, COALESCE(f.value_mm, 1000 * f.value_ms2), COALESCE(f.limit_mm, 1000 * f.limit_ms2),
      f.ratio, f.severity, f.speed_kmh, f.sensitive_wavelength_m, f.description, f.wavelength_m, f.structure,
      f.start_margin_m, f.end_margin_m FROM findings f JOIN runs r ON r.id = f.run_id WHERE f.severity >= ?)";
  if (run_id) sql += " AND f.run_id = ?";
  if (line) sql += " AND r.line = ?";
  sql += " ORDER BY f.run_id, f.chainage_m, f.channel";
  SQLite::Statement q(*db_, sql);
  int i = 1;
  q.bind(i++, min_severity);
  if (run_id) q.bind(i++, static_cast<int64_t>(*run_id));
  if (line) q.bind(i++, *line);
  std::vector<StoredFinding> out;
  while (q.executeStep()) {
    StoredFinding s;
    s.id = q.getColumn(0).getInt64();
    s.run_id = q.getColumn(1).getInt64();
    s.line = Text(q.getColumn(2));
    s.source_file = Text(q.getColumn(3));
    auto& f = s.finding;
    f.kind = q.getColumn(4).getString();
    f.channel = ParseChannel(q.getColumn(5).getString()).value_or(Channel::kLlLeft);
    f.band = q.getColumn(6).getString();
    f.section_start_m = q.getColumn(7).getDouble();
    f.section_end_m = q.getColumn(8).getDouble();
    f.chainage_m = q.getColumn(9).getDouble();
    f.value_m = units::MmToM(q.getColumn(10).getDouble());
    f.limit_m = units::MmToM(ReadReal(q.getColumn(11)));
    f.ratio = q.getColumn(12).getDouble();
    f.severity = q.getColumn(13).getInt();
    f.speed_ms = units::KmhToMs(ReadReal(q.getColumn(14)));
    f.sensitive_wavelength_m = ReadReal(q.getColumn(15));
    f.description = q.getColumn(16).getString();
    f.wavelength_m = ReadReal(q.getColumn(17));
    f.structure = Text(q.getColumn(18));
    f.start_margin_m = ReadReal(q.getColumn(19));
    f.end_margin_m = ReadReal(q.getColumn(20));
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<std::string> Database::RunHashes() const {
  return Guarded(path_, "listing run hashes", [&]() -> std::vector<std::string> {
    SQLite::Statement q(*db_, "SELECT source_sha256 FROM runs");
    std::vector<std::string> out;
    while (q.executeStep()) out.push_back(q.getColumn(0).getString());
    return out;
  });
}

std::optional<long long> Database::FindThresholdTableByContent(const std::string& sha) const {
  return Guarded(path_, "looking up a threshold table by content", [&]() -> std::optional<long long> {
    SQLite::Statement q(*db_, "SELECT id FROM threshold_tables WHERE content_sha256 = ? ORDER BY id DESC LIMIT 1");
    q.bind(1, sha);
    if (q.executeStep()) return q.getColumn(0).getInt64();
    return std::nullopt;
  });
}

std::vector<long long> Database::ThresholdTablesWithoutContentHash() const {
  return Guarded(path_, "listing threshold tables", [&]() -> std::vector<long long> {
    SQLite::Statement q(*db_, "SELECT id FROM threshold_tables WHERE content_sha256 IS NULL ORDER BY id");
    std::vector<long long> out;
    while (q.executeStep()) out.push_back(q.getColumn(0).getInt64());
    return out;
  });
}

void Database::SetThresholdTableContentHash(long long id, const std::string& sha) {
  try {
    SQLite::Statement q(*db_, "UPDATE threshold_tables SET content_sha256 = ? WHERE id = ?");
    q.bind(1, sha);
    q.bind(2, static_cast<int64_t>(id));
    q.exec();
  } catch (const SQLite::Exception& e) {
    ThrowStorageError(path_, fmt::format("recording the content hash of threshold table {}", id), e);
  }
}

long long Database::StoreLimitTable(const std::string& name, const std::vector<scoring::DefectLimit>& limits,
                                    const std::string& sha, const std::string& provenance_json) {
  try {
    Savepoint tx(*db_);
    SQLite::Statement ins(*db_, "INSERT INTO limit_tables (name, content_sha256, created_at, provenance_json) VALUES (?,?,?,?)");
    ins.bind(1, name);
    ins.bind(2, sha);
    ins.bind(3, UtcNowIso8601());
    ins.bind(4, provenance_json);
    ins.exec();
    const long long id = db_->getLastInsertRowid();
    SQLite::Statement row(*db_, R"(INSERT INTO limit_rows (table_id, seq, channel_group, band, speed_min_kmh,
        speed_max_kmh, alert_mm, intervention_mm, immediate_action_mm, side, base_m, nominal_gauge_mm)
        VALUES (?,?,?,?,?,?,?,?,?,?,?,?))");
    for (std::size_t k = 0; k < limits.size(); ++k) {
      const auto& l = limits[k];
      row.bind(1, static_cast<int64_t>(id));
      row.bind(2, static_cast<int64_t>(k + 1));
      row.bind(3, l.channel_group);
      row.bind(4, l.band);
      row.bind(5, units::MsToKmh(l.speed_min_ms));
      row.bind(6, units::MsToKmh(l.speed_max_ms));
      row.bind(7, units::MToMm(l.alert_m));
      row.bind(8, units::MToMm(l.intervention_m));
      row.bind(9, units::MToMm(l.immediate_m));
      row.bind(10, l.side);
      BindReal(row, 11, l.base_m);
      BindReal(row, 12, units::MToMm(l.nominal_gauge_m));
      row.exec();
      row.reset();
    }
    tx.Release();
    return id;
  } catch (const SQLite::Exception& e) {
    ThrowStorageError(path_, "storing limit table " + name, e);
  }
}

std::optional<long long> Database::FindLimitTableByContent(const std::string& sha) const {
  return Guarded(path_, "looking up a limit table by content", [&]() -> std::optional<long long> {
    SQLite::Statement q(*db_, "SELECT id FROM limit_tables WHERE content_sha256 = ?");
    q.bind(1, sha);
    if (q.executeStep()) return q.getColumn(0).getInt64();
    return std::nullopt;
  });
}

std::vector<scoring::DefectLimit> Database::LoadLimitTable(long long id) const {
  return Guarded(path_, fmt::format("reading limit table {}", id), [&]() -> std::vector<scoring::DefectLimit> {
    SQLite::Statement q(*db_, R"(SELECT channel_group, band, speed_min_kmh, speed_max_kmh, alert_mm, intervention_mm,
        immediate_action_mm, side, base_m, nominal_gauge_mm FROM limit_rows WHERE table_id = ? ORDER BY seq)");
    q.bind(1, static_cast<int64_t>(id));
    std::vector<scoring::DefectLimit> out;
    while (q.executeStep())
      out.push_back({q.getColumn(0).getString(), q.getColumn(1).getString(), units::KmhToMs(q.getColumn(2).getDouble()),
                     units::KmhToMs(q.getColumn(3).getDouble()), units::MmToM(q.getColumn(4).getDouble()),
                     units::MmToM(q.getColumn(5).getDouble()), units::MmToM(q.getColumn(6).getDouble()),
                     q.getColumn(7).getString(), ReadReal(q.getColumn(8)),
                     units::MmToM(ReadReal(q.getColumn(9)))});
    return out;
  });
}

std::optional<std::pair<std::string, std::string>> Database::LimitTableProvenance(long long id) const {
  return Guarded(path_, fmt::format("reading limit table {}", id), [&]() -> std::optional<std::pair<std::string, std::string>> {
    SQLite::Statement q(*db_, "SELECT name, provenance_json FROM limit_tables WHERE id = ?");
    q.bind(1, static_cast<int64_t>(id));
    if (!q.executeStep()) return std::nullopt;
    return std::make_pair(q.getColumn(0).getString(), q.getColumn(1).getString());
  });
}

long long Database::StorePsd(long long run_id, const StoredPsd& p) {
  if (p.frequency_cpm.size() != p.density.size())
    throw StorageError(fmt::format("{}: PSD of run {}: {} frequencies but {} densities", path_, run_id,
                                   p.frequency_cpm.size(), p.density.size()));
  try {
    Savepoint tx(*db_);
    SQLite::Statement ins(*db_, R"(INSERT OR REPLACE INTO psd (run_id, channel, spacing_m, segment_samples,
        overlap_samples, segment_m, overlap, windows_used, windows_skipped, bins, frequency_cpm, density, computed_at,
        tool_version) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?))");
    const int bytes = static_cast<int>(p.density.size() * sizeof(double));
    int i = 1;
    ins.bind(i++, static_cast<int64_t>(run_id));
    ins.bind(i++, std::string(Info(p.channel).name));
    ins.bind(i++, p.spacing_m);
    ins.bind(i++, static_cast<int64_t>(p.segment_samples));
    ins.bind(i++, static_cast<int64_t>(p.overlap_samples));
    ins.bind(i++, p.segment_m);
    ins.bind(i++, p.overlap);
    ins.bind(i++, static_cast<int64_t>(p.windows_used));
    ins.bind(i++, static_cast<int64_t>(p.windows_skipped));
    ins.bind(i++, static_cast<int64_t>(p.density.size()));
    ins.bindNoCopy(i++, static_cast<const void*>(p.frequency_cpm.data()), bytes);
    ins.bindNoCopy(i++, static_cast<const void*>(p.density.data()), bytes);
    ins.bind(i++, UtcNowIso8601());
    ins.bind(i++, Version());
    ins.exec();
    const long long id = db_->getLastInsertRowid();
    tx.Release();
    return id;
  } catch (const SQLite::Exception& e) {
    ThrowStorageError(path_, fmt::format("storing the {} PSD of run {}", Info(p.channel).name, run_id), e);
  }
}

std::vector<StoredPsd> Database::LoadPsds(long long run_id) const {
  return Guarded(path_, fmt::format("reading the PSDs of run {}", run_id), [&]() -> std::vector<StoredPsd> {
    SQLite::Statement q(*db_, R"(SELECT channel, spacing_m, segment_samples, overlap_samples, segment_m, overlap,
        windows_used, windows_skipped, bins, frequency_cpm, density FROM psd WHERE run_id = ? ORDER BY id)");
    q.bind(1, static_cast<int64_t>(run_id));
    std::vector<StoredPsd> out;
    auto blob = [&](int col, std::size_t n, const std::string& what) {
      SQLite::Column c = q.getColumn(col);
      if (static_cast<std::size_t>(c.getBytes()) != n * sizeof(double))
        throw StorageError(fmt::format("{}: PSD of run {}: {} blob of {} bytes, expected {}", path_, run_id, what,
                                       c.getBytes(), n * sizeof(double)));
      std::vector<double> v(n);
      if (n) std::memcpy(v.data(), c.getBlob(), n * sizeof(double));
      return v;
    };
    while (q.executeStep()) {
      StoredPsd p;
      const std::string name = q.getColumn(0).getString();
      auto ch = ParseChannel(name);
      if (!ch) throw StorageError(fmt::format("{}: PSD of run {}: unknown channel {}", path_, run_id, name));
      p.channel = *ch;
      p.spacing_m = q.getColumn(1).getDouble();
      p.segment_samples = q.getColumn(2).getInt64();
      p.overlap_samples = q.getColumn(3).getInt64();
      p.segment_m = q.getColumn(4).getDouble();
      p.overlap = q.getColumn(5).getDouble();
      p.windows_used = q.getColumn(6).getInt64();
      p.windows_skipped = q.getColumn(7).getInt64();
      const auto n = static_cast<std::size_t>(q.getColumn(8).getInt64());
      p.frequency_cpm = blob(9, n, "frequency");
      p.density = blob(10, n, "density");
      out.push_back(std::move(p));
    }
    return out;
  });
}

WriteTransaction::WriteTransaction(Database& db) : db_(db) {
  try {
    db_.db_->exec("BEGIN IMMEDIATE");
  } catch (const SQLite::Exception& e) {
    ThrowStorageError(db_.path_, "starting a write transaction", e);
  }
}

WriteTransaction::~WriteTransaction() {
  if (!open_) return;
  try {
    db_.db_->exec("ROLLBACK");
  } catch (...) {  // nothing was committed; SQLite discards it with the connection
  }
}

void WriteTransaction::Commit() {
  try {
    db_.db_->exec("COMMIT");
    open_ = false;
  } catch (const SQLite::Exception& e) {
    ThrowStorageError(db_.path_, "committing", e);
  }
}


namespace detail {

void InsertFindings(SQLite::Database& db, long long analysis_id, long long run_id,
                    const std::vector<scoring::Finding>& findings, FindingValueUnit unit) {
  const bool mm = unit == FindingValueUnit::kMillimetres;
  SQLite::Statement fi(db, fmt::format(R"(INSERT INTO findings (analysis_id, run_id, kind, channel, band,
      section_start_m, section_end_m, chainage_m, {}, {}, ratio, severity, speed_kmh, sensitive_wavelength_m,
      description, wavelength_m, structure, start_margin_m, end_margin_m) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?))",
      mm ? "value_mm" : "value_ms2",
      mm ? "limit_mm" : "limit_ms2"));
  for (const auto& f : findings) {
    fi.bind(1, static_cast<int64_t>(analysis_id));
    fi.bind(2, static_cast<int64_t>(run_id));
    fi.bind(3, f.kind);
    fi.bind(4, std::string(Info(f.channel).name));
    fi.bind(5, f.band);
    fi.bind(6, f.section_start_m);
    fi.bind(7, f.section_end_m);
    fi.bind(8, f.chainage_m);
    // Findings hold SI: metres, or m/s^2 for response findings.
    fi.bind(9, mm ? units::MToMm(f.value_m) : f.value_m);
    BindReal(fi, 10, mm ? units::MToMm(f.limit_m) : f.limit_m);
    fi.bind(11, f.ratio);
    fi.bind(12, f.severity);
    BindReal(fi, 13, units::MsToKmh(f.speed_ms));
    BindReal(fi, 14, f.sensitive_wavelength_m);
    fi.bind(15, f.description);
    BindReal(fi, 16, f.wavelength_m);
    if (f.structure.empty())
      fi.bind(17);
    else
      fi.bind(17, f.structure);
    BindReal(fi, 18, f.start_margin_m);
    BindReal(fi, 19, f.end_margin_m);
    fi.exec();
    fi.reset();
  }
}

}  // namespace detail

}  // namespace trackwave::store
