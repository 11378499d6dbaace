#include "entropy_explorer/core/planning/plan_result.h"

namespace entropy_explorer::planning {

const char* ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kStartBlocked:
      return "start blocked";
    case PlanStatus::kGoalBlocked:
      return "goal blocked";
    case PlanStatus::kStartOutside:
      return "start outside the grid";
    case PlanStatus::kGoalOutside:
      return "goal outside the grid";
    case PlanStatus::kNoPath:
      return "no path";
    case PlanStatus::kIterationLimit:
      return "iteration limit";
  }
  return "unknown status";
}

}  // namespace entropy_explorer::planning
