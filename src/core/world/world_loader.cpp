#include "entropy_explorer/core/world/world_loader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <utility>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/common/validation.h"
#include "entropy_explorer/core/common/yaml_node.h"
#include "entropy_explorer/core/world/world_generator.h"
#include "entropy_explorer/core/world/world_raster.h"

namespace entropy_explorer::world {
namespace {

namespace fs = std::filesystem;

const char* const kTopLevelKeys[] = {"name",    "boundary",       "start", "obstacles",
                                     "beacons", "random_beacons", "image"};

std::string Pt(const Vec2& p) { return "(" + Num(p.x()) + ", " + Num(p.y()) + ")"; }

std::string Indexed(const std::string& base, size_t i) {
  return base + "[" + std::to_string(i) + "]";
}

bool Finite(const Vec2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

// What the validator needs to know beyond the World: where entries came from (for line numbers)
// and which entries failed to parse (so they are not reported a second time).
struct Context {
  std::string label;
  std::map<std::string, int> lines;  // entry -> 1-based line
  bool have_boundary = true;
  bool have_start = true;
  std::vector<bool> bad_obstacle;
  std::vector<bool> bad_beacon;
  ValidationErrors* errors = nullptr;

  void Add(const std::string& entry, const std::string& reason) const {
    const auto it = lines.find(entry);
    std::string where = label;
    if (it != lines.end()) where += ":" + std::to_string(it->second);
    errors->push_back(where + ": " + entry + ": " + reason);
  }
};

// Which obstacle or solid raster cell contains p, as text ("" = none).
std::string WhatContains(const World& w, const Vec2& p) {
  for (size_t i = 0; i < w.obstacles.size(); ++i) {
    if (w.obstacles[i].vertices.size() >= 3 && PointInPolygon(p, w.obstacles[i])) {
      return "inside " + Indexed("obstacles", i);
    }
  }
  if (w.raster && w.raster->info.resolution_m > 0.0) {
    const Cell c = w.raster->info.WorldToCell(p);
    if (w.raster->IsSolid(c)) {
      // Report the image pixel (row 0 = top) since that is what the author can look at.
      return "in a solid (occupied or unknown) image pixel, column " + std::to_string(c.x()) +
             " row " + std::to_string(w.raster->info.height - 1 - c.y()) + " from the top";
    }
  }
  return "";
}

bool StrictlyInside(const World& w, const Vec2& p) {
  return p.x() > w.boundary_min.x() && p.y() > w.boundary_min.y() && p.x() < w.boundary_max.x() &&
         p.y() < w.boundary_max.y();
}

std::string BoundaryText(const World& w) {
  return "[" + Pt(w.boundary_min) + ", " + Pt(w.boundary_max) + "]";
}

void ValidatePolygon(const World& w, size_t index, bool boundary_ok, const Context& ctx) {
  const std::string entry = Indexed("obstacles", index);
  const auto& v = w.obstacles[index].vertices;
  const size_t n = v.size();
  if (n < 3) {
    ctx.Add(entry, "polygon has " + std::to_string(n) + " vertices, needs at least 3");
    return;
  }
  bool finite = true;
  for (size_t j = 0; j < n; ++j) {
    if (!Finite(v[j])) {
      ctx.Add(Indexed(entry, j), "vertex " + Pt(v[j]) + " is not a finite number");
      finite = false;
    }
  }
  if (!finite) return;
  bool degenerate = false;
  for (size_t j = 0; j < n; ++j) {
    const size_t k = (j + 1) % n;
    if ((v[j] - v[k]).norm() < 1e-9) {
      ctx.Add(entry, "vertices " + std::to_string(j) + " and " + std::to_string(k) +
                         " coincide at " + Pt(v[j]) + " (zero-length edge)");
      degenerate = true;
    }
  }
  if (degenerate) return;
  // All vertices on one line (a bow tie has zero signed area too, so test collinearity).
  size_t far = 0;
  for (size_t j = 1; j < n; ++j) {
    if ((v[j] - v[0]).norm() > (v[far] - v[0]).norm()) far = j;
  }
  const Vec2 axis = v[far] - v[0];
  double off_line = 0.0;
  for (const Vec2& p : v) {
    const Vec2 d = p - v[0];
    off_line = std::max(off_line, std::abs(axis.x() * d.y() - axis.y() * d.x()));
  }
  if (off_line <= 1e-12 * std::max(1.0, axis.squaredNorm())) {
    ctx.Add(entry, "polygon has zero area (all vertices on one line)");
    return;
  }
  int reported = 0;
  for (size_t i = 0; i < n && reported < 3; ++i) {
    const Vec2& a = v[i];
    const Vec2& b = v[(i + 1) % n];
    for (size_t j = i + 1; j < n && reported < 3; ++j) {
      const Vec2& c = v[j];
      const Vec2& d = v[(j + 1) % n];
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      bool bad;
      if (adjacent) {
        // Neighbouring edges share one vertex; they are only bad when they fold back onto
        // each other (collinear and pointing in opposite directions).
        const Vec2 shared = (j == i + 1) ? b : a;
        const Vec2 e1 = (j == i + 1) ? Vec2(a - shared) : Vec2(b - shared);
        const Vec2 e2 = (j == i + 1) ? Vec2(d - shared) : Vec2(c - shared);
        const double cross = e1.x() * e2.y() - e1.y() * e2.x();
        bad = std::abs(cross) <= 1e-12 * e1.norm() * e2.norm() && e1.dot(e2) > 0.0;
      } else {
        bad = SegmentsIntersect(a, b, c, d);
      }
      if (bad) {
        ctx.Add(entry, "polygon is self-intersecting: edge " + std::to_string(i) + " " + Pt(a) +
                           "-" + Pt(b) + " meets edge " + std::to_string(j) + " " + Pt(c) + "-" +
                           Pt(d));
        ++reported;
      }
    }
  }
  if (boundary_ok) {
    const double tol = 1e-9;
    for (size_t j = 0; j < n; ++j) {
      const Vec2& p = v[j];
      if (p.x() < w.boundary_min.x() - tol || p.y() < w.boundary_min.y() - tol ||
          p.x() > w.boundary_max.x() + tol || p.y() > w.boundary_max.y() + tol) {
        ctx.Add(entry, "vertex " + std::to_string(j) + " " + Pt(p) + " lies outside the boundary " +
                           BoundaryText(w));
        break;
      }
    }
  }
}

void ValidateInto(const World& w, const WorldLoaderConfig& config, const Context& ctx) {
  for (const std::string& e : config.Validate())
    ctx.errors->push_back(ctx.label + ": loader config: " + e);

  bool boundary_ok = ctx.have_boundary;
  if (ctx.have_boundary) {
    if (!Finite(w.boundary_min)) {
      ctx.Add("boundary.min", Pt(w.boundary_min) + " is not a finite point");
      boundary_ok = false;
    }
    if (!Finite(w.boundary_max)) {
      ctx.Add("boundary.max", Pt(w.boundary_max) + " is not a finite point");
      boundary_ok = false;
    }
    if (boundary_ok) {
      const Vec2 size = w.boundary_max - w.boundary_min;
      for (int axis = 0; axis < 2; ++axis) {
        const char* name = axis == 0 ? "x" : "y";
        if (size[axis] < 0.0) {
          ctx.Add("boundary", std::string("inverted: max.") + name + " " +
                                  Num(w.boundary_max[axis]) + " is less than min." + name + " " +
                                  Num(w.boundary_min[axis]));
          boundary_ok = false;
        } else if (size[axis] == 0.0) {
          ctx.Add("boundary", std::string("empty: max.") + name + " equals min." + name + " (" +
                                  Num(w.boundary_min[axis]) + "), zero " +
                                  (axis == 0 ? "width" : "height"));
          boundary_ok = false;
        }
      }
    }
    if (boundary_ok && config.Validate().empty()) {
      const double cells = WorldGridCellCount(w, config.grid_resolution_m, config.grid_margin_m);
      if (cells > static_cast<double>(config.max_grid_cells)) {
        const Vec2 size = w.boundary_max - w.boundary_min;
        ctx.Add("boundary", "world of " + Num(size.x()) + " x " + Num(size.y()) +
                                " m needs a grid of " + Num(cells) + " cells at " +
                                Num(config.grid_resolution_m) + " m resolution with a " +
                                Num(config.grid_margin_m) + " m margin, over the budget of " +
                                std::to_string(config.max_grid_cells) + " cells");
      }
    }
  }

  if (w.raster) {
    const GridInfo& g = w.raster->info;
    if (!(std::isfinite(g.resolution_m) && g.resolution_m > 0.0)) {
      ctx.Add("image.resolution", Num(g.resolution_m) + " must be a finite number > 0");
    }
    if (!Finite(g.origin)) ctx.Add("image.origin", Pt(g.origin) + " is not a finite point");
    if (g.width <= 0 || g.height <= 0) {
      ctx.Add("image", "raster is empty (" + std::to_string(g.width) + " x " +
                           std::to_string(g.height) + " pixels)");
    } else if (w.raster->solid.size() !=
               static_cast<size_t>(g.width) * static_cast<size_t>(g.height)) {
      ctx.Add("image", "raster has " + std::to_string(w.raster->solid.size()) +
                           " cells, expected " + std::to_string(g.width) + " x " +
                           std::to_string(g.height));
    }
  }

  for (size_t i = 0; i < w.obstacles.size(); ++i) {
    if (i < ctx.bad_obstacle.size() && ctx.bad_obstacle[i]) continue;
    ValidatePolygon(w, i, boundary_ok, ctx);
  }

  auto check_point = [&](const std::string& entry, const Vec2& p, const std::string& what) {
    if (!Finite(p)) {
      ctx.Add(entry, what + " " + Pt(p) + " is not a finite point");
      return;
    }
    if (!boundary_ok) return;
    if (!StrictlyInside(w, p)) {
      ctx.Add(entry, what + " " + Pt(p) + " is outside (or on) the boundary " + BoundaryText(w));
      return;
    }
    const std::string inside = WhatContains(w, p);
    if (!inside.empty()) ctx.Add(entry, what + " " + Pt(p) + " is " + inside);
  };
  if (ctx.have_start) check_point("start", w.start, "start");
  for (size_t i = 0; i < w.beacons.size(); ++i) {
    if (i < ctx.bad_beacon.size() && ctx.bad_beacon[i]) continue;
    check_point(Indexed("beacons", i), w.beacons[i], "beacon");
  }
}

// ---- YAML parsing ---------------------------------------------------------------------------

class Parser {
 public:
  explicit Parser(Context* ctx) : ctx_(ctx) {}

  void Line(const std::string& entry, const YAML::Node& n) {
    const YAML::Mark m = n.Mark();
    if (m.line >= 0) ctx_->lines[entry] = m.line + 1;
  }
  void Error(const std::string& entry, const YAML::Node& n, const std::string& reason) {
    Line(entry, n);
    ctx_->Add(entry, reason);
  }

  std::optional<double> Number(const YAML::Node& n, const std::string& entry) {
    if (!n.IsScalar()) {
      Error(entry, n, std::string("expected a number, got ") + YamlTypeName(n));
      return std::nullopt;
    }
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      Error(entry, n, "expected a number, got '" + n.Scalar() + "'");
      return std::nullopt;
    }
    if (!std::isfinite(v)) {
      Error(entry, n, "'" + n.Scalar() + "' is not a finite number");
      return std::nullopt;
    }
    return v;
  }

  std::optional<Vec2> Point(const YAML::Node& n, const std::string& entry, bool allow_yaw = false) {
    Line(entry, n);
    const bool size_ok = n.IsSequence() && (n.size() == 2 || (allow_yaw && n.size() == 3));
    if (!size_ok) {
      std::string got = YamlTypeName(n);
      if (n.IsSequence()) got = "a list of " + std::to_string(n.size()) + " elements";
      Error(entry, n,
            std::string("expected a point [x, y]") + (allow_yaw ? " or [x, y, yaw]" : "") +
                ", got " + got);
      return std::nullopt;
    }
    const auto x = Number(n[0], entry + "[0]");
    const auto y = Number(n[1], entry + "[1]");
    if (!x || !y) return std::nullopt;
    return Vec2(*x, *y);
  }

  std::optional<long long> Integer(const YAML::Node& n, const std::string& entry) {
    if (!n.IsScalar()) {
      Error(entry, n, std::string("expected an integer, got ") + YamlTypeName(n));
      return std::nullopt;
    }
    try {
      return n.as<long long>();
    } catch (const YAML::Exception&) {
      Error(entry, n, "expected an integer, got '" + n.Scalar() + "'");
      return std::nullopt;
    }
  }

  std::optional<std::uint64_t> Seed(const YAML::Node& n, const std::string& entry) {
    const std::string s = n.IsScalar() ? n.Scalar() : "";
    const bool digits =
        !s.empty() && s.size() <= 20 &&
        std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
    if (digits) {
      try {
        return std::stoull(s);
      } catch (const std::exception&) {
      }
    }
    Error(entry, n,
          "expected an unsigned 64-bit integer seed, got " +
              (n.IsScalar() ? "'" + s + "'" : std::string(YamlTypeName(n))));
    return std::nullopt;
  }

  // Reports keys of map `n` not in `allowed`.
  void UnknownKeys(const YAML::Node& n, const std::string& prefix,
                   const std::vector<std::string>& allowed) {
    for (const auto& kv : n) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Error(prefix + key, kv.first, "unknown key (expected one of " + list + ")");
      }
    }
  }

