// SPDX-License-Identifier: GPL-3.0-or-later
// Merging per-line databases into one.
#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <tuple>

#include "trackwave/app/analyse.hpp"
#include "trackwave/app/ingest.hpp"
#include "trackwave/app/merge.hpp"
#include "trackwave/app/plan.hpp"
#include "trackwave/app/psd.hpp"
#include "trackwave/app/response.hpp"
#include "trackwave/core/error.hpp"
#include "test_support.hpp"

namespace trackwave::app {
namespace {

namespace fs = std::filesystem;

const std::string kSource = TRACKWAVE_SOURCE_DIR;

class Merge : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::FreshTestDir("trackwave_merge"); }
  void TearDown() override { fs::remove_all(dir_); }
  // A 1 km record of line "a" or "b" (the name's first letter), al_right masked throughout.
  std::string Track(const std::string& name, double amp_mm, double start_m) {
    testing::WriteWaveTrack(dir_ / name, amp_mm, start_m, 4001, "# line: " + name.substr(0, 1) + "\n", 350, true);
    return (dir_ / name).string();
  }
  // Ingests, analyses (against the paper's table and the example limits) and stores the PSDs.
  void Fill(store::Database& db, const std::vector<std::string>& files) {
    AnalysisRequest req;
    req.thresholds_file = kSource + "/sample_data/thresholds_paper_table3.csv";
    req.limits_file = kSource + "/sample_data/limits_example.csv";
    const auto plan = MakeAnalysisPlan(db, req);
    for (const auto& f : files) {
      const auto o = IngestFile(db, f, io::CanonicalProfile());
      if (o.duplicate) continue;
      const auto scored = ScoreRuns(db, {o.run_id}, plan, std::nullopt);
      ASSERT_TRUE(scored.at(0).error.empty()) << scored[0].error;
      StorePsds(db, o.run_id, GeometryPsds(o.run->record, {}));
    }
  }
  fs::path dir_;
};

TEST_F(Merge, RunsKeepTheirHashesAndMergingTwiceAddsNothing) {
  const auto a1 = Track("a1.csv", 4.4, 10000), a2 = Track("a2.csv", 2.0, 20000), b1 = Track("b1.csv", 5.0, 30000);
  const std::string pa = (dir_ / "a.db").string(), pb = (dir_ / "b.db").string(), pn = (dir_ / "n.db").string();
  {
    store::Database a(pa), b(pb);
    Fill(a, {a1, a2});
    Fill(b, {b1, a2});  // a2 in both
  }
  store::Database net(pn);
  const auto first = MergeDatabase(net, pa);
  EXPECT_EQ(first.runs_added, 2);
  // The paper's table only: the bundled CRH380's check of its 350 km/h row is not stored.
  EXPECT_EQ(first.threshold_tables_added, 1);
  EXPECT_EQ(first.limit_tables_added, 1);
  const auto second = MergeDatabase(net, pb);
  EXPECT_EQ(second.runs_added, 1);
  EXPECT_EQ(second.runs_present, 1);
  EXPECT_EQ(second.threshold_tables_added, 0);  // the same content: matched, not copied
  EXPECT_EQ(second.limit_tables_added, 0);
  EXPECT_TRUE(second.tables_not_merged.empty());
  for (const auto& src : {pa, pb}) {
    const auto again = MergeDatabase(net, src);
    EXPECT_EQ(again.runs_added, 0);
    EXPECT_EQ(again.threshold_tables_added + again.limit_tables_added, 0);
  }
  ASSERT_EQ(net.ListRuns().size(), 3u);

  // Everything of a run came along, under its new ids: samples, findings, PSDs.
  store::Database b(pb);
  const auto src_run = b.ListRuns()[0];  // b1
  std::optional<long long> id = net.FindRunByHash(src_run.source_sha256);
  ASSERT_TRUE(id);
  const auto here = net.LoadRecord(*id), there = b.LoadRecord(src_run.id);
  ASSERT_EQ(here.segments.size(), there.segments.size());
  EXPECT_EQ(here.segments[0].channels.at(Channel::kLlLeft), there.segments[0].channels.at(Channel::kLlLeft));
  EXPECT_EQ(here.metadata, there.metadata);
  const auto f_here = net.QueryFindings(*id, std::nullopt, 1), f_there = b.QueryFindings(src_run.id, std::nullopt, 1);
  ASSERT_EQ(f_here.size(), f_there.size());
  ASSERT_FALSE(f_here.empty());
  for (std::size_t k = 0; k < f_here.size(); ++k) {
    EXPECT_EQ(f_here[k].finding.chainage_m, f_there[k].finding.chainage_m);
    EXPECT_EQ(f_here[k].run_id, *id);
  }
  const auto p_here = net.LoadPsds(*id), p_there = b.LoadPsds(src_run.id);
  ASSERT_EQ(p_here.size(), 3u);  // al_right is all NaN: no PSD
  EXPECT_EQ(p_here[2].density, p_there[2].density);
  // The analysis points at the merged copy of its threshold table.
  EXPECT_EQ(StoredThresholds(net, "").table.name, "paper-table3");
  EXPECT_EQ(net.ListRuns(std::string("b")).size(), 1u);

  EXPECT_THROW(MergeDatabase(net, pn), ConfigError);
  EXPECT_THROW(MergeDatabase(net, (dir_ / "none.db").string()), InputError);
}

