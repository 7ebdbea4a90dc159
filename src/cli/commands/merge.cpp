// SPDX-License-Identifier: GPL-3.0-or-later
// trackwave merge --into DB DB...: combine per-line databases.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "commands/commands.hpp"
#include "trackwave/app/item_policy.hpp"
#include "present/format.hpp"
#include "trackwave/app/lock.hpp"
#include "trackwave/app/merge.hpp"
#include "options/paths.hpp"
#include "trackwave/store/database.hpp"

namespace trackwave::cli {

namespace {

// The target and every source are different files, whatever their names (links, "./", "..").
void RefuseAliases(const std::string& target, const std::vector<std::string>& sources) {
  std::vector<std::pair<std::string, std::string>> seen{{ResolvedPathFor("--into", target), "--into " + target}};
  for (const auto& source : sources) {
    const std::string real = ResolvedPathFor("merge", source);
    for (const auto& [other, named] : seen)
      if (real == other)
        throw UsageError(fmt::format("merge: {} and {} are one database ({}): give each database once, and not "
                                     "the one merged into", named, source, real));
    seen.emplace_back(real, source);
  }
}

const CommandSpec kSpec{"merge", "copy the runs of other databases into one (runs keep their hashes: no duplicates)",
                        "trackwave merge --into DB DB... [--format table|json]",
                        "trackwave merge --into network.db line_a.db line_b.db"};

}  // namespace

MergeOptions ParseMerge(const std::vector<std::string>& args, Context& ctx) {
  po::options_description opts("Options");
  opts.add_options()("into", po::value<std::string>()->required(), "database merged into (created if absent)")(
      "sources", po::value<std::vector<std::string>>(), "databases to merge");
  present::AddFormatOption(opts, present::Summary());
  po::positional_options_description pos;
  pos.add("sources", -1);
  auto vm = ParseArgs(kSpec, args, opts, &pos, ctx);
  MergeOptions o;
  o.format = present::FormatFromArgs(vm, present::Summary());
  // Positional: "--sources is required" would name an option nobody types.
  if (!vm.count("sources")) throw UsageError("merge: give the databases to merge after --into DB: trackwave merge --into DB DB...");
  o.into = vm["into"].as<std::string>();
  o.sources = vm["sources"].as<std::vector<std::string>>();
  return o;
}

int RunMerge(const std::vector<std::string>& args, Context& ctx) {
  const MergeOptions o = ParseMerge(args, ctx);
  const std::string& target = o.into;
  const std::vector<std::string>& sources = o.sources;
  // Every source checked before the target is locked or opened: a missing or foreign source leaves no
  // new database behind, and nothing merged.
  RefuseAliases(target, sources);
  for (const auto& source : sources) app::CheckMergeSource(source, target);
  std::string holder;
  auto lock = app::BatchLock::TryAcquire(target, &holder, "merge");
  if (!lock) {
    ctx.err << fmt::format("trackwave: {} is locked by {}; merge when it has finished\n", target,
                           app::BatchLock::DescribeHolder(target, holder));
    return 3;
  }
  // A target this command created is removed again if a merge fails (each merge is one
  // transaction: an existing target keeps what was merged before the failure).
  store::CreatingDatabase opened(target);
  store::Database& db = opened.db();
  nlohmann::json report = nlohmann::json::array();
  int failures = 0;
  for (const auto& source : sources) {
    store::MergeCounts n;
    try {
      n = app::MergeDatabase(db, source);  // one transaction: all of the source or nothing
    } catch (const std::exception& e) {
      // A source that fails is reported and skipped; the others are merged (app::IsItemError).
      if (!app::IsItemError(e)) throw;
      ++failures;
      ctx.err << fmt::format("trackwave: error: {}: {}\n", source, e.what());
      report.push_back({{"source", source}, {"error", e.what()}});
      continue;
    }
    report.push_back({{"source", source}, {"runs_added", n.runs_added}, {"runs_present", n.runs_present},
                      {"threshold_tables_added", n.threshold_tables_added},
                      {"limit_tables_added", n.limit_tables_added},
                      {"response_scorings_added", n.response_scorings_added}, {"plans_added", n.plans_added},
                      {"plans_present", n.plans_present}, {"tables_not_merged", n.tables_not_merged}});
    if (o.format == present::Format::kTable)
      ctx.out << fmt::format("{}: {} runs added, {} already present; {} threshold and {} limit tables added; {} "
                             "response scorings added\n",
                             source, n.runs_added, n.runs_present, n.threshold_tables_added, n.limit_tables_added,
                             n.response_scorings_added);
    // A line of its own, for a source with plans (the line above stays as it was).
    if (o.format == present::Format::kTable && n.plans_added + n.plans_present > 0)
      ctx.out << fmt::format("{}: {} plans added, {} already present\n", source, n.plans_added, n.plans_present);
    for (const auto& t : n.tables_not_merged)
      ctx.err << fmt::format("trackwave: warning: {}: table {} not merged (this trackwave cannot place its rows)\n",
                             source, t);
  }
  if (failures < static_cast<int>(sources.size())) opened.Keep();
  if (o.format == present::Format::kJson) ctx.out << nlohmann::json{{"database", db.path()}, {"sources", report}}.dump(2) << "\n";
  return failures ? 1 : 0;
}

}  // namespace trackwave::cli
