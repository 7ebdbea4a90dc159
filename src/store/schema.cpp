// SPDX-License-Identifier: GPL-3.0-or-later
// Schema versioning: the schema_migrations table and Database::Migrate (docs/schema.md).
#include "schema.hpp"

#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "trackwave/core/error.hpp"
#include "trackwave/core/version.hpp"
#include "trackwave/store/database.hpp"
#include "sqlite_error.hpp"

namespace trackwave::store {
namespace detail {

namespace {

const SchemaScript* FindScript(const std::vector<SchemaScript>& scripts, int number) {
  for (const auto& s : scripts)
    if (ScriptNumber(s.name) == number) return &s;
  return nullptr;
}

bool HasMigrationsTable(SQLite::Database& db, const std::string& schema) {
  SQLite::Statement q(db, fmt::format("SELECT count(*) FROM {}.sqlite_master WHERE type = 'table' AND name = "
                                      "'schema_migrations'", schema));
  q.executeStep();
  return q.getColumn(0).getInt() > 0;
}

int UserVersion(SQLite::Database& db, const std::string& schema) {
  return db.execAndGet(fmt::format("PRAGMA {}.user_version", schema)).getInt();
}

// The bookkeeping table; not a db/ script because it records them. applied_at and tool_version
// are NULL for scripts recorded from the user_version of a database from before the table.
constexpr const char* kCreateMigrations = R"(CREATE TABLE IF NOT EXISTS schema_migrations (
  number        INTEGER PRIMARY KEY,  -- the script's three digits: 5 for db/005_*.sql
  name          TEXT    NOT NULL,     -- its file name
  applied_at    TEXT,                 -- ISO 8601, UTC
  tool_version  TEXT
))";

std::pair<std::set<int>, int> ReadApplied(SQLite::Database& db, const std::string& path) {
  return Guarded(path, "reading the schema version",
                 [&] { return std::make_pair(AppliedScriptNumbers(db, "main"), UserVersion(db, "main")); });
}

}  // namespace

int ScriptNumber(const std::string& name) {
  // The embedding glob is db/[0-9][0-9][0-9]_*.sql, so the first three characters are digits.
  if (name.size() < 4 || name[3] != '_') throw std::logic_error("schema script name without number: " + name);
  return std::stoi(name.substr(0, 3));
}

std::set<int> ScriptNumbers(const std::vector<SchemaScript>& scripts) {
  std::set<int> n;
  for (const auto& s : scripts)
    if (!n.insert(ScriptNumber(s.name)).second) throw std::logic_error("two schema scripts numbered " + s.name);
  return n;
}

const std::set<int>& KnownScriptNumbers() {
  static const std::set<int> known = ScriptNumbers(SchemaScripts());
  return known;
}

std::set<int> AppliedScriptNumbers(SQLite::Database& db, const std::string& schema) {
  std::set<int> applied;
  if (HasMigrationsTable(db, schema)) {
    SQLite::Statement q(db, fmt::format("SELECT number FROM {}.schema_migrations", schema));
    while (q.executeStep()) applied.insert(q.getColumn(0).getInt());
    return applied;
  }
  // Before schema_migrations, user_version N meant scripts 001..N had been applied.
  for (int k = 1, n = UserVersion(db, schema); k <= n; ++k) applied.insert(k);
  return applied;
}

void RefuseNewerSchema(const std::string& path, const std::set<int>& applied, int user_version,
                       const std::vector<SchemaScript>& scripts) {
  const std::set<int> known = ScriptNumbers(scripts);
  const int newest = known.empty() ? 0 : *known.rbegin();
  std::string unknown;
  for (int n : applied)
    if (!known.count(n)) unknown += fmt::format("{}{:03d}", unknown.empty() ? "" : ", ", n);
  if (unknown.empty() && user_version <= newest) return;
  const int have = std::max(user_version, applied.empty() ? 0 : *applied.rbegin());
  throw StorageError(fmt::format(
      "{}: database schema version {} is newer than this trackwave {} knows (up to {}{}): use a newer trackwave", path,
      have, Version(), newest,
      unknown.empty() ? "" : fmt::format("; it has schema script {} that this build lacks", unknown)));
}

std::string DescribeScripts(const std::set<int>& numbers) {
  std::string out;
  for (int n : numbers) {
    const SchemaScript* s = FindScript(SchemaScripts(), n);
    out += fmt::format("{}{:03d}{}", out.empty() ? "" : ", ", n, s ? " (" + s->name + ")" : "");
  }
  return out;
}