long long Rows(const std::string& db, const std::string& table) {
  SQLite::Database d(db, SQLite::OPEN_READONLY);
  return d.execAndGet("SELECT COUNT(*) FROM \"" + table + "\"").getInt64();
}

// The response scorings (db/004) come along with their runs, under the new ids of the run and
// its analysis; merging again adds nothing (runs are keyed by content hash).
TEST_F(Merge, ResponseScoringsComeAlongWithTheirRuns) {
  auto track = [&](const std::string& name, double amp_mm, double start_m) {  // no masked channel
    // 2 km: a segment is scored after its 200 m lead-in and the carbody's ~1 km settling at 350 km/h.
    testing::WriteWaveTrack(dir_ / name, amp_mm, start_m, 8001, "# line: " + name.substr(0, 1) + "\n");
    return (dir_ / name).string();
  };
  const auto a1 = track("a1.csv", 4.4, 10000), a2 = track("a2.csv", 2.0, 20000), b1 = track("b1.csv", 5.0, 30000);
  const std::string pa = (dir_ / "a.db").string(), pn = (dir_ / "n.db").string();
  {
    store::Database a(pa);
    AnalysisRequest req;
    req.thresholds_file = kSource + "/sample_data/thresholds_paper_table3.csv";
    req.line_speed_kmh = 350;
    const auto plan = MakeAnalysisPlan(a, req);
    ResponseRequest rr;
    rr.vehicle_file = kSource + "/sample_data/vehicles/crh380.toml";
    rr.allowable_z_ms2 = 0.5;  // so that the 4.4 mm wave gives response findings
    const auto rplan = MakeResponsePlan(rr, plan);
    std::vector<long long> ids;
    for (const auto& f : {a1, a2}) ids.push_back(IngestFile(a, f, io::CanonicalProfile()).run_id);
    for (const auto& r : ScoreRuns(a, ids, plan, rplan)) ASSERT_TRUE(r.error.empty()) << r.error;
  }
  store::Database net(pn);
  IngestFile(net, b1, io::CanonicalProfile());  // ids here differ from the source's
  const auto first = MergeDatabase(net, pa);
  EXPECT_EQ(first.runs_added, 2);
  EXPECT_EQ(first.response_scorings_added, 2);
  EXPECT_TRUE(first.tables_not_merged.empty()) << first.tables_not_merged.front();

  store::Database a(pa, store::OpenMode::kReadOnly);
  std::size_t response_findings = 0;
  for (const auto& src : a.ListRuns()) {
    const auto id = net.FindRunByHash(src.source_sha256);
    ASSERT_TRUE(id);
    ASSERT_NE(*id, src.id);
    const auto there = a.LoadResponse(src.id), here = net.LoadResponse(*id);
    ASSERT_TRUE(there && here);
    EXPECT_EQ(here->analysis_id, net.LoadAnalysis(*id)->id);
    EXPECT_EQ(here->run_id, *id);
    EXPECT_EQ(here->vehicle_sha256, there->vehicle_sha256);
    EXPECT_EQ(here->allowable_z_ms2, 0.5);
    ASSERT_EQ(here->sections.size(), there->sections.size());
    ASSERT_FALSE(here->sections.empty());
    for (std::size_t k = 0; k < here->sections.size(); ++k) {
      EXPECT_EQ(here->sections[k].status, there->sections[k].status);
      if (there->sections[k].status == response::SectionStatus::kScored) {
        EXPECT_EQ(here->sections[k].max_acc_z_ms2[0], there->sections[k].max_acc_z_ms2[0]);
      }
    }
    const auto s_here = net.LoadResponseSeries(here->id), s_there = a.LoadResponseSeries(there->id);
    ASSERT_EQ(s_here.size(), s_there.size());
    ASSERT_FALSE(s_here.empty());
    EXPECT_EQ(s_here[0].first_chainage_m, s_there[0].first_chainage_m);
    EXPECT_EQ(s_here[0].acc_z_ms2, s_there[0].acc_z_ms2);
    // The response findings, with their unit, under the run's new id.
    auto responses = [](const std::vector<store::StoredFinding>& f) {
      std::vector<double> v;
      for (const auto& x : f)
        if (x.finding.kind == "response") v.push_back(x.finding.value_m);
      return v;
    };
    const auto merged = responses(net.QueryFindings(*id, std::nullopt, 1));
    EXPECT_EQ(merged, responses(a.QueryFindings(src.id, std::nullopt, 1)));
    response_findings += merged.size();
  }
  EXPECT_GT(response_findings, 0u);
  const long long analyses = Rows(pn, "response_analyses"), sections = Rows(pn, "section_responses"),
                  series = Rows(pn, "response_series"), findings = Rows(pn, "findings");
  EXPECT_EQ(analyses, 2);
  EXPECT_EQ(sections, Rows(pa, "section_responses"));
  EXPECT_EQ(series, Rows(pa, "response_series"));
  const auto again = MergeDatabase(net, pa);
  EXPECT_EQ(again.runs_added + again.response_scorings_added, 0);
  EXPECT_EQ(Rows(pn, "response_analyses"), analyses);
  EXPECT_EQ(Rows(pn, "section_responses"), sections);
  EXPECT_EQ(Rows(pn, "response_series"), series);
  EXPECT_EQ(Rows(pn, "findings"), findings);
}

