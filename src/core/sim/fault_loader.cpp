#include "entropy_explorer/core/sim/fault_loader.h"
#include "entropy_explorer/core/common/yaml_node.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::sim {
namespace {

// The keys of one kind: those an entry must have, and those it may have.
struct KindSpec {
  FaultKind kind;
  const char* name;
  std::vector<std::string> required;
  std::vector<std::string> optional;
};

const std::vector<KindSpec>& Kinds() {
  static const std::vector<KindSpec> kinds = {
      {FaultKind::kKidnap, "kidnap", {"at_s", "to"}, {}},
      {FaultKind::kBeaconBlackout, "beacon_blackout", {"from_s", "to_s"}, {}},
      {FaultKind::kLidarDropout, "lidar_dropout", {"from_s", "to_s", "fraction"}, {}},
      {FaultKind::kOdometryBias, "odometry_bias", {"from_s", "to_s"}, {"scale", "offset_mps"}},
      {FaultKind::kBeamNoise, "beam_noise", {"from_s", "to_s", "std_m"}, {}},
  };
  return kinds;
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// Collects messages "<label>:<line>: <entry>: <reason>"; remembers the line of every entry it
// has seen, so that the semantic checks (which know no lines) can be placed too.
class Reporter {
 public:
  explicit Reporter(std::string label) : label_(std::move(label)) {}

  void See(const std::string& entry, const YAML::Node& n) {
    if (n.Mark().line >= 0) lines_[entry] = n.Mark().line + 1;
  }
  void Error(const std::string& entry, const YAML::Node& n, const std::string& reason) {
    See(entry, n);
    Add(entry + ": " + reason);
  }
  // `message` is "<entry>: <reason>".
  void Add(const std::string& message) {
    const std::string entry = message.substr(0, message.find(": "));
    const auto it = lines_.find(entry);
    std::string where = label_;
    if (it != lines_.end()) where += ":" + std::to_string(it->second);
    errors_.push_back(where + ": " + message);
  }
  const ValidationErrors& errors() const { return errors_; }

 private:
  std::string label_;
  std::map<std::string, int> lines_;
  ValidationErrors errors_;
};

std::optional<double> Number(const YAML::Node& n, const std::string& entry, Reporter* r) {
  r->See(entry, n);
  if (!n.IsScalar()) {
    r->Error(entry, n, std::string("expected a number, got ") + YamlTypeName(n));
    return std::nullopt;
  }
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    r->Error(entry, n, "expected a number, got '" + n.Scalar() + "'");
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    r->Error(entry, n, "'" + n.Scalar() + "' is not a finite number");
    return std::nullopt;
  }
  return v;
}

std::optional<Vec2> Pair(const YAML::Node& n, const std::string& entry, Reporter* r) {
  r->See(entry, n);
  if (!n.IsSequence() || n.size() != 2) {
    const std::string got =
        n.IsSequence() ? "a list of " + std::to_string(n.size()) + " elements" : YamlTypeName(n);
    r->Error(entry, n, "expected a pair [x, y], got " + got);
    return std::nullopt;
  }
  const auto x = Number(n[0], entry + "[0]", r);
  const auto y = Number(n[1], entry + "[1]", r);
  if (!x || !y) return std::nullopt;
  return Vec2(*x, *y);
}

const KindSpec* FindKind(const YAML::Node& entry_node, const std::string& entry, Reporter* r) {
  const YAML::Node kind = entry_node["kind"];
  if (!kind) {
    r->Error(entry + ".kind", entry_node, "missing (every fault needs a kind)");
    return nullptr;
  }
  std::vector<std::string> names;
  for (const KindSpec& k : Kinds()) names.push_back(k.name);
  if (!kind.IsScalar()) {
    r->Error(entry + ".kind", kind,
             std::string("expected one of ") + Join(names) + ", got " + YamlTypeName(kind));
    return nullptr;
  }
  for (const KindSpec& k : Kinds()) {
    if (kind.Scalar() == k.name) return &k;
  }
  r->Error(entry + ".kind", kind,
           "unknown kind '" + kind.Scalar() + "' (expected one of " + Join(names) + ")");
  return nullptr;
}

// Reports keys the kind does not know and required keys that are absent; true when neither.
bool CheckKeys(const YAML::Node& n, const std::string& entry, const KindSpec& spec, Reporter* r) {
  bool ok = true;
  std::vector<std::string> allowed = {"kind"};
  allowed.insert(allowed.end(), spec.required.begin(), spec.required.end());
  allowed.insert(allowed.end(), spec.optional.begin(), spec.optional.end());
  for (const auto& kv : n) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      r->Error(entry + "." + key, kv.first,
               std::string("unknown key for ") + spec.name + " (expected " + Join(allowed) + ")");
      ok = false;
    }
  }
  for (const std::string& key : spec.required) {
    if (!n[key]) {
      r->Error(entry + "." + key, n,
               std::string("missing (") + spec.name + " needs " + Join(spec.required) + ")");
      ok = false;
    }
  }
  if (spec.kind == FaultKind::kOdometryBias && !n["scale"] && !n["offset_mps"]) {
    r->Error(entry + ".scale", n, "missing: odometry_bias needs scale, offset_mps or both");
    ok = false;
  }
  return ok;
}