  bool Map(const YAML::Node& n, const std::string& entry, const std::string& expected) {
    if (n.IsMap()) {
      Line(entry, n);
      return true;
    }
    Error(entry, n, "expected a map " + expected + ", got " + YamlTypeName(n));
    return false;
  }

 private:
  Context* ctx_;
};

struct ImageSpec {
  std::string file;
  double resolution = 0.0;
  Vec2 origin = Vec2::Zero();
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  bool negate = false;
};

struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // row 0 = top, 0..255
};

// Reads a PGM (P5 binary or P2 ascii, maxval up to 65535, scaled to 0..255).
std::optional<GrayImage> ReadPgm(const std::string& data, std::string* error) {
  size_t pos = 2;
  auto next_token = [&]() -> std::optional<long> {
    while (pos < data.size()) {
      if (data[pos] == '#') {
        while (pos < data.size() && data[pos] != '\n') ++pos;
      } else if (std::isspace(static_cast<unsigned char>(data[pos]))) {
        ++pos;
      } else {
        break;
      }
    }
    size_t start = pos;
    while (pos < data.size() && std::isdigit(static_cast<unsigned char>(data[pos]))) ++pos;
    if (start == pos || pos - start > 9) return std::nullopt;
    return std::stol(data.substr(start, pos - start));
  };
  const bool binary = data[1] == '5';
  const auto w = next_token();
  const auto h = next_token();
  const auto maxval = next_token();
  if (!w || !h || !maxval || *w <= 0 || *h <= 0 || *maxval <= 0 || *maxval > 65535) {
    *error = "malformed PGM header (need width, height > 0 and maxval 1..65535)";
    return std::nullopt;
  }
  GrayImage img;
  img.width = static_cast<int>(*w);
  img.height = static_cast<int>(*h);
  const size_t count = static_cast<size_t>(*w) * static_cast<size_t>(*h);
  img.pixels.resize(count);
  auto scale = [&](long v) {
    return static_cast<std::uint8_t>(
        std::lround(static_cast<double>(std::min(v, *maxval)) * 255.0 / *maxval));
  };
  if (binary) {
    ++pos;  // exactly one whitespace byte after maxval
    const size_t bytes = *maxval < 256 ? 1 : 2;
    if (data.size() < pos + count * bytes) {
      *error =
          "PGM data is truncated: " + std::to_string(data.size() - std::min(data.size(), pos)) +
          " bytes for " + std::to_string(*w) + " x " + std::to_string(*h) + " pixels";
      return std::nullopt;
    }
    for (size_t i = 0; i < count; ++i) {
      long v = static_cast<unsigned char>(data[pos + i * bytes]);
      if (bytes == 2) v = v * 256 + static_cast<unsigned char>(data[pos + i * bytes + 1]);
      img.pixels[i] = scale(v);
    }
  } else {
    for (size_t i = 0; i < count; ++i) {
      const auto v = next_token();
      if (!v) {
        *error = "ascii PGM has fewer than " + std::to_string(count) + " pixel values";
        return std::nullopt;
      }
      img.pixels[i] = scale(*v);
    }
  }
  return img;
}