// Plans (db/026) and planned runs (db/027) in merges: the plans of a run come along under its
// new id, with their rows; a planned run points at its plan here.
class MergePlans : public Merge {
 protected:
  // A database holding the 1 km record a1.csv (run 1), analysed; returns its path.
  std::string Measured(const std::string& name) {
    const auto a1 = Track("a1.csv", 4.4, 10000), path = (dir_ / name).string();
    store::Database db(path);
    Fill(db, {a1});
    return path;
  }
  // Plans [from, to) of run 1 and stores the planned run; the plan made at `created_at`.
  PlanOutcome Plan(const std::string& path, double from_m, double to_m, const std::string& created_at) {
    store::Database db(path);
    PlanRequest req;
    req.run_id = 1;
    req.from_m = from_m;
    req.to_m = to_m;
    req.analysis.thresholds_file = kSource + "/sample_data/thresholds_paper_table3.csv";
    req.as_run = true;
    const PlanOutcome made = MakePlan(db, req);
    SQLite::Database raw(path, SQLite::OPEN_READWRITE);
    raw.exec("UPDATE plans SET created_at = '" + created_at + "' WHERE id = " + std::to_string(made.plan_id));
    return made;
  }
};

// A plan as text (every column but its ids, then its rows by plane, rail and chainage): what
// compares equal across databases whatever ids the plan and its run have there.
std::string PlanText(SQLite::Database& db, long long plan_id) {
  SQLite::Statement q(db, "SELECT created_at, tool_version, from_m, to_m, objective, feasible, inputs_json, "
                          "summary_json FROM plans WHERE id = ?");
  q.bind(1, static_cast<int64_t>(plan_id));
  if (!q.executeStep()) return "no plan " + std::to_string(plan_id);
  std::ostringstream s;
  s << std::setprecision(17);
  for (int k = 0; k < q.getColumnCount(); ++k) s << q.getColumn(k).getString() << '|';
  SQLite::Statement r(db, "SELECT plane, rail, chainage_m, adjustment_mm FROM plan_rows WHERE plan_id = ? "
                          "ORDER BY plane, rail, chainage_m");
  r.bind(1, static_cast<int64_t>(plan_id));
  int rows = 0;
  for (; r.executeStep(); ++rows)
    s << r.getColumn(0).getString() << ' ' << r.getColumn(1).getString() << ' ' << r.getColumn(2).getDouble() << ' '
      << r.getColumn(3).getDouble() << ';';
  return s.str() + " rows " + std::to_string(rows);
}

