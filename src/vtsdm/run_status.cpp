// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/vtsdm/run_status.hpp"

namespace trackwave::vtsdm {

const char* ToString(RunStatus s) {
  switch (s) {
    case RunStatus::kOk: return "ok";
    case RunStatus::kOutsideModel: return "outside_model";
    case RunStatus::kNotConverged: break;
  }
  return "not_converged";
}

std::optional<RunStatus> ParseRunStatus(std::string_view text) {
  for (RunStatus s : kRunStatuses)
    if (text == ToString(s)) return s;
  return std::nullopt;
}

}  // namespace trackwave::vtsdm
