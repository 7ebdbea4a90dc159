// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the store: which db/*.sql scripts a database has had applied (docs/schema.md).
// A script is identified by its number (the three digits of its name), not by its position, so a
// database migrated by a build that lacked some script gets exactly the missing ones later.
#include <SQLiteCpp/Database.h>

#include <set>
#include <string>
#include <vector>

#include "trackwave/store/schema_scripts.hpp"

namespace trackwave::store::detail {

/// The number of a script from its name: "006_time_engine.sql" -> 6.
int ScriptNumber(const std::string& name);

/// Numbers of `scripts` (default: the ones this build embeds); throws std::logic_error on a
/// number used twice (the build checks it for db/ at configure time).
std::set<int> ScriptNumbers(const std::vector<SchemaScript>& scripts);
const std::set<int>& KnownScriptNumbers();

/// Numbers of the scripts applied to the attached schema `schema` ("main", "src"): the rows of
/// its schema_migrations table, or, for a database from before that table, 1..user_version.
/// SQLite errors propagate (callers wrap them naming the database).
std::set<int> AppliedScriptNumbers(SQLite::Database& db, const std::string& schema);

/// Throws StorageError naming `path` when the database has a script this build does not know
/// (or a user_version above the newest it knows): its schema is newer than this trackwave.
void RefuseNewerSchema(const std::string& path, const std::set<int>& applied, int user_version,
                       const std::vector<SchemaScript>& scripts = SchemaScripts());

/// Brings the main schema of `db` to `scripts`: records the scripts of a database from before
/// schema_migrations, refuses a newer schema (RefuseNewerSchema), then applies every missing
/// script in number order, one IMMEDIATE transaction each. StorageError names `path`.
/// Every CREATE statement of the schema that `SchemaScripts()` build, in one script: derived
/// from them at build time (src/store/schema_snapshot_main.cpp).
const std::string& SchemaSnapshot();

/// Applies the scripts missing from the database, in number order, in one transaction. A new
/// database (no tables, user_version 0) is created from `snapshot` instead when one is given:
/// the same schema in one step (the scripts then all count as applied).
void MigrateSchema(SQLite::Database& db, const std::string& path, const std::vector<SchemaScript>& scripts,
                   const std::string* snapshot = nullptr);

/// Throws StorageError naming `path` unless exactly `scripts` are applied (readers need that).
void RequireSchema(SQLite::Database& db, const std::string& path, const std::vector<SchemaScript>& scripts);

/// Throws StorageError naming `path` when `db` is not a trackwave database: another program's
/// (tables, but no trackwave schema), or an empty one unless `empty_is_new` (the commands that
/// create a database take an empty file as a new one). Reads only.
void RefuseForeignDatabase(SQLite::Database& db, const std::string& path, bool empty_is_new);

/// "005 (005_x.sql), 007 (007_y.sql)" for the known scripts in `numbers`.
std::string DescribeScripts(const std::set<int>& numbers);

}  // namespace trackwave::store::detail