// The plans of the run with this content hash, as PlanText gives them, sorted.
std::vector<std::string> PlansOf(const std::string& path, const std::string& run_sha256) {
  SQLite::Database db(path, SQLite::OPEN_READONLY);
  SQLite::Statement q(db, "SELECT p.id FROM plans p JOIN runs r ON r.id = p.run_id WHERE r.source_sha256 = ?");
  q.bind(1, run_sha256);
  std::vector<long long> ids;
  while (q.executeStep()) ids.push_back(q.getColumn(0).getInt64());
  std::vector<std::string> out;
  for (long long id : ids) out.push_back(PlanText(db, id));
  std::sort(out.begin(), out.end());
  return out;
}

// Each planned run (by its content hash): the hash of the run it was planned from and the plan
// it points at (PlanText; "no plan 0" when its plan_id is NULL).
std::map<std::string, std::string> PlannedRuns(const std::string& path) {
  SQLite::Database db(path, SQLite::OPEN_READONLY);
  SQLite::Statement q(db, "SELECT r.source_sha256, m.source_sha256, coalesce(r.plan_id, 0) FROM runs r "
                          "JOIN runs m ON m.id = r.planned_from_run");
  std::vector<std::tuple<std::string, std::string, long long>> planned;
  while (q.executeStep())
    planned.emplace_back(q.getColumn(0).getString(), q.getColumn(1).getString(), q.getColumn(2).getInt64());
  std::map<std::string, std::string> out;
  for (const auto& [sha, measured, plan] : planned) out[sha] = "from " + measured + ": " + PlanText(db, plan);
  return out;
}

long long Count(const std::string& path, const std::string& table) { return Rows(path, table); }

// Into an empty database and into one whose ids differ: the plan, its rows and summary, and the
// planned run's marks as in the source, under the ids here; merging again adds nothing.
TEST_F(MergePlans, APlanAndItsPlannedRunComeAlongUnderTheNewIds) {
  const std::string source = Measured("f.db");
  const PlanOutcome made = Plan(source, 10200, 10400, "2026-12-01T08:00:00Z");
  ASSERT_GT(made.rows.size(), 0u);
  store::Database f(source, store::OpenMode::kReadOnly);
  const auto measured = f.GetRun(1)->source_sha256;
  ASSERT_FALSE(PlansOf(source, measured).empty());
  ASSERT_EQ(PlannedRuns(source).size(), 1u);

  const std::string empty = (dir_ / "e.db").string(), other = (dir_ / "n.db").string();
  {
    store::Database n(other);  // another run and a plan of it first: every id differs from the source's
    Fill(n, {Track("b1.csv", 5.0, 30000)});
  }
  Plan(other, 30200, 30400, "2026-12-01T07:00:00Z");
  for (const auto& target : {empty, other}) {
    store::Database into(target);
    const auto first = MergeDatabase(into, source);
    EXPECT_EQ(first.runs_added, 2) << target;
    EXPECT_EQ(first.plans_added, 1) << target;
    EXPECT_EQ(first.plans_present, 0) << target;
    EXPECT_TRUE(first.tables_not_merged.empty()) << first.tables_not_merged.front();
    EXPECT_EQ(PlansOf(target, measured), PlansOf(source, measured)) << target;
    EXPECT_EQ(PlannedRuns(target).at(PlannedRuns(source).begin()->first), PlannedRuns(source).begin()->second);
    // The report's plan is the merged one, under its id here.
    const auto run = into.GetRun(*into.FindRunByHash(measured));
    const auto latest = into.LoadLatestPlan(run->id);
    ASSERT_TRUE(latest);
    EXPECT_EQ(latest->rows.size(), f.LoadLatestPlan(1)->rows.size());
    EXPECT_EQ(latest->summary_json, made.summary_json);
    const long long plans = Count(target, "plans"), rows = Count(target, "plan_rows");
    const auto again = MergeDatabase(into, source);
    EXPECT_EQ(again.runs_added + again.plans_added, 0);
    EXPECT_EQ(again.plans_present, 1);
    EXPECT_EQ(Count(target, "plans"), plans);
    EXPECT_EQ(Count(target, "plan_rows"), rows);
  }
  EXPECT_EQ(Count(other, "plans"), 2);
}

