#include "entropy_explorer/core/slam2d/relations_error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace entropy_explorer::slam2d {
namespace {

constexpr const char* kUsage =
    "usage: rosrun entropy_explorer relations_error TRAJ.tum RELATIONS [--max-dt S]\n"
    "  Scores a trajectory against reference relations (Kuemmerle et al. 2009): for each line\n"
    "  'time1 time2 x y z roll pitch yaw' of RELATIONS, the poses of TRAJ.tum (TUM format,\n"
    "  'stamp x y z qx qy qz qw') nearest time1 and time2, their relative pose against the\n"
    "  reference, and the translational (m) and rotational (deg) error: mean +- population std\n"
    "  and max over the matched relations.\n"
    "options:\n"
    "  --max-dt S   a relation is skipped unless both times have a pose within S s (default 0.1)\n"
    "  -h, --help   this text\n"
    "exit status: 0 ok, 2 bad arguments, 3 trajectory unreadable or a bad line, 4 relations\n"
    "  unreadable or a bad line, 5 no relation matched\n";

struct Arguments {
  std::string trajectory_path;
  std::string relations_path;
  double max_dt_s = 0.1;
  bool help = false;
};

// Fills `parsed` from the command line; false with the reason in `problem` otherwise.
bool ParseArguments(const std::vector<std::string>& args, Arguments* parsed, std::string* problem) {
  std::vector<std::string> positional;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "-h" || arg == "--help") {
      parsed->help = true;
      return true;
    }
    if (arg == "--max-dt") {
      if (i + 1 >= args.size()) {
        *problem = "--max-dt needs a value";
        return false;
      }
      const std::string& value = args[++i];
      char* end = nullptr;
      parsed->max_dt_s = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !std::isfinite(parsed->max_dt_s) ||
          parsed->max_dt_s < 0.0) {
        *problem = "--max-dt needs a finite number >= 0 (seconds), got '" + value + "'";
        return false;
      }
    } else if (arg.size() > 1 && arg[0] == '-') {
      *problem = "unknown option " + arg;
      return false;
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 2) {
    *problem = "expected TRAJ.tum and RELATIONS, got " + std::to_string(positional.size()) +
               " file argument(s)";
    return false;
  }
  parsed->trajectory_path = positional[0];
  parsed->relations_path = positional[1];
  return true;
}

std::string Span(double first_s, double last_s) {
  char text[96];
  std::snprintf(text, sizeof(text), "[%.6f, %.6f] s", first_s, last_s);
  return text;
}

// Why nothing matched, for the user who passed a trajectory in another clock (sim time, a
// different log): the two time spans side by side.
std::string NothingMatchedReason(const std::vector<StampedPose2>& trajectory,
                                 const std::vector<Relation>& relations, double max_dt_s) {
  std::string reason = "relations_error: no relation matched: ";
  if (relations.empty()) return reason + "the relations file has no relations\n";
  if (trajectory.empty()) return reason + "the trajectory has no poses\n";
  double first = relations.front().t1_s, last = first;
  for (const Relation& r : relations) {
    first = std::min({first, r.t1_s, r.t2_s});
    last = std::max({last, r.t1_s, r.t2_s});
  }
  char dt[32];
  std::snprintf(dt, sizeof(dt), "%g", max_dt_s);
  return reason + "no pose within " + dt + " s of both times of any relation; the trajectory (" +
         std::to_string(trajectory.size()) + " poses) spans " +
         Span(trajectory.front().stamp_s, trajectory.back().stamp_s) + ", the relations span " +
         Span(first, last) + "\n";
}

}  // namespace

std::string FormatRelationsErrorReport(const RelationsErrorReport& report, double max_dt_s) {
  char text[512];
  std::snprintf(text, sizeof(text),
                "relations: %zu matched, %zu skipped (no pose within %g s)\n"
                "translational error: %.4f +- %.4f m (max %.4f m)\n"
                "rotational error: %.4f +- %.4f deg (max %.4f deg)\n"
                "(mean +- population std over the matched relations)\n",
                report.matched, report.skipped, max_dt_s, report.trans_mean_m, report.trans_std_m,
                report.trans_max_m, report.rot_mean_deg, report.rot_std_deg, report.rot_max_deg);
  return text;
}

int RunRelationsError(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  Arguments parsed;
  std::string problem;
  if (!ParseArguments(args, &parsed, &problem)) {
    err << "relations_error: " << problem << "\n" << kUsage;
    return kRelationsErrorBadArguments;
  }
  if (parsed.help) {
    out << kUsage;
    return kRelationsErrorOk;
  }
  std::vector<StampedPose2> trajectory;
  if (!ReadTum(parsed.trajectory_path, &trajectory, &problem)) {
    err << "relations_error: trajectory: " << problem << "\n";
    return kRelationsErrorBadTrajectory;
  }
  std::vector<Relation> relations;
  if (!ReadRelations(parsed.relations_path, &relations, &problem)) {
    err << "relations_error: relations: " << problem << "\n";
    return kRelationsErrorBadRelations;
  }
  const RelationsErrorReport report = EvaluateRelations(trajectory, relations, parsed.max_dt_s);
  if (report.matched == 0) {
    err << FormatRelationsErrorReport(report, parsed.max_dt_s)
        << NothingMatchedReason(trajectory, relations, parsed.max_dt_s);
    return kRelationsErrorNothingMatched;
  }
  out << FormatRelationsErrorReport(report, parsed.max_dt_s);
  return kRelationsErrorOk;
}

}  // namespace entropy_explorer::slam2d
