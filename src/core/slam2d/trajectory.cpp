#include "entropy_explorer/core/slam2d/trajectory.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "entropy_explorer/core/metrics/results_json.h"
#include "entropy_explorer/core/metrics/summary_stats.h"
#include "entropy_explorer/core/slam2d/se2.h"

namespace entropy_explorer::slam2d {
namespace {

constexpr std::size_t kFields = 8;
using Fields = std::array<double, kFields>;
using FieldNames = std::array<const char*, kFields>;
constexpr FieldNames kTumFields = {"stamp", "x", "y", "z", "qx", "qy", "qz", "qw"};
constexpr FieldNames kRelationFields = {"time1", "time2", "x", "y", "z", "roll", "pitch", "yaw"};

std::string FieldList(const FieldNames& names) {
  std::string list;
  for (const char* name : names) list += (list.empty() ? "" : " ") + std::string(name);
  return list;
}

// Parses one whole token as a finite double; otherwise says what is wrong with it.
bool ParseField(const std::string& token, std::size_t index, const FieldNames& names, double* value,
                std::string* problem) {
  const std::string field = "field " + std::to_string(index + 1) + " (" + names[index] + ")";
  char* end = nullptr;
  *value = std::strtod(token.c_str(), &end);
  if (end == token.c_str() || *end != '\0') {
    *problem = field + " is not a number: '" + token + "'";
    return false;
  }
  if (!std::isfinite(*value)) {
    *problem = field + " is not finite: '" + token + "'";
    return false;
  }
  return true;
}

// Splits a data line into exactly kFields finite numbers; otherwise says what is wrong.
bool ParseLine(const std::string& line, const FieldNames& names, Fields* values,
               std::string* problem) {
  std::istringstream in(line);
  std::vector<std::string> tokens;
  for (std::string token; in >> token;) tokens.push_back(token);
  if (tokens.size() != kFields) {
    *problem = "expected " + std::to_string(kFields) + " fields (" + FieldList(names) + "), got " +
               std::to_string(tokens.size());
    return false;
  }
  for (std::size_t i = 0; i < kFields; ++i) {
    if (!ParseField(tokens[i], i, names, &(*values)[i], problem)) return false;
  }
  return true;
}

// Calls `take(values, problem)` for every data line of the file (blank and '#' lines skipped).
// Any failure, of the file or of a line (a parse problem or one `take` reports by returning
// false), ends the read with "PATH:LINE: problem" or "PATH: problem" in `error`.
bool ReadNumberLines(const std::string& path, const FieldNames& names,
                     const std::function<bool(const Fields&, std::string*)>& take,
                     std::string* error) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    *error = path + ": is a directory, not a file";
    return false;
  }
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open for reading (" + std::strerror(errno) + ")";
    return false;
  }
  std::string line;
  for (std::size_t line_number = 1; std::getline(in, line); ++line_number) {
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    Fields values{};
    std::string problem;
    if (!ParseLine(line, names, &values, &problem) || !take(values, &problem)) {
      *error = path + ":" + std::to_string(line_number) + ": " + problem;
      return false;
    }
  }
  if (in.bad()) {
    *error = path + ": read error";
    return false;
  }
  return true;
}

bool IsFinite(const StampedPose2& p) {
  return std::isfinite(p.stamp_s) && std::isfinite(p.pose.x) && std::isfinite(p.pose.y) &&
         std::isfinite(p.pose.yaw);
}

std::string FormatStamp(double stamp_s) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.6f", stamp_s);
  return text;
}

}  // namespace

bool WriteTum(const std::string& path, const std::vector<StampedPose2>& poses, std::string* error) {
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (!IsFinite(poses[i])) {
      *error = path + ": pose at index " + std::to_string(i) + " (stamp " +
               FormatStamp(poses[i].stamp_s) + ") is not finite; nothing written";
      return false;
    }
  }
  if (path.empty()) {
    *error = "trajectory path is empty";
    return false;
  }
  std::string text;
  text.reserve(poses.size() * 80);
  char line[2048];  // fits any finite double in %.9f (at most 309 integer digits)
  for (const StampedPose2& p : poses) {
    const double half_yaw = 0.5 * p.pose.yaw;
    std::snprintf(line, sizeof(line), "%.6f %.9f %.9f 0 0 0 %.9f %.9f\n", p.stamp_s, p.pose.x,
                  p.pose.y, std::sin(half_yaw), std::cos(half_yaw));
    text += line;
  }
  const std::string write_error = metrics::WriteFileAtomically(path, text);
  if (!write_error.empty()) {
    *error = write_error;
    return false;
  }
  return true;
}