// Two field databases of one measured run, each with its own plan (and planned run): merged in
// either order, the run has both plans, each planned run points at its own, and the newest plan
// is the same one. A run already here gets the source's plans it does not hold.
TEST_F(MergePlans, PlansOfARunAlreadyHereAreAddedOnceInEitherOrder) {
  const std::string a = Measured("a.db"), b = Measured("b.db");
  Plan(a, 10200, 10400, "2026-12-01T08:00:00Z");
  const PlanOutcome newer = Plan(b, 10500, 10700, "2026-12-02T08:00:00Z");
  const std::string ab = (dir_ / "ab.db").string(), ba = (dir_ / "ba.db").string();
  const std::string measured = store::Database(a, store::OpenMode::kReadOnly).GetRun(1)->source_sha256;
  for (const auto& [target, first, second] : {std::tuple{ab, a, b}, std::tuple{ba, b, a}}) {
    store::Database into(target);
    EXPECT_EQ(MergeDatabase(into, first).plans_added, 1);
    const auto present = MergeDatabase(into, second);  // the measured run is here already
    EXPECT_EQ(present.runs_present, 1);
    EXPECT_EQ(present.runs_added, 1);  // the other planned run
    EXPECT_EQ(present.plans_added, 1);
    for (const auto& source : {first, second}) {
      const auto again = MergeDatabase(into, source);
      EXPECT_EQ(again.runs_added + again.plans_added, 0);
      EXPECT_EQ(again.plans_present, 1);
    }
    const auto latest = into.LoadLatestPlan(*into.FindRunByHash(measured));
    ASSERT_TRUE(latest) << target;
    EXPECT_EQ(latest->summary_json, newer.summary_json) << target;
  }
  EXPECT_EQ(PlansOf(ab, measured).size(), 2u);
  EXPECT_EQ(PlansOf(ab, measured), PlansOf(ba, measured));
  auto planned = PlannedRuns(a);
  planned.merge(PlannedRuns(b));
  ASSERT_EQ(planned.size(), 2u);
  EXPECT_EQ(PlannedRuns(ab), planned);
  EXPECT_EQ(PlannedRuns(ba), planned);
}

// Two equal plans of one run in one source (the same plan made twice in a second) stay two: a
// plan here stands for one source plan only.
TEST_F(MergePlans, EqualPlansOfOneSourceStayTwo) {
  const std::string a = Measured("a.db"), n = (dir_ / "n.db").string();
  Plan(a, 10200, 10400, "2026-12-01T08:00:00Z");
  {
    SQLite::Database raw(a, SQLite::OPEN_READWRITE);
    raw.exec("INSERT INTO plans (run_id, created_at, tool_version, from_m, to_m, objective, feasible, inputs_json, "
             "summary_json) SELECT run_id, created_at, tool_version, from_m, to_m, objective, feasible, inputs_json, "
             "summary_json FROM plans WHERE id = 1");
    raw.exec("INSERT INTO plan_rows SELECT last_insert_rowid(), plane, rail, chainage_m, adjustment_mm FROM plan_rows "
             "WHERE plan_id = 1");
  }
  store::Database into(n);
  EXPECT_EQ(MergeDatabase(into, a).plans_added, 2);
  const auto again = MergeDatabase(into, a);
  EXPECT_EQ(again.plans_added, 0);
  EXPECT_EQ(again.plans_present, 2);
  EXPECT_EQ(Count(n, "plan_rows"), Count(a, "plan_rows"));
}

