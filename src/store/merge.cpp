// SPDX-License-Identifier: GPL-3.0-or-later
// Database::MergeFrom: copies another trackwave database's runs and tables into this one.
#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/format.h>

#include <map>
#include <set>

#include "trackwave/core/error.hpp"
#include "trackwave/store/database.hpp"
#include "schema.hpp"

namespace trackwave::store {

namespace {

struct Column {
  std::string name;
  bool integer_key;  ///< the INTEGER PRIMARY KEY (rowid alias): given a new value on copy
};

std::vector<Column> Columns(SQLite::Database& db, const std::string& schema, const std::string& table) {
  SQLite::Statement q(db, fmt::format("PRAGMA {}.table_info(\"{}\")", schema, table));
  std::vector<Column> cols;
  std::vector<std::pair<std::string, std::string>> pk;  // (name, type) of primary-key columns
  while (q.executeStep()) {
    const std::string name = q.getColumn(1).getString(), type = q.getColumn(2).getString();
    cols.push_back({name, false});
    if (q.getColumn(5).getInt() > 0) pk.emplace_back(name, type);
  }
  if (pk.size() == 1 && (pk[0].second == "INTEGER" || pk[0].second == "integer"))
    for (auto& c : cols) c.integer_key = c.name == pk[0].first;
  return cols;
}

// INSERT INTO main.T (cols but the rowid key) SELECT ... FROM src.T WHERE `where`, with
// `replace` giving the expression for some columns (new ids). Columns that other helpers'
// migrations add are copied without this code knowing them.
std::string CopySql(SQLite::Database& db, const std::string& table, const std::map<std::string, std::string>& replace,
                    const std::string& where) {
  std::string into, select;
  for (const auto& c : Columns(db, "main", table)) {
    if (c.integer_key && !replace.count(c.name)) continue;
    into += (into.empty() ? "" : ", ") + ("\"" + c.name + "\"");
    auto it = replace.find(c.name);
    select += (select.empty() ? "" : ", ") + (it != replace.end() ? it->second : "s.\"" + c.name + "\"");
  }
  return fmt::format("INSERT INTO main.\"{}\" ({}) SELECT {} FROM src.\"{}\" s WHERE {} ORDER BY s.rowid", table, into,
                     select, table, where);
}

std::vector<long long> Ids(SQLite::Database& db, const std::string& sql) {
  SQLite::Statement q(db, sql);
  std::vector<long long> out;
  while (q.executeStep()) out.push_back(q.getColumn(0).getInt64());
  return out;
}

std::string Sql(long long v) { return std::to_string(v); }
std::string SqlOr(std::optional<long long> v) { return v ? std::to_string(*v) : "NULL"; }

using IdMap = std::map<long long, long long>;  // source id -> id here

// The id here of a source id that `m` maps, for a column that may be NULL.
std::optional<long long> Mapped(const IdMap& m, const SQLite::Column& c) {
  if (c.isNull()) return std::nullopt;
  auto it = m.find(c.getInt64());
  return it == m.end() ? std::nullopt : std::optional<long long>(it->second);
}

// The source must have exactly this build's scripts: newer is refused, older is migrated first
// by opening it (the copy assumes both schemas are the same).
void CheckSourceSchema(SQLite::Database& db, const std::string& source_path) {
  const auto src_applied = detail::AppliedScriptNumbers(db, "src");
  detail::RefuseNewerSchema(source_path, src_applied, db.execAndGet("PRAGMA src.user_version").getInt());
  if (src_applied != detail::KnownScriptNumbers())
    throw StorageError(
        fmt::format("{}: schema version {}, expected {}: the scripts applied differ "
                    "from this trackwave's ({})",
                    source_path, src_applied.empty() ? 0 : *src_applied.rbegin(), Database::CurrentSchemaVersion(),
                    detail::DescribeScripts(detail::KnownScriptNumbers())));
}

// Threshold or limit tables (`table`, their rows in `rows`): one per content hash. Returns every
// source table's id here; counts the tables copied into `added`.
template <typename FindByContent>
IdMap MergeContentTables(SQLite::Database& db, const std::string& table, const std::string& rows,
                         FindByContent find_by_content, long long& added) {
  IdMap out;
  for (long long id : Ids(db, "SELECT id FROM src." + table + " ORDER BY id")) {
    SQLite::Statement h(db, "SELECT content_sha256 FROM src." + table + " WHERE id = ?");
    h.bind(1, static_cast<int64_t>(id));
    h.executeStep();
    std::optional<long long> same;
    if (!h.getColumn(0).isNull()) same = find_by_content(h.getColumn(0).getString());
    if (!same) {
      db.exec(CopySql(db, table, {}, "s.id = " + Sql(id)));
      same = db.getLastInsertRowid();
      db.exec(CopySql(db, rows, {{"table_id", Sql(*same)}}, "s.table_id = " + Sql(id)));
      ++added;
    }
    out[id] = *same;
  }
  return out;
}

using TableColumn = std::pair<std::string, std::string>;  // (table, column)

// Tables that hang off a run and that this code does not know (added by later migrations):
// those to copy with the run id replaced (nothing refers to their rows, and their only foreign
// key is the run). Each other unknown table that has rows is named in `not_merged`.
std::vector<TableColumn> RunChildTables(SQLite::Database& db, std::vector<std::string>& not_merged) {
  static const std::set<std::string> kKnown{"runs",
                                            "repairs",
                                            "segments",
                                            "segment_samples",
                                            "analyses",
                                            "section_stats",
                                            "findings",
                                            "exceedances",
                                            "limit_checks",
                                            "psd",
                                            "threshold_tables",
                                            "threshold_rows",
                                            "limit_tables",
                                            "limit_rows",
                                            "run_alignments",
                                            "alignment_points",
                                            "response_analyses",
                                            "section_responses",
                                            "response_series",
                                            "section_quality",
                                            "section_tqi",
                                            "plans",
                                            "plan_rows",
                                            "schema_migrations"};  // the same in both: checked first
  SQLite::Statement q(db, "SELECT name FROM src.sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'");
  std::vector<std::string> tables;
  while (q.executeStep()) tables.push_back(q.getColumn(0).getString());
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> fks;  // table -> (column, parent)
  std::set<std::string> referenced;
  for (const auto& t : tables) {
    SQLite::Statement f(db, fmt::format("PRAGMA src.foreign_key_list(\"{}\")", t));
    while (f.executeStep()) {
      fks[t].emplace_back(f.getColumn(3).getString(), f.getColumn(2).getString());
      referenced.insert(f.getColumn(2).getString());
    }
  }
  std::vector<TableColumn> run_children;
  for (const auto& t : tables) {
    if (kKnown.count(t)) continue;
    bool only_runs = !fks[t].empty();
    std::string run_col;
    for (const auto& [col, parent] : fks[t]) {
      if (parent == "runs" && run_col.empty())
        run_col = col;
      else
        only_runs = false;
    }
    if (only_runs && !referenced.count(t))
      run_children.emplace_back(t, run_col);
    else if (db.execAndGet(fmt::format("SELECT EXISTS (SELECT 1 FROM src.\"{}\")", t)).getInt())
      not_merged.push_back(t);
  }
  return run_children;
}

// What a merge copies along with each run: where the tables it refers to are here.
struct RunCopy {
  SQLite::Database& db;
  const IdMap& thresholds;
  const IdMap& limits;
  const std::vector<TableColumn>& run_children;
  MergeCounts& n;
};

// The source analysis `aid` of run `run_sql` (its id here), with what hangs off it.
void CopyAnalysis(const RunCopy& c, const SQLite::Statement& a, const std::string& run_sql) {
  SQLite::Database& db = c.db;
  const long long aid = a.getColumn(0).getInt64();
  db.exec(CopySql(db, "analyses",
                  {{"run_id", run_sql},
                   {"threshold_table_id", SqlOr(Mapped(c.thresholds, a.getColumn(1)))},
                   {"limit_table_id", SqlOr(Mapped(c.limits, a.getColumn(2)))}},
                  "s.id = " + Sql(aid)));
  const std::string new_aid = Sql(db.getLastInsertRowid()), from = "s.analysis_id = " + Sql(aid);
  db.exec(CopySql(db, "section_stats", {{"analysis_id", new_aid}}, from));
  for (const char* quality : {"section_quality", "section_tqi"})
    db.exec(CopySql(db, quality, {{"analysis_id", new_aid}}, from));
  // Table and response findings alike: they hang off the analysis.
  db.exec(CopySql(db, "findings", {{"analysis_id", new_aid}, {"run_id", run_sql}}, from));
  db.exec(CopySql(db, "exceedances", {{"analysis_id", new_aid}, {"run_id", run_sql}}, from));
  db.exec(CopySql(db, "limit_checks", {{"analysis_id", new_aid}}, from));
  // The response scoring of the analysis (db/004), its sections and series.
  for (long long rid : Ids(db, "SELECT id FROM src.response_analyses WHERE analysis_id = " + Sql(aid))) {
    db.exec(CopySql(db, "response_analyses", {{"analysis_id", new_aid}, {"run_id", run_sql}}, "s.id = " + Sql(rid)));
    const long long new_rid = db.getLastInsertRowid();
    db.exec(CopySql(db, "section_responses", {{"response_id", Sql(new_rid)}}, "s.response_id = " + Sql(rid)));
    db.exec(CopySql(db, "response_series", {{"response_id", Sql(new_rid)}}, "s.response_id = " + Sql(rid)));
    ++c.n.response_scorings_added;
  }
}

// Copies the source run `id` (not present here) with all that hangs off it; returns its id here.
// A planned run's marks (db/027) are set by LinkPlannedRuns, once its runs and plan are here.
long long CopyRun(const RunCopy& c, long long id) {
  SQLite::Database& db = c.db;
  db.exec(CopySql(db, "runs", {{"planned_from_run", "NULL"}, {"plan_id", "NULL"}}, "s.id = " + Sql(id)));
  const long long run = db.getLastInsertRowid();
  const std::string run_sql = Sql(run);
  db.exec(CopySql(db, "repairs", {{"run_id", run_sql}}, "s.run_id = " + Sql(id)));
  for (long long seg : Ids(db, "SELECT id FROM src.segments WHERE run_id = " + Sql(id) + " ORDER BY seq")) {
    db.exec(CopySql(db, "segments", {{"run_id", run_sql}}, "s.id = " + Sql(seg)));
    const long long new_seg = db.getLastInsertRowid();
    db.exec(CopySql(db, "segment_samples", {{"segment_id", Sql(new_seg)}}, "s.segment_id = " + Sql(seg)));
  }
  SQLite::Statement a(db, "SELECT id, threshold_table_id, limit_table_id FROM src.analyses WHERE run_id = ?");
  a.bind(1, static_cast<int64_t>(id));
  while (a.executeStep()) CopyAnalysis(c, a, run_sql);
  db.exec(CopySql(db, "psd", {{"run_id", run_sql}}, "s.run_id = " + Sql(id)));
  for (const auto& [table, column] : c.run_children)
    db.exec(CopySql(db, table, {{column, run_sql}}, fmt::format("s.\"{}\" = {}", column, id)));
  return run;
}

// Alignments refer to other runs (the reference and the root), which may come later in the
// source: copied once every run has its id here, for the runs `added`. An alignment whose
// reference run is not in the source is not copied.
void CopyAlignments(SQLite::Database& db, const std::vector<long long>& added, const IdMap& runs) {
  if (!db.tableExists("run_alignments")) return;
  auto id_of = [&](long long source_id) -> std::optional<long long> {
    auto it = runs.find(source_id);
    return it == runs.end() ? std::nullopt : std::optional<long long>(it->second);
  };
  for (long long id : added) {
    SQLite::Statement q(db, "SELECT reference_run_id, root_run_id FROM src.run_alignments WHERE run_id = ?");
    q.bind(1, static_cast<int64_t>(id));
    if (!q.executeStep()) continue;
    const auto ref = id_of(q.getColumn(0).getInt64()), root = id_of(q.getColumn(1).getInt64());
    if (!ref || !root) continue;
    const std::string run_sql = Sql(runs.at(id));
    db.exec(CopySql(db, "run_alignments",
                    {{"run_id", run_sql}, {"reference_run_id", Sql(*ref)}, {"root_run_id", Sql(*root)}},
                    "s.run_id = " + Sql(id)));
    db.exec(CopySql(db, "alignment_points", {{"run_id", run_sql}}, "s.run_id = " + Sql(id)));
  }
}

// The plans here (db/026) the same as source plan :source of run :run here, oldest first: every
// column but the id and the run equal (columns of later migrations too), and the same rows.
std::string SamePlansSql(SQLite::Database& db) {
  std::string same, rows;
  for (const auto& c : Columns(db, "main", "plans"))
    if (c.name != "id" && c.name != "run_id") same += fmt::format(" AND t.\"{0}\" IS s.\"{0}\"", c.name);
  for (const auto& c : Columns(db, "main", "plan_rows"))
    if (c.name != "plan_id") rows += (rows.empty() ? "\"" : ", \"") + c.name + "\"";
  const std::string of_source = fmt::format("SELECT {} FROM src.plan_rows WHERE plan_id = s.id", rows),
                    of_here = fmt::format("SELECT {} FROM main.plan_rows WHERE plan_id = t.id", rows);
  return fmt::format(
      "SELECT t.id FROM main.plans t, src.plans s WHERE s.id = :source AND t.run_id = :run{} "
      "AND NOT EXISTS ({} EXCEPT {}) AND NOT EXISTS ({} EXCEPT {}) ORDER BY t.id",
      same, of_source, of_here, of_here, of_source);
}

// The plans of every source run with their rows, under the run's id here; returns every source
// plan's id here. A plan here the same as a source plan stands for it and is not copied; each
// stands for one source plan only, so that two equal plans of one source stay two.
IdMap MergePlans(SQLite::Database& db, const IdMap& runs, const std::string& source_path, MergeCounts& n) {
  IdMap out;
  std::set<long long> standing;  // plans here that stand for a source plan
  SQLite::Statement same(db, SamePlansSql(db));
  SQLite::Statement q(db, "SELECT id, run_id FROM src.plans ORDER BY id");
  while (q.executeStep()) {
    const long long id = q.getColumn(0).getInt64(), source_run = q.getColumn(1).getInt64();
    const auto run = runs.find(source_run);
    if (run == runs.end())
      throw InputError(fmt::format("{}: plan {} is of run {}, which it does not hold", source_path, id, source_run));
    same.bind(":source", static_cast<int64_t>(id));
    same.bind(":run", static_cast<int64_t>(run->second));
    std::optional<long long> here;
    while (!here && same.executeStep())
      if (!standing.count(same.getColumn(0).getInt64())) here = same.getColumn(0).getInt64();
    same.reset();
    if (here) {
      ++n.plans_present;
    } else {
      db.exec(CopySql(db, "plans", {{"run_id", Sql(run->second)}}, "s.id = " + Sql(id)));
      here = db.getLastInsertRowid();
      db.exec(CopySql(db, "plan_rows", {{"plan_id", Sql(*here)}}, "s.plan_id = " + Sql(id)));
      ++n.plans_added;
    }
    standing.insert(*here);
    out[id] = *here;
  }
  return out;
}

// A copied planned run's texts name the source's ids ("planned: plan P of run R" in source_file
// and in its measurement system, both ids in config_json): renamed from `from` to `to`, the
// ids here. Its source_sha256 stays: it is the run's identity, the same in every database.
void RenamePlannedRun(SQLite::Database& db, long long run, const std::string& from, const std::string& to) {
  SQLite::Statement u(db, R"(UPDATE main.runs SET source_file = replace(source_file, :from, :to),
      metadata_json = replace(metadata_json, :from, :to),
      config_json = CASE WHEN json_valid(config_json)
          THEN json_set(config_json, '$.planned_from_run', planned_from_run, '$.plan_id', plan_id)
          ELSE config_json END
      WHERE id = :run)");
  u.bind(":from", from);
  u.bind(":to", to);
  u.bind(":run", static_cast<int64_t>(run));
  u.exec();
}

// A planned run (db/027) refers to its measured run and its plan, which may come later in the
// source: marked once every run and plan has its id here. A copied run gets both (a plan that
// is not in the source: NULL); a planned run already here whose plan did not come along in an
// earlier merge gets it now.
void LinkPlannedRuns(SQLite::Database& db, const IdMap& runs, const IdMap& plans, const std::set<long long>& added,
                     const std::string& source_path) {
  SQLite::Statement q(db, "SELECT id, planned_from_run, plan_id FROM src.runs WHERE planned_from_run IS NOT NULL");
  while (q.executeStep()) {
    const long long id = q.getColumn(0).getInt64();
    const auto measured = Mapped(runs, q.getColumn(1));
    const auto plan = Mapped(plans, q.getColumn(2));
    if (!measured)
      throw InputError(fmt::format("{}: run {} is planned from run {}, which it does not hold", source_path, id,
                                   q.getColumn(1).getInt64()));
    if (added.count(id)) {
      db.exec(fmt::format("UPDATE main.runs SET planned_from_run = {}, plan_id = {} WHERE id = {}", *measured,
                          SqlOr(plan), runs.at(id)));
      if (plan)
        RenamePlannedRun(db, runs.at(id), PlannedRunSource(q.getColumn(2).getInt64(), q.getColumn(1).getInt64()),
                         PlannedRunSource(*plan, *measured));
    } else if (plan)
      db.exec(fmt::format("UPDATE main.runs SET plan_id = {} WHERE id = {} AND plan_id IS NULL", *plan, runs.at(id)));
  }
}

}  // namespace

MergeCounts Database::MergeFrom(const std::string& source_file, const std::string& source_name) {
  const std::string& source_path = source_name.empty() ? source_file : source_name;  // in messages
  MergeCounts n;
  auto& db = *db_;
  try {
    SQLite::Statement attach(db, "ATTACH DATABASE ? AS src");
    attach.bind(1, ReadOnlyUri(source_file));  // merge never changes its sources
    attach.exec();
  } catch (const SQLite::Exception& e) {
    throw StorageError(fmt::format("{}: cannot attach {}: {}", path_, source_path, e.getErrorStr()));
  }
  struct Detach {
    SQLite::Database& db;
    ~Detach() {
      try {
        db.exec("DETACH DATABASE src");
      } catch (...) {
      }
    }
  } detach{db};
  try {
    CheckSourceSchema(db, source_path);
    WriteTransaction tx(*this);
    const IdMap thresholds = MergeContentTables(
        db, "threshold_tables", "threshold_rows", [&](const std::string& h) { return FindThresholdTableByContent(h); },
        n.threshold_tables_added);
    const IdMap limits = MergeContentTables(
        db, "limit_tables", "limit_rows", [&](const std::string& h) { return FindLimitTableByContent(h); },
        n.limit_tables_added);
    const std::vector<TableColumn> run_children = RunChildTables(db, n.tables_not_merged);
    // Runs: the content hash is the identity; a run already present is left as it is.
    const RunCopy copy{db, thresholds, limits, run_children, n};
    IdMap runs;                    // for every source run
    std::vector<long long> added;  // source ids of the runs copied
    for (long long id : Ids(db, "SELECT id FROM src.runs ORDER BY id")) {
      SQLite::Statement h(db, "SELECT source_sha256 FROM src.runs WHERE id = ?");
      h.bind(1, static_cast<int64_t>(id));
      h.executeStep();
      if (auto present = FindRunByHash(h.getColumn(0).getString())) {
        runs[id] = *present;
        ++n.runs_present;
        continue;
      }
      runs[id] = CopyRun(copy, id);
      added.push_back(id);
      ++n.runs_added;
    }
    CopyAlignments(db, added, runs);
    const IdMap plans = MergePlans(db, runs, source_path, n);
    LinkPlannedRuns(db, runs, plans, {added.begin(), added.end()}, source_path);
    tx.Commit();
  } catch (const SQLite::Exception& e) {
    throw StorageError(fmt::format("{}: merging {}: {} (SQLite extended code {})", path_, source_path, e.getErrorStr(),
                                   e.getExtendedErrorCode()));
  }
  return n;
}

}  // namespace trackwave::store