// One entry of the list; nullopt when it has any problem (already reported).
std::optional<Fault> ParseEntry(const YAML::Node& n, const std::string& entry, Reporter* r) {
  r->See(entry, n);
  if (!n.IsMap()) {
    r->Error(entry, n, std::string("expected a map {kind: ..., ...}, got ") + YamlTypeName(n));
    return std::nullopt;
  }
  const KindSpec* spec = FindKind(n, entry, r);
  if (!spec || !CheckKeys(n, entry, *spec, r)) return std::nullopt;
  Fault f;
  f.kind = spec->kind;
  bool ok = true;
  auto number = [&](const char* key, double* out) {
    const auto v = Number(n[key], entry + "." + key, r);
    if (v) *out = *v;
    ok = ok && v.has_value();
  };
  auto pair = [&](const char* key, Vec2* out) {
    if (!n[key]) return;
    const auto v = Pair(n[key], entry + "." + key, r);
    if (v) *out = *v;
    ok = ok && v.has_value();
  };
  if (f.kind == FaultKind::kKidnap) {
    number("at_s", &f.from_s);
    f.to_s = f.from_s;
    pair("to", &f.to);
  } else {
    number("from_s", &f.from_s);
    number("to_s", &f.to_s);
  }
  if (f.kind == FaultKind::kLidarDropout) number("fraction", &f.fraction);
  if (f.kind == FaultKind::kBeamNoise) number("std_m", &f.std_m);
  if (f.kind == FaultKind::kOdometryBias) {
    pair("scale", &f.scale);
    pair("offset_mps", &f.offset_mps);
  }
  if (!ok) return std::nullopt;
  return f;
}

}  // namespace

FaultLoadResult ParseFaults(const std::string& yaml_text, const std::string& file_label,
                            const world::World& world, double robot_radius_m) {
  FaultLoadResult result;
  Reporter r(file_label);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    result.errors.push_back(file_label + ":" + std::to_string(e.mark.line + 1) +
                            ": YAML syntax error: " + e.msg);
    return result;
  }
  if (!root.IsMap()) {
    r.Error("faults", root, std::string("expected a map with a list 'faults', got ") +
                                YamlTypeName(root));
    result.errors = r.errors();
    return result;
  }
  for (const auto& kv : root) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    if (key != "faults") r.Error(key, kv.first, "unknown key (expected faults)");
  }
  const YAML::Node list = root["faults"];
  std::vector<Fault> faults;
  bool parsed = true;
  if (!list) {
    r.Error("faults", root, "missing (a list of {kind, ...} entries; [] for none)");
    parsed = false;
  } else if (!list.IsSequence()) {
    r.Error("faults", list, std::string("expected a list of {kind, ...} entries, got ") +
                                YamlTypeName(list));
    parsed = false;
  } else {
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::optional<Fault> f = ParseEntry(list[i], "faults[" + std::to_string(i) + "]", &r);
      if (!f) {
        parsed = false;
        continue;
      }
      for (const std::string& e : ValidateFault(*f, i, world, robot_radius_m)) r.Add(e);
      faults.push_back(*f);
    }
  }
  result.errors = r.errors();
  if (parsed && result.errors.empty()) result.schedule = FaultSchedule(std::move(faults));
  return result;
}

FaultSchedule LoadFaultFile(const std::string& path, const world::World& world,
                            double robot_radius_m) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("invalid fault file " + path + ":\n  cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  FaultLoadResult r = ParseFaults(text.str(), path, world, robot_radius_m);
  ThrowIfErrors(r.errors, "invalid fault file " + path + ":");
  return *r.schedule;
}

}  // namespace entropy_explorer::sim
