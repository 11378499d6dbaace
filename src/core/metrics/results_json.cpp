#include "entropy_explorer/core/metrics/results_json.h"

#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <locale>
#include <sstream>
#include <utility>
#include <vector>

namespace entropy_explorer::metrics {
namespace {

using Members = std::vector<std::pair<std::string, std::string>>;

std::string Inline(const Members& members) {
  std::string out = "{";
  for (std::size_t i = 0; i < members.size(); ++i) {
    if (i > 0) out += ", ";
    out += JsonString(members[i].first) + ": " + members[i].second;
  }
  return out + "}";
}

template <typename T>
std::string Integer(T value) {
  return std::to_string(value);
}

std::string Optional(const std::optional<double>& value) {
  return value ? JsonNumber(*value) : "null";
}

std::string MeanStd(const SummaryStats& s) {
  return Inline({{"mean", JsonNumber(s.mean)}, {"std", JsonNumber(s.stddev)}});
}

// [{"kind", "start_s", "end_s", "max_error_m", "recovered_after_s"}, ...] on one line.
std::string Faults(const std::vector<FaultRecovery>& faults) {
  std::string out = "[";
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const FaultRecovery& f = faults[i];
    if (i > 0) out += ", ";
    out += Inline({{"kind", JsonString(f.fault.kind)},
                   {"start_s", JsonNumber(f.fault.start_s)},
                   {"end_s", JsonNumber(f.fault.end_s)},
                   {"max_error_m", JsonNumber(f.max_error_m)},
                   {"recovered_after_s", Optional(f.recovered_after_s)}});
  }
  return out + "]";
}

std::string Errors(const ErrorSummary& e, std::int64_t split_step) {
  if (e.all.count == 0) return "null";
  const std::string n = std::to_string(split_step);
  return Inline({{"samples", Integer(e.all.count)},
                 {"mean", JsonNumber(e.all.mean)},
                 {"rmse", JsonNumber(e.all.rmse)},
                 {"max", JsonNumber(e.all.max)},
                 {"first_" + n + "_steps", MeanStd(e.first)},
                 {"after_" + n + "_steps", MeanStd(e.after)}});
}

}  // namespace

std::string JsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  std::string text;
  for (int precision = 15; precision <= 17; ++precision) {
    std::ostringstream os;
    os.imbue(std::locale::classic());
    os << std::setprecision(precision) << value;
    text = os.str();
    std::istringstream is(text);
    is.imbue(std::locale::classic());
    double back = 0.0;
    // Overflow (a rounded-up DBL_MAX) fails the read: take more digits.
    if ((is >> back) && back == value) break;
  }
  return text;
}

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (u < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", u);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string WriteFileAtomically(const std::string& path, const std::string& text) {
  if (path.empty()) return "results path is empty";
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return "cannot open '" + tmp + "' for writing: " + std::strerror(errno);
    out << text;
    out.flush();
    if (!out) return "cannot write '" + tmp + "': " + std::strerror(errno);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    return "cannot rename '" + tmp + "' to '" + path + "': " + reason;
  }
  return "";
}

std::string ResultsJson(const RunSummary& s, const ResultsJsonOptions& options) {
  Members top;
  top.emplace_back("world", JsonString(s.world));
  top.emplace_back("seed", Integer(s.seed));
  top.emplace_back("sim_time_s", JsonNumber(s.sim_time_s));
  if (options.include_wall_clock) {
    top.emplace_back("wall_time_s", JsonNumber(s.wall_time_s));
    top.emplace_back("real_time_factor", JsonNumber(s.real_time_factor));
  }
  top.emplace_back("steps", Integer(s.steps));
  top.emplace_back("stop_reason", s.stop_reason ? JsonString(*s.stop_reason) : "null");
  top.emplace_back("reachable_frontier_cells_at_stop",
                   s.reachable_frontier_cells_at_stop
                       ? Integer(*s.reachable_frontier_cells_at_stop)
                       : "null");
  top.emplace_back("goals_blacklisted",
                   s.goals_blacklisted ? Integer(*s.goals_blacklisted) : "null");
  top.emplace_back("coverage", JsonNumber(s.coverage));
  Members times, lengths;
  for (const CoverageMilestone& m : s.coverage_milestones) {
    times.emplace_back(JsonNumber(m.threshold), Optional(m.time_s));
    lengths.emplace_back(JsonNumber(m.threshold), Optional(m.path_length_m));
  }
  top.emplace_back("time_to_coverage_s", Inline(times));
  top.emplace_back("path_length_to_coverage_m", Inline(lengths));
  top.emplace_back("path_length_m", JsonNumber(s.path_length_m));
  top.emplace_back("normalized_entropy", Inline({{"start", JsonNumber(s.entropy_start)},
                                                 {"final", JsonNumber(s.entropy_final)}}));
  top.emplace_back("localization_error_m", Errors(s.localization, s.split_step));
  top.emplace_back("odometry_error_m", Errors(s.odometry, s.split_step));
  top.emplace_back("beacons", Inline({{"true", Integer(s.beacons.true_count)},
                                      {"mapped", Integer(s.beacons.mapped_count)},
                                      {"mse_m2", JsonNumber(s.beacons.mse_m2)},
                                      {"missed", Integer(s.beacons.missed)},
                                      {"spurious", Integer(s.beacons.spurious)}}));
  top.emplace_back("collisions", s.collisions ? Integer(*s.collisions) : "null");
  top.emplace_back("cross_track_error_m",
                   Inline({{"samples", Integer(s.cross_track_error_m.count)},
                           {"mean", JsonNumber(s.cross_track_error_m.mean)},
                           {"median", JsonNumber(s.cross_track_error_m.median)},
                           {"p95", JsonNumber(s.cross_track_error_m.p95)}}));
  if (options.include_wall_clock) {
    top.emplace_back("planning_time_ms", Inline({{"count", Integer(s.planning_time_ms.count)},
                                                 {"mean", JsonNumber(s.planning_time_ms.mean)},
                                                 {"max", JsonNumber(s.planning_time_ms.max)}}));
  }
  if (!s.faults.empty()) top.emplace_back("faults", Faults(s.faults));
  Members config;
  for (const auto& [key, value] : s.config) config.emplace_back(key, JsonString(value));
  top.emplace_back("config", Inline(config));

  std::string out = "{\n";
  for (std::size_t i = 0; i < top.size(); ++i) {
    out += "  " + JsonString(top[i].first) + ": " + top[i].second;
    out += i + 1 < top.size() ? ",\n" : "\n";
  }
  return out + "}\n";
}

}  // namespace entropy_explorer::metrics
