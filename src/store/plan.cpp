// SPDX-License-Identifier: GPL-3.0-or-later
// Database: fastener-adjustment plans and their rows (db/026_plans.sql).
#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/format.h>

#include "savepoint.hpp"
#include "sqlite_error.hpp"
#include "trackwave/core/version.hpp"
#include "trackwave/store/database.hpp"

namespace trackwave::store {

std::string UtcNowIso8601();

std::string PlannedRunSource(long long plan_id, long long run_id) {
  return fmt::format("planned: plan {} of run {}", plan_id, run_id);
}

long long Database::StorePlan(const StoredPlan& plan) {
  try {
    Savepoint tx(*db_);
    SQLite::Statement ins(*db_, R"(INSERT INTO plans (run_id, created_at, tool_version, from_m, to_m, objective,
        feasible, inputs_json, summary_json) VALUES (?,?,?,?,?,?,?,?,?))");
    ins.bind(1, static_cast<int64_t>(plan.run_id));
    ins.bind(2, plan.created_at.empty() ? UtcNowIso8601() : plan.created_at);
    ins.bind(3, Version());
    ins.bind(4, plan.from_m);
    ins.bind(5, plan.to_m);
    ins.bind(6, plan.objective);
    ins.bind(7, plan.feasible ? 1 : 0);
    ins.bind(8, plan.inputs_json);
    ins.bind(9, plan.summary_json);
    ins.exec();
    const long long id = db_->getLastInsertRowid();
    SQLite::Statement row(*db_, "INSERT INTO plan_rows (plan_id, plane, rail, chainage_m, adjustment_mm) VALUES (?,?,?,?,?)");
    for (const auto& r : plan.rows) {
      row.bind(1, static_cast<int64_t>(id));
      row.bind(2, r.plane);
      row.bind(3, r.rail == 0 ? "left" : "right");
      row.bind(4, r.chainage_m);
      row.bind(5, r.adjustment_m * 1e3);
      row.exec();
      row.reset();
    }
    tx.Release();
    return id;
  } catch (const SQLite::Exception& e) {
    ThrowStorageError(path_, fmt::format("storing a plan of run {}", plan.run_id), e);
  }
}

std::optional<StoredPlan> Database::LoadLatestPlan(long long run_id) const {
  return Guarded(path_, fmt::format("reading the plan of run {}", run_id), [&]() -> std::optional<StoredPlan> {
    SQLite::Statement q(*db_, R"(SELECT id, created_at, tool_version, from_m, to_m, objective, feasible, inputs_json,
        summary_json FROM plans WHERE run_id = ? ORDER BY created_at DESC, id DESC LIMIT 1)");
    q.bind(1, static_cast<int64_t>(run_id));
    if (!q.executeStep()) return std::nullopt;
    StoredPlan p;
    p.id = q.getColumn(0).getInt64();
    p.run_id = run_id;
    p.created_at = q.getColumn(1).getString();
    p.tool_version = q.getColumn(2).getString();
    p.from_m = q.getColumn(3).getDouble();
    p.to_m = q.getColumn(4).getDouble();
    p.objective = q.getColumn(5).getString();
    p.feasible = q.getColumn(6).getInt() != 0;
    p.inputs_json = q.getColumn(7).getString();
    p.summary_json = q.getColumn(8).getString();
    SQLite::Statement r(*db_, R"(SELECT plane, rail, chainage_m, adjustment_mm FROM plan_rows WHERE plan_id = ?
        ORDER BY plane DESC, rail, chainage_m)");
    r.bind(1, static_cast<int64_t>(p.id));
    while (r.executeStep())
      p.rows.push_back({r.getColumn(0).getString(), r.getColumn(1).getString() == "left" ? 0 : 1, r.getColumn(2).getDouble(),
                        r.getColumn(3).getDouble() * 1e-3});
    return p;
  });
}

}  // namespace trackwave::store