std::optional<GrayImage> ReadImage(const std::string& path, long max_pixels, std::string* error) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    *error = "image file '" + path + "' not found";
    return std::nullopt;
  }
  if (!fs::is_regular_file(path, ec)) {
    *error = "image file '" + path + "' is not a regular file";
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (!in) {
    *error = "image file '" + path + "' cannot be read";
    return std::nullopt;
  }
  const std::string data = ss.str();
  std::optional<GrayImage> img;
  if (data.size() >= 2 && data[0] == 'P' && (data[1] == '5' || data[1] == '2')) {
    img = ReadPgm(data, error);
    if (!img) *error = "image file '" + path + "': " + *error;
  } else {
    const cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (m.empty() || m.type() != CV_8UC1) {
      *error =
          "image file '" + path + "' is not a readable image (PGM P2/P5, or a format OpenCV reads)";
      return std::nullopt;
    }
    img = GrayImage{m.cols, m.rows, {}};
    img->pixels.resize(static_cast<size_t>(m.cols) * m.rows);
    for (int r = 0; r < m.rows; ++r)
      std::copy(m.ptr<std::uint8_t>(r), m.ptr<std::uint8_t>(r) + m.cols,
                img->pixels.begin() + static_cast<long>(r) * m.cols);
  }
  if (img && static_cast<double>(img->width) * img->height > static_cast<double>(max_pixels)) {
    *error = "image file '" + path + "' has " + std::to_string(img->width) + " x " +
             std::to_string(img->height) + " pixels, over the budget of " +
             std::to_string(max_pixels) + " cells";
    return std::nullopt;
  }
  return img;
}

