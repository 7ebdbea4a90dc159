// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The numerical status of a time-domain run (SimulationResult, ResponseSeries, a threshold
/// sweep point, a simulated segment): whether its values can be used and, if not, why. Its text
/// form is printed in JSON and tables (docs/commands.md) and must not change.
#include <optional>
#include <string_view>

namespace trackwave::vtsdm {

/// "ok"             every step converged and the run stayed inside the model's range
/// "outside_model"  a wheelset moved beyond the flange clearance relative to the track (the
///                  model has no flange contact), or the state stopped being finite:
///                  docs/model.md "Range of validity". Named first when both happen.
/// "not_converged"  a Newton iteration did not converge within NewmarkOptions::max_iterations
/// The message beside the status (SimulationResult::message) says which wheelset, when, how far.
enum class RunStatus { kOk, kOutsideModel, kNotConverged };
inline constexpr RunStatus kRunStatuses[] = {RunStatus::kOk, RunStatus::kOutsideModel, RunStatus::kNotConverged};

/// Whether the run's values can be used: only an ok run's.
constexpr bool Usable(RunStatus s) { return s == RunStatus::kOk; }

/// "ok", "outside_model", "not_converged".
const char* ToString(RunStatus s);
/// The inverse of ToString; nullopt for any other text (the caller says where the text came from).
std::optional<RunStatus> ParseRunStatus(std::string_view text);

}  // namespace trackwave::vtsdm
