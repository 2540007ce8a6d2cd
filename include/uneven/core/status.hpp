#pragma once
/// Planning outcomes: algorithm results are statuses, never exceptions (STYLE.md "Errors").
#include <string>

namespace uneven {

/// The `status` column of the benchmark (CONTRACT.md section 8).
enum class PlanStatus {
  kOk,
  kInvalidStart,
  kInvalidGoal,
  kNoPath,
  kNotConverged,
  kInfeasible,
  kTrackingDiverged,
  kTimeout,
  kError,
};

/// Every status, in the order of the enum (summary columns, enum tables).
constexpr PlanStatus kAllStatuses[] = {PlanStatus::kOk,
                                       PlanStatus::kInvalidStart,
                                       PlanStatus::kInvalidGoal,
                                       PlanStatus::kNoPath,
                                       PlanStatus::kNotConverged,
                                       PlanStatus::kInfeasible,
                                       PlanStatus::kTrackingDiverged,
                                       PlanStatus::kTimeout,
                                       PlanStatus::kError};

inline const char* status_name(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kInvalidStart:
      return "invalid_start";
    case PlanStatus::kInvalidGoal:
      return "invalid_goal";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kNotConverged:
      return "not_converged";
    case PlanStatus::kInfeasible:
      return "infeasible";
    case PlanStatus::kTrackingDiverged:
      return "tracking_diverged";
    case PlanStatus::kTimeout:
      return "timeout";
    case PlanStatus::kError:
      return "error";
  }
  return "error";
}

}  // namespace uneven