// map_server's reading: p = (255 - v) / 255 (or v / 255 when negated); free iff p < free_thresh.
OccupancyRaster ToRaster(const GrayImage& img, const ImageSpec& spec) {
  OccupancyRaster r;
  r.info.width = img.width;
  r.info.height = img.height;
  r.info.resolution_m = spec.resolution;
  r.info.origin = spec.origin;
  r.solid.assign(img.pixels.size(), 0);
  for (int row = 0; row < img.height; ++row) {
    const int y = img.height - 1 - row;  // image row 0 is the top of the map
    for (int x = 0; x < img.width; ++x) {
      const double v = img.pixels[static_cast<size_t>(row) * img.width + x];
      const double p = spec.negate ? v / 255.0 : (255.0 - v) / 255.0;
      if (p >= spec.free_thresh) r.solid[r.info.Index(Cell(x, y))] = 1;
    }
  }
  return r;
}

// Reads the optional `name` entry into w->name.
void ParseName(const YAML::Node& root, Parser* parser, World* w) {
  if (const YAML::Node n = root["name"]) {
    if (n.IsScalar()) {
      w->name = n.Scalar();
    } else {
      parser->Error("name", n, std::string("expected a string, got ") + YamlTypeName(n));
    }
  }
}

// Reads image.file into spec->file; false when it is missing or not a file name.
bool ParseImageFile(const YAML::Node& n, Parser* parser, ImageSpec* spec) {
  const YAML::Node file = n["file"];
  if (!file) {
    parser->Error("image.file", n,
                  "missing key (path of the occupancy image, relative to the world file)");
    return false;
  }
  if (!file.IsScalar() || file.Scalar().empty()) {
    parser->Error("image.file", file,
                  std::string("expected a file name, got ") + YamlTypeName(file));
    return false;
  }
  spec->file = file.Scalar();
  return true;
}

