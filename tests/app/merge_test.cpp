// SPDX-License-Identifier: GPL-3.0-or-later
// Merging per-line databases into one.
#include <SQLiteCpp/SQLiteCpp.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "trackwave/app/analyse.hpp"
#include "trackwave/app/ingest.hpp"
#include "trackwave/app/merge.hpp"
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

}  // namespace
}  // namespace trackwave::app