// Gives run `from` the id `to`, with every column that refers to runs (foreign keys off): a
// source whose planned run has a lower id than its measured run.
void MoveRun(const std::string& path, long long from, long long to) {
  SQLite::Database db(path, SQLite::OPEN_READWRITE);
  db.exec("PRAGMA foreign_keys = OFF");
  std::vector<std::string> tables;
  SQLite::Statement t(db, "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'");
  while (t.executeStep()) tables.push_back(t.getColumn(0).getString());
  for (const auto& table : tables) {
    SQLite::Statement fk(db, "PRAGMA foreign_key_list(\"" + table + "\")");
    std::vector<std::string> columns;
    while (fk.executeStep())
      if (fk.getColumn(2).getString() == "runs") columns.push_back(fk.getColumn(3).getString());
    for (const auto& c : columns)
      db.exec(fmt::format("UPDATE \"{}\" SET \"{}\" = {} WHERE \"{}\" = {}", table, c, to, c, from));
  }
  db.exec(fmt::format("UPDATE runs SET id = {} WHERE id = {}", to, from));
}

// A planned run gets its marks wherever the ids lie: stored before its measured run, or merged
// earlier without its plan (plan_id NULL, no plans); one planned from a run the source does not
// hold is refused with nothing merged.
TEST_F(MergePlans, APlannedRunGetsItsPlanWhereverItsIdsLie) {
  const std::string a = Measured("a.db");
  Plan(a, 10200, 10400, "2026-12-01T08:00:00Z");
  const std::string swapped = (dir_ / "swapped.db").string(), without = (dir_ / "without.db").string(),
                    dangling = (dir_ / "dangling.db").string();
  for (const auto& copy : {swapped, without, dangling}) fs::copy_file(a, copy);
  MoveRun(swapped, 1, 3);  // the measured run after its planned run 2
  {
    SQLite::Database raw(without, SQLite::OPEN_READWRITE);
    raw.exec("UPDATE runs SET plan_id = NULL");
    raw.exec("DELETE FROM plans");
  }
  {
    SQLite::Database raw(dangling, SQLite::OPEN_READWRITE);
    raw.exec("UPDATE runs SET planned_from_run = 9 WHERE planned_from_run IS NOT NULL");
  }
  const auto planned = PlannedRuns(a);
  ASSERT_EQ(planned.size(), 1u);
  const std::string n1 = (dir_ / "n1.db").string(), n2 = (dir_ / "n2.db").string();
  {
    store::Database into(n1);
    EXPECT_EQ(MergeDatabase(into, swapped).runs_added, 2);
  }
  EXPECT_EQ(PlannedRuns(n1), planned);
  store::Database into(n2);
  EXPECT_EQ(MergeDatabase(into, without).plans_added, 0);
  EXPECT_NE(PlannedRuns(n2).begin()->second.find(": no plan 0"), std::string::npos);  // as an earlier merge left it
  const auto now = MergeDatabase(into, a);
  EXPECT_EQ(now.runs_present, 2);
  EXPECT_EQ(now.plans_added, 1);
  EXPECT_EQ(PlannedRuns(n2), planned);
  // Refused: nothing of it merged (its runs and plan would be new in a database of another run).
  const std::string n3 = (dir_ / "n3.db").string();
  store::Database other(n3);
  Fill(other, {Track("b1.csv", 5.0, 30000)});
  try {
    MergeDatabase(other, dangling);
    ADD_FAILURE() << "merged a run planned from a run its source does not hold";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run 2 is planned from run 9, which it does not hold"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(Count(n3, "runs"), 1);
  EXPECT_EQ(Count(n3, "plans"), 0);
}

}  // namespace
}  // namespace trackwave::app