// Reads image.resolution (m/pixel, > 0) into spec->resolution; false when missing or invalid.
bool ParseImageResolution(const YAML::Node& n, Parser* parser, ImageSpec* spec) {
  const YAML::Node r = n["resolution"];
  if (!r) {
    parser->Error("image.resolution", n, "missing key (metres per pixel)");
    return false;
  }
  const auto v = parser->Number(r, "image.resolution");
  if (v && *v <= 0.0) {
    parser->Error("image.resolution", r, "resolution " + Num(*v) + " m/pixel must be > 0");
    return false;
  }
  if (!v) return false;
  spec->resolution = *v;
  return true;
}

// Reads image.origin [x, y] or [x, y, 0] into spec->origin; false when missing, invalid or
// rotated.
bool ParseImageOrigin(const YAML::Node& n, Parser* parser, ImageSpec* spec) {
  const YAML::Node o = n["origin"];
  if (!o) {
    parser->Error("image.origin", n, "missing key (map position [x, y] of the lower-left pixel)");
    return false;
  }
  const auto p = parser->Point(o, "image.origin", true);
  if (!p) return false;
  spec->origin = *p;
  if (o.size() != 3) return true;
  const auto yaw = parser->Number(o[2], "image.origin[2]");
  if (!yaw) return false;
  if (*yaw != 0.0) {
    parser->Error("image.origin[2]", o[2],
                  "rotated maps are not supported (yaw " + Num(*yaw) + ", must be 0)");
    return false;
  }
  return true;
}

// Reads the optional threshold image.<key> (in [0, 1]) into *out; false when invalid.
bool ParseImageThreshold(const YAML::Node& n, const char* key, Parser* parser, double* out) {
  const std::string entry = std::string("image.") + key;
  const YAML::Node t = n[key];
  if (!t) return true;
  const auto v = parser->Number(t, entry);
  if (!v) return false;
  if (*v < 0.0 || *v > 1.0) {
    parser->Error(entry, t, "threshold " + Num(*v) + " must lie in [0, 1]");
    return false;
  }
  *out = *v;
  return true;
}

// Reads the optional image.negate (0 or 1) and image.mode (trinary only); false when invalid.
bool ParseImageNegateAndMode(const YAML::Node& n, Parser* parser, ImageSpec* spec) {
  bool ok = true;
  if (const YAML::Node neg = n["negate"]) {
    const std::string s = neg.IsScalar() ? neg.Scalar() : "";
    if (s == "0" || s == "false") {
      spec->negate = false;
    } else if (s == "1" || s == "true") {
      spec->negate = true;
    } else {
      parser->Error("image.negate", neg,
                    "expected 0 or 1, got " +
                        (neg.IsScalar() ? "'" + s + "'" : std::string(YamlTypeName(neg))));
      ok = false;
    }
  }
  if (const YAML::Node mode = n["mode"]) {
    if (!mode.IsScalar() || mode.Scalar() != "trinary") {
      parser->Error("image.mode", mode, "only map_server's 'trinary' mode is supported");
      ok = false;
    }
  }
  return ok;
}

