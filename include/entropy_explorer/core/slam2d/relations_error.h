#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "entropy_explorer/core/slam2d/trajectory.h"

namespace entropy_explorer::slam2d {

/// Exit status of the relations_error tool.
enum RelationsErrorExit : int {
  kRelationsErrorOk = 0,
  kRelationsErrorBadArguments = 2,
  kRelationsErrorBadTrajectory = 3,
  kRelationsErrorBadRelations = 4,
  kRelationsErrorNothingMatched = 5,
};

/// The report as relations_error prints it: relations matched and skipped, then translational
/// (m) and rotational (deg) error as mean +- population std and max.
std::string FormatRelationsErrorReport(const RelationsErrorReport& report, double max_dt_s);

/// The relations_error command line, `args` without the program name: "TRAJ.tum RELATIONS
/// [--max-dt S]" (S finite and >= 0, default 0.1). Reads both files (ReadTum, ReadRelations),
/// runs EvaluateRelations and prints the report on `out`; usage and errors go to `err`.
/// Returns a RelationsErrorExit: 2 bad arguments (with the usage text), 3 trajectory unreadable
/// or a bad line, 4 relations unreadable or a bad line, 5 no relation matched (the report and
/// both files' time spans on `err`); "-h"/"--help" prints the usage on `out` and returns 0.
int RunRelationsError(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace entropy_explorer::slam2d