bool ReadTum(const std::string& path, std::vector<StampedPose2>* poses, std::string* error) {
  poses->clear();
  const auto take = [poses](const Fields& v, std::string* problem) {
    const double qx = v[4], qy = v[5], qz = v[6], qw = v[7];
    if (qx * qx + qy * qy + qz * qz + qw * qw < 1e-12) {
      *problem = "quaternion (qx qy qz qw) is zero";
      return false;
    }
    if (!poses->empty() && v[0] < poses->back().stamp_s) {
      *problem = "stamp " + FormatStamp(v[0]) + " is before the previous pose's " +
                 FormatStamp(poses->back().stamp_s) + " (poses must be in time order)";
      return false;
    }
    const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), qw * qw + qx * qx - qy * qy - qz * qz);
    poses->push_back(StampedPose2{v[0], Pose2{v[1], v[2], NormalizeAngle(yaw)}});
    return true;
  };
  return ReadNumberLines(path, kTumFields, take, error);
}

bool ReadRelations(const std::string& path, std::vector<Relation>* relations, std::string* error) {
  relations->clear();
  const auto take = [relations](const Fields& v, std::string*) {
    relations->push_back(Relation{v[0], v[1], Pose2{v[2], v[3], NormalizeAngle(v[7])}});
    return true;
  };
  return ReadNumberLines(path, kRelationFields, take, error);
}

const StampedPose2* NearestPose(const std::vector<StampedPose2>& trajectory, double stamp_s,
                                double max_dt_s) {
  const auto after =
      std::lower_bound(trajectory.begin(), trajectory.end(), stamp_s,
                       [](const StampedPose2& p, double stamp) { return p.stamp_s < stamp; });
  const StampedPose2* best = nullptr;
  if (after != trajectory.begin()) best = &*std::prev(after);
  if (after != trajectory.end() &&
      (best == nullptr || after->stamp_s - stamp_s < stamp_s - best->stamp_s)) {
    best = &*after;
  }
  if (best == nullptr || !(std::abs(best->stamp_s - stamp_s) <= max_dt_s)) return nullptr;
  return best;
}

RelationError RelativePoseError(const Pose2& reference, const Pose2& estimated) {
  const Pose2 e = Between(reference, estimated);
  return RelationError{std::hypot(e.x, e.y), std::abs(NormalizeAngle(e.yaw))};
}

RelationsErrorReport EvaluateRelations(const std::vector<StampedPose2>& trajectory,
                                       const std::vector<Relation>& relations, double max_dt_s) {
  const auto by_stamp = [](const StampedPose2& a, const StampedPose2& b) {
    return a.stamp_s < b.stamp_s;
  };
  std::vector<StampedPose2> sorted_copy;
  const std::vector<StampedPose2>* sorted = &trajectory;
  if (!std::is_sorted(trajectory.begin(), trajectory.end(), by_stamp)) {
    sorted_copy = trajectory;
    std::stable_sort(sorted_copy.begin(), sorted_copy.end(), by_stamp);
    sorted = &sorted_copy;
  }

  RelationsErrorReport report;
  std::vector<double> trans_m, rot_deg;
  for (const Relation& r : relations) {
    const StampedPose2* p1 = NearestPose(*sorted, r.t1_s, max_dt_s);
    const StampedPose2* p2 = NearestPose(*sorted, r.t2_s, max_dt_s);
    if (p1 == nullptr || p2 == nullptr) {
      ++report.skipped;
      continue;
    }
    const RelationError e = RelativePoseError(r.delta, Between(p1->pose, p2->pose));
    trans_m.push_back(e.trans_m);
    rot_deg.push_back(e.rot_rad * 180.0 / M_PI);
  }
  report.matched = trans_m.size();
  if (report.matched == 0) return report;
  const metrics::SummaryStats t = metrics::Summarize(trans_m);
  const metrics::SummaryStats r = metrics::Summarize(rot_deg);
  report.trans_mean_m = t.mean;
  report.trans_std_m = t.stddev;
  report.trans_max_m = t.max;
  report.rot_mean_deg = r.mean;
  report.rot_std_deg = r.stddev;
  report.rot_max_deg = r.max;
  return report;
}

}  // namespace entropy_explorer::slam2d