// Reads every key of the `image` map into *spec, reporting each problem; false when any key
// is missing or invalid.
bool ParseImageSpec(const YAML::Node& n, Parser* parser, ImageSpec* spec) {
  bool ok = true;
  if (!ParseImageFile(n, parser, spec)) ok = false;
  if (!ParseImageResolution(n, parser, spec)) ok = false;
  if (!ParseImageOrigin(n, parser, spec)) ok = false;
  if (!ParseImageThreshold(n, "occupied_thresh", parser, &spec->occupied_thresh)) ok = false;
  if (!ParseImageThreshold(n, "free_thresh", parser, &spec->free_thresh)) ok = false;
  if (ok && spec->free_thresh > spec->occupied_thresh) {
    parser->Error("image.free_thresh", n["free_thresh"],
                  "free_thresh " + Num(spec->free_thresh) + " exceeds occupied_thresh " +
                      Num(spec->occupied_thresh));
    ok = false;
  }
  if (!ParseImageNegateAndMode(n, parser, spec)) ok = false;
  return ok;
}

// Reads the optional `image` section and, when it is valid, the image file into w->raster
// (a relative file name is taken from base_dir).
void ParseImage(const YAML::Node& root, const std::string& base_dir,
                const WorldLoaderConfig& config, Parser* parser, World* w) {
  const YAML::Node n = root["image"];
  if (!n) return;
  if (!parser->Map(n, "image",
                   "{file, resolution, origin, occupied_thresh, free_thresh, negate}")) {
    return;
  }
  parser->UnknownKeys(
      n, "image.",
      {"file", "resolution", "origin", "occupied_thresh", "free_thresh", "negate", "mode"});
  ImageSpec spec;
  const bool ok = ParseImageSpec(n, parser, &spec);
  if (spec.file.empty()) return;
  const fs::path p(spec.file);
  const std::string full =
      p.is_absolute() || base_dir.empty() ? spec.file : (fs::path(base_dir) / p).string();
  std::string error;
  const auto img = ReadImage(full, config.max_grid_cells, &error);
  if (!img) {
    parser->Error("image.file", n["file"], error);
  } else if (ok) {
    w->raster = ToRaster(*img, spec);
  }
}

// Reads the `boundary` section, or takes the raster's extent when there is none; clears
// ctx->have_boundary when no valid boundary results.
void ParseBoundary(const YAML::Node& root, Parser* parser, Context* ctx, World* w) {
  if (const YAML::Node b = root["boundary"]) {
    if (!parser->Map(b, "boundary", "{min: [x, y], max: [x, y]}")) {
      ctx->have_boundary = false;
      return;
    }
    parser->UnknownKeys(b, "boundary.", {"min", "max"});
    std::optional<Vec2> lo, hi;
    if (b["min"]) {
      lo = parser->Point(b["min"], "boundary.min");
    } else {
      parser->Error("boundary.min", b, "missing key (lower-left corner [x, y])");
    }
    if (b["max"]) {
      hi = parser->Point(b["max"], "boundary.max");
    } else {
      parser->Error("boundary.max", b, "missing key (upper-right corner [x, y])");
    }
    if (lo && hi) {
      w->boundary_min = *lo;
      w->boundary_max = *hi;
    } else {
      ctx->have_boundary = false;
    }
  } else if (w->raster) {
    w->boundary_min = w->raster->info.origin;
    w->boundary_max = w->raster->info.origin + Vec2(w->raster->info.width, w->raster->info.height) *
                                                   w->raster->info.resolution_m;
  } else {
    ctx->have_boundary = false;
    if (!root["image"]) {
      ctx->errors->push_back(ctx->label +
                             ": boundary: missing key ({min: [x, y], max: [x, y]}, or an image)");
    }
  }
}

// Reads the required `start` point into w->start; clears ctx->have_start when it is missing
// or invalid.
void ParseStart(const YAML::Node& root, Parser* parser, Context* ctx, World* w) {
  if (const YAML::Node s = root["start"]) {
    const auto p = parser->Point(s, "start");
    if (p) {
      w->start = *p;
    } else {
      ctx->have_start = false;
    }
  } else {
    ctx->have_start = false;
    ctx->errors->push_back(ctx->label + ": start: missing key (robot start position [x, y])");
  }
}