void RequireSchema(SQLite::Database& db, const std::string& path, const std::vector<SchemaScript>& scripts) {
  const auto [applied, user_version] = ReadApplied(db, path);
  RefuseNewerSchema(path, applied, user_version, scripts);
  std::set<int> missing;
  for (int n : ScriptNumbers(scripts))
    if (!applied.count(n)) missing.insert(n);
  if (!missing.empty())
    throw StorageError(fmt::format("{}: database schema is older than this trackwave's (it lacks schema script {}): a "
                                   "writing command (ingest, analyze) upgrades it",
                                   path, DescribeScripts(missing)));
}

void MigrateSchema(SQLite::Database& db, const std::string& path, const std::vector<SchemaScript>& scripts,
                   const std::string* snapshot) {
  const std::set<int> known = ScriptNumbers(scripts);
  {  // fast path, without the write lock: every known script applied, none unknown
    const auto [applied, user_version] = ReadApplied(db, path);
    RefuseNewerSchema(path, applied, user_version, scripts);
    if (applied == known) return;
  }
  // One transaction under the write lock (BEGIN IMMEDIATE), re-reading there: two processes
  // opening a database at once apply nothing twice, and a script that fails leaves the database
  // as it was, with none of the missing scripts applied. (One commit, not one per script: on a
  // new database that is most of the cost of creating it.)
  std::string current = "recording the applied schema scripts";
  try {
    SQLite::Transaction tx(db, SQLite::TransactionBehavior::IMMEDIATE);
    const std::set<int> applied = AppliedScriptNumbers(db, "main");  // from user_version if there is no table
    RefuseNewerSchema(path, applied, UserVersion(db, "main"), scripts);
    db.exec(kCreateMigrations);
    SQLite::Statement ins(db, "INSERT OR IGNORE INTO schema_migrations (number, name, applied_at, tool_version) "
                              "VALUES (?, ?, ?, ?)");
    for (int n : applied) {
      const SchemaScript* s = FindScript(scripts, n);
      ins.bind(1, n);
      ins.bind(2, s ? s->name : fmt::format("{:03d}", n));
      ins.bind(3);
      ins.bind(4);
      ins.exec();
      ins.reset();
    }
    int newest = UserVersion(db, "main");
    const std::string now = UtcNowIso8601();
    // Empty but for schema_migrations: a new database.
    const bool fresh = snapshot && applied.empty() && newest == 0 &&
                       db.execAndGet("SELECT count(*) FROM sqlite_master WHERE name <> 'schema_migrations'").getInt() == 0;
    if (fresh) {
      current = "creating the schema";
      db.exec(*snapshot);
    }
    for (int n : known) {
      if (applied.count(n)) continue;
      const SchemaScript& script = *FindScript(scripts, n);
      current = "applying " + script.name;
      if (!fresh) db.exec(script.sql);
      ins.bind(1, n);
      ins.bind(2, script.name);
      ins.bind(3, now);
      ins.bind(4, Version());
      ins.exec();
      ins.reset();
      newest = std::max(newest, n);
    }
    // user_version: the newest script applied, for tools that read only it (and for trackwave
    // builds from before schema_migrations, which refuse a user_version above their count).
    db.exec(fmt::format("PRAGMA user_version = {}", newest));
    current = "committing the schema upgrade";
    tx.commit();
  } catch (const SQLite::Exception& e) {
    ThrowStorageError(path, current, e);
  }
}

}  // namespace detail

int Database::CurrentSchemaVersion() {
  const auto& known = detail::KnownScriptNumbers();
  return known.empty() ? 0 : *known.rbegin();
}

int Database::SchemaVersion() const {
  return Guarded(path_, "reading the schema version", [&] {
    const auto applied = detail::AppliedScriptNumbers(*db_, "main");
    return applied.empty() ? 0 : *applied.rbegin();
  });
}

bool Database::SchemaVersionIsCurrent() const {
  return Guarded(path_, "reading the schema version",
                 [&] { return detail::AppliedScriptNumbers(*db_, "main") == detail::KnownScriptNumbers(); });
}

void Database::CheckSchemaForReading() const { detail::RequireSchema(*db_, path_, SchemaScripts()); }

void Database::Migrate() { detail::MigrateSchema(*db_, path_, SchemaScripts(), &detail::SchemaSnapshot()); }

}  // namespace trackwave::store