// Reads the optional `obstacles` list into w->obstacles, one entry per item (flagged in
// ctx->bad_obstacle when it did not parse).
void ParseObstacles(const YAML::Node& root, Parser* parser, Context* ctx, World* w) {
  const YAML::Node obs = root["obstacles"];
  if (!obs) return;
  if (!obs.IsSequence()) {
    if (!obs.IsNull()) {
      parser->Error("obstacles", obs,
                    std::string("expected a list of polygons, got ") + YamlTypeName(obs));
    }
    return;
  }
  parser->Line("obstacles", obs);
  for (size_t i = 0; i < obs.size(); ++i) {
    const std::string entry = Indexed("obstacles", i);
    const YAML::Node poly = obs[i];
    Polygon polygon;
    bool ok = true;
    parser->Line(entry, poly);
    if (!poly.IsSequence()) {
      parser->Error(entry, poly,
                    std::string("expected a polygon [[x, y], ...], got ") + YamlTypeName(poly));
      ok = false;
    } else {
      for (size_t j = 0; j < poly.size(); ++j) {
        const auto p = parser->Point(poly[j], Indexed(entry, j));
        if (p) {
          polygon.vertices.push_back(*p);
        } else {
          ok = false;
        }
      }
    }
    w->obstacles.push_back(polygon);
    ctx->bad_obstacle.push_back(!ok);
  }
}

// Reads the optional `beacons` list into w->beacons, one entry per item (flagged in
// ctx->bad_beacon when it did not parse).
void ParseBeacons(const YAML::Node& root, Parser* parser, Context* ctx, World* w) {
  const YAML::Node bs = root["beacons"];
  if (!bs) return;
  if (!bs.IsSequence()) {
    if (!bs.IsNull()) {
      parser->Error("beacons", bs,
                    std::string("expected a list of points [x, y], got ") + YamlTypeName(bs));
    }
    return;
  }
  for (size_t i = 0; i < bs.size(); ++i) {
    const auto p = parser->Point(bs[i], Indexed("beacons", i));
    w->beacons.push_back(p ? *p : Vec2::Zero());
    ctx->bad_beacon.push_back(!p);
  }
}

struct RandomBeacons {
  long long count = 0;
  std::uint64_t seed = 0;
  double min_wall_distance = 0.0;
};

// Reads the optional `random_beacons` section; nullopt when it is absent or any key is
// invalid.
std::optional<RandomBeacons> ParseRandomBeacons(const YAML::Node& root, Parser* parser) {
  const YAML::Node rb = root["random_beacons"];
  if (!rb) return std::nullopt;
  if (!parser->Map(rb, "random_beacons", "{count: N, seed: S, min_wall_distance: d}")) {
    return std::nullopt;
  }
  parser->UnknownKeys(rb, "random_beacons.", {"count", "seed", "min_wall_distance"});
  RandomBeacons spec;
  bool ok = true;
  if (const YAML::Node c = rb["count"]) {
    const auto v = parser->Integer(c, "random_beacons.count");
    if (v && (*v < 1 || *v > 100000)) {
      parser->Error("random_beacons.count", c,
                    "count " + std::to_string(*v) + " must lie in 1..100000");
      ok = false;
    } else if (v) {
      spec.count = *v;
    } else {
      ok = false;
    }
  } else {
    parser->Error("random_beacons.count", rb, "missing key (number of beacons)");
    ok = false;
  }
  if (const YAML::Node s = rb["seed"]) {
    const auto v = parser->Seed(s, "random_beacons.seed");
    if (v) {
      spec.seed = *v;
    } else {
      ok = false;
    }
  } else {
    parser->Error("random_beacons.seed", rb, "missing key (random seed)");
    ok = false;
  }
  if (const YAML::Node d = rb["min_wall_distance"]) {
    const auto v = parser->Number(d, "random_beacons.min_wall_distance");
    if (v && *v < 0.0) {
      parser->Error("random_beacons.min_wall_distance", d,
                    "distance " + Num(*v) + " m must be >= 0");
      ok = false;
    } else if (v) {
      spec.min_wall_distance = *v;
    } else {
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return spec;
}

// Appends spec.count beacons sampled in the free space of a valid world to w->beacons, or
// reports why they do not fit.
void PlaceRandomBeacons(const RandomBeacons& spec, const Context& ctx, World* w) {
  const long attempts = 1000 * static_cast<long>(spec.count) + 100000;
  const auto points =
      SampleFreePoints(*w, static_cast<int>(spec.count), DeriveSeed(spec.seed, "random_beacons"),
                       spec.min_wall_distance, attempts);
  if (!points) {
    ctx.Add("random_beacons", "could not place " + std::to_string(spec.count) +
                                  " beacons in free space at >= " + Num(spec.min_wall_distance) +
                                  " m from every wall within " + std::to_string(attempts) +
                                  " random draws");
  } else {
    w->beacons.insert(w->beacons.end(), points->begin(), points->end());
  }
}

// Parses yaml_text into *root; false (with the parser's message in *errors) when it is not
// YAML.
bool LoadYamlRoot(const std::string& yaml_text, const std::string& file_label, YAML::Node* root,
                  ValidationErrors* errors) {
  try {
    *root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    const std::string where = e.mark.line >= 0 ? ":" + std::to_string(e.mark.line + 1) + ":" +
                                                     std::to_string(e.mark.column + 1)
                                               : "";
    errors->push_back(file_label + where + ": not valid YAML: " + e.msg);
    return false;
  } catch (const YAML::Exception& e) {
    errors->push_back(file_label + ": not valid YAML: " + e.what());
    return false;
  }
  return true;
}

}  // namespace

ValidationErrors WorldLoaderConfig::Validate() const {
  ValidationErrors e;
  if (!(std::isfinite(grid_resolution_m) && grid_resolution_m > 0.0)) {
    e.push_back("grid_resolution_m must be a finite number > 0, got " + Num(grid_resolution_m));
  }
  if (!(std::isfinite(grid_margin_m) && grid_margin_m >= 0.0)) {
    e.push_back("grid_margin_m must be a finite number >= 0, got " + Num(grid_margin_m));
  }
  if (max_grid_cells <= 0) {
    e.push_back("max_grid_cells must be > 0, got " + std::to_string(max_grid_cells));
  }
  return e;
}

ValidationErrors ValidateWorld(const World& world, const std::string& file_label,
                               const WorldLoaderConfig& config) {
  ValidationErrors errors;
  Context ctx;
  ctx.label = file_label;
  ctx.errors = &errors;
  ValidateInto(world, config, ctx);
  return errors;
}

WorldLoadResult LoadWorldFromYaml(const std::string& yaml_text, const std::string& file_label,
                                  const std::string& base_dir, const WorldLoaderConfig& config) {
  WorldLoadResult result;
  Context ctx;
  ctx.label = file_label;
  ctx.errors = &result.errors;

  YAML::Node root;
  if (!LoadYamlRoot(yaml_text, file_label, &root, &result.errors)) return result;

  try {
    Parser parser(&ctx);
    if (!root.IsMap()) {
      result.errors.push_back(file_label +
                              ": top level must be a map with boundary, start, ... got " +
                              YamlTypeName(root) + (root.IsNull() ? " (empty file?)" : ""));
      return result;
    }
    parser.UnknownKeys(
        root, "", std::vector<std::string>(std::begin(kTopLevelKeys), std::end(kTopLevelKeys)));

    World w;
    ParseName(root, &parser, &w);
    ParseImage(root, base_dir, config, &parser, &w);
    ParseBoundary(root, &parser, &ctx, &w);
    ParseStart(root, &parser, &ctx, &w);
    ParseObstacles(root, &parser, &ctx, &w);
    ParseBeacons(root, &parser, &ctx, &w);
    const std::optional<RandomBeacons> random_beacons = ParseRandomBeacons(root, &parser);

    ValidateInto(w, config, ctx);

    if (result.errors.empty() && random_beacons) PlaceRandomBeacons(*random_beacons, ctx, &w);
    if (result.errors.empty()) result.world = std::move(w);
  } catch (const YAML::Exception& e) {
    const std::string where = e.mark.line >= 0 ? ":" + std::to_string(e.mark.line + 1) : "";
    result.errors.push_back(file_label + where + ": malformed world: " + e.what());
    result.world.reset();
  } catch (const std::exception& e) {
    result.errors.push_back(file_label + ": malformed world: " + e.what());
    result.world.reset();
  }
  return result;
}

WorldLoadResult LoadWorldFile(const std::string& path, const WorldLoaderConfig& config) {
  WorldLoadResult result;
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    result.errors.push_back(path + ": world file not found");
    return result;
  }
  if (!fs::is_regular_file(path, ec)) {
    result.errors.push_back(path + ": not a regular file");
    return result;
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  if (in) ss << in.rdbuf();
  if (!in) {
    result.errors.push_back(path + ": world file cannot be read (permissions?)");
    return result;
  }
  return LoadWorldFromYaml(ss.str(), path, fs::path(path).parent_path().string(), config);
}

}  // namespace entropy_explorer::world
