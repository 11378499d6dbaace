#include "entropy_explorer/core/world/world_generator.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::world {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Internal room boundaries move by up to this fraction of the mean room size.
constexpr double kJitter = 0.15;
// A doorway keeps this gap to the perpendicular walls of its room, metres.
constexpr double kDoorMargin = 0.3;

std::string Exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

double Range(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * NormalSampler::Uniform(rng);
}

Polygon Rect(double x0, double y0, double x1, double y1) {
  return Polygon{{Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)}};
}

// Minimal union-find over room graph nodes.
struct Components {
  std::vector<int> parent;
  explicit Components(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int a) { return parent[a] == a ? a : parent[a] = Find(parent[a]); }
  bool Join(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return false;
    parent[a] = b;
    return true;
  }
};

// A wall between two nodes of the room graph, a rectangle of the wall's thickness from `lo` to
// `hi` along its axis at `pos` across it; `door_lo/door_hi` bound where a doorway centre may go.
struct WallSpec {
  bool vertical = false;
  double pos = 0.0;
  double lo = 0.0;
  double hi = 0.0;
  double door_lo = 0.0;
  double door_hi = 0.0;
  int node_a = 0;
  int node_b = 0;
  bool always_door = false;
};

// The room grid's lines: room columns between xs[i] and xs[i + 1], room rows between hs[r]
// and hs[r + 1] below the corridor (rows r >= k sit cw higher, above it).
struct GridLines {
  int nx = 1;
  int ny = 1;
  double half_t = 0.0;  // half the wall thickness
  bool has_corridor = false;
  double cw = 0.0;  // corridor width, 0 without one
  int k = -1;       // the corridor runs between room rows k - 1 and k
  std::vector<double> xs;
  std::vector<double> hs;

  double RowBottom(int r) const { return hs[r] + (has_corridor && r >= k ? cw : 0.0); }
  double RowTop(int r) const { return hs[r + 1] + (has_corridor && r >= k ? cw : 0.0); }
};

// Draws the corridor's row and the jittered room boundaries.
GridLines DrawGridLines(const WorldGeneratorConfig& c, std::mt19937_64& layout_rng) {
  GridLines g;
  g.nx = c.rooms_x;
  g.ny = c.rooms_y;
  const int nx = g.nx, ny = g.ny;
  const double t = c.wall_thickness_m;
  g.half_t = 0.5 * t;
  g.has_corridor = ny >= 2 && c.corridor_width_m > 0.0;
  g.cw = g.has_corridor ? c.corridor_width_m : 0.0;
  g.k =
      g.has_corridor ? 1 + static_cast<int>(layout_rng() % static_cast<std::uint64_t>(ny - 1)) : -1;

  std::vector<double>& xs = g.xs;
  std::vector<double>& hs = g.hs;
  xs.resize(nx + 1);
  hs.resize(ny + 1);
  xs[0] = 0.0;
  xs[nx] = c.width_m;
  for (int i = 1; i < nx; ++i) {
    const double cell = c.width_m / nx;
    xs[i] = i * cell + Range(layout_rng, -kJitter, kJitter) * cell;
  }
  const double room_height_total = c.height_m - g.cw;
  hs[0] = 0.0;
  hs[ny] = room_height_total;
  for (int r = 1; r < ny; ++r) {
    const double cell = room_height_total / ny;
    hs[r] = r * cell + Range(layout_rng, -kJitter, kJitter) * cell;
  }
  return g;
}

// Appends the room interiors (row by row) and the corridor interior to *out.
void AddRooms(const WorldGeneratorConfig& c, const GridLines& g, GeneratedWorld* out) {
  const int nx = g.nx, ny = g.ny;
  const double half_t = g.half_t;
  for (int r = 0; r < ny; ++r) {
    for (int i = 0; i < nx; ++i) {
      const double x0 = g.xs[i] + (i > 0 ? half_t : 0.0);
      const double x1 = g.xs[i + 1] - (i < nx - 1 ? half_t : 0.0);
      const double y0 = g.RowBottom(r) + (r > 0 ? half_t : 0.0);
      const double y1 = g.RowTop(r) - (r < ny - 1 ? half_t : 0.0);
      out->rooms.push_back({Vec2(x0, y0), Vec2(x1, y1)});
    }
  }
  if (g.has_corridor)
    out->corridor = GeneratedWorld::Room{Vec2(0.0, g.hs[g.k] + half_t),
                                         Vec2(c.width_m, g.hs[g.k] + g.cw - half_t)};
}

// Every wall between neighbouring rooms, or between a room and the corridor (node nx * ny):
// the vertical ones row by row, then the horizontal ones.
std::vector<WallSpec> RoomWalls(const WorldGeneratorConfig& c, const GridLines& g,
                                const std::vector<GeneratedWorld::Room>& rooms) {
  const int nx = g.nx, ny = g.ny, k = g.k;
  const double half_t = g.half_t;
  const int corridor_node = nx * ny;
  std::vector<WallSpec> walls;
  for (int r = 0; r < ny; ++r) {
    const double lo = std::max(0.0, g.RowBottom(r) - (r > 0 ? half_t : 0.0));
    const double hi = std::min(c.height_m, g.RowTop(r) + (r < ny - 1 ? half_t : 0.0));
    for (int i = 1; i < nx; ++i) {
      const auto& room = rooms[r * nx + i];
      walls.push_back(
          {true, g.xs[i], lo, hi, room.min.y(), room.max.y(), r * nx + i - 1, r * nx + i, false});
    }
  }
  for (int r = 1; r < ny; ++r) {
    for (int i = 0; i < nx; ++i) {
      const double lo = std::max(0.0, g.xs[i] - half_t);
      const double hi = std::min(c.width_m, g.xs[i + 1] + half_t);
      const auto& room = rooms[r * nx + i];
      if (g.has_corridor && r == k) {
        walls.push_back({false, g.hs[k], lo, hi, room.min.x(), room.max.x(), (r - 1) * nx + i,
                         corridor_node, true});
        walls.push_back({false, g.hs[k] + g.cw, lo, hi, room.min.x(), room.max.x(), r * nx + i,
                         corridor_node, true});
      } else {
        walls.push_back({false, g.RowBottom(r), lo, hi, room.min.x(), room.max.x(),
                         (r - 1) * nx + i, r * nx + i, false});
      }
    }
  }
  return walls;
}

// Which walls get a doorway: every corridor wall; of the others a random spanning tree of the
// `nodes` rooms (shuffled Kruskal) plus extra doors, so every room is reachable.
std::vector<bool> ChooseDoors(const WorldGeneratorConfig& c, const std::vector<WallSpec>& walls,
                              int nodes, std::mt19937_64& layout_rng) {
  Components components(nodes);
  std::vector<bool> door(walls.size(), false);
  std::vector<size_t> order;
  for (size_t i = 0; i < walls.size(); ++i) {
    if (walls[i].always_door) {
      door[i] = true;
      components.Join(walls[i].node_a, walls[i].node_b);
    } else {
      order.push_back(i);
    }
  }
  for (size_t i = order.size(); i > 1; --i) {
    std::swap(order[i - 1], order[layout_rng() % i]);
  }
  for (size_t i : order) {
    const bool extra = NormalSampler::Uniform(layout_rng) < c.extra_door_probability;
    if (components.Join(walls[i].node_a, walls[i].node_b) || extra) door[i] = true;
  }
  return door;
}

// Adds each wall to w->obstacles, split around a randomly placed doorway where it has one;
// returns the doorway centres.
std::vector<Vec2> AddWalls(const WorldGeneratorConfig& c, const std::vector<WallSpec>& walls,
                           const std::vector<bool>& door, std::mt19937_64& layout_rng, World* w) {
  const double half_t = 0.5 * c.wall_thickness_m;
  std::vector<Vec2> door_centres;
  const double half_door = 0.5 * c.door_width_m;
  auto add_piece = [&](const WallSpec& ws, double a, double b) {
    if (b - a < 1e-6) return;
    if (ws.vertical) {
      w->obstacles.push_back(Rect(ws.pos - half_t, a, ws.pos + half_t, b));
    } else {
      w->obstacles.push_back(Rect(a, ws.pos - half_t, b, ws.pos + half_t));
    }
  };
  for (size_t i = 0; i < walls.size(); ++i) {
    const WallSpec& ws = walls[i];
    if (!door[i]) {
      add_piece(ws, ws.lo, ws.hi);
      continue;
    }
    const double centre = Range(layout_rng, ws.door_lo + kDoorMargin + half_door,
                                ws.door_hi - kDoorMargin - half_door);
    add_piece(ws, ws.lo, centre - half_door);
    add_piece(ws, centre + half_door, ws.hi);
    door_centres.push_back(ws.vertical ? Vec2(ws.pos, centre) : Vec2(centre, ws.pos));
  }
  return door_centres;
}

// Adds the clutter to w->obstacles: convex polygons (vertices on a circle) whose circumcircle
// keeps clutter_clearance_m from every wall and doorway, so free space stays connected; a
// polygon that finds no place within its attempts is left out.
void AddClutter(const WorldGeneratorConfig& c, const std::vector<GeneratedWorld::Room>& rooms,
                const std::vector<Vec2>& door_centres, std::mt19937_64& clutter_rng, World* w) {
  const double half_door = 0.5 * c.door_width_m;
  const int attempts_per_polygon = 200;
  for (int n = 0; n < c.clutter_polygons; ++n) {
    for (int attempt = 0; attempt < attempts_per_polygon; ++attempt) {
      const auto& room = rooms[clutter_rng() % rooms.size()];
      const double radius = Range(clutter_rng, c.clutter_min_radius_m, c.clutter_max_radius_m);
      const int sides = 3 + static_cast<int>(clutter_rng() % 5);
      const double phase = Range(clutter_rng, 0.0, 2.0 * kPi);
      std::vector<double> angles(sides);
      for (int j = 0; j < sides; ++j) {
        angles[j] = phase + 2.0 * kPi * (j + Range(clutter_rng, -0.3, 0.3)) / sides;
      }
      const double gap = radius + c.clutter_clearance_m;
      if (room.max.x() - room.min.x() <= 2.0 * gap || room.max.y() - room.min.y() <= 2.0 * gap)
        continue;
      const Vec2 centre(Range(clutter_rng, room.min.x() + gap, room.max.x() - gap),
                        Range(clutter_rng, room.min.y() + gap, room.max.y() - gap));
      bool ok = (centre - w->start).norm() >=
                radius + std::max(c.clutter_clearance_m, c.start_clearance_m);
      for (const Vec2& d : door_centres) ok = ok && (centre - d).norm() >= gap + half_door;
      if (ok) {
        for (const Segment& s : w->WallSegments()) {
          if (PointSegmentDistance(centre, s) < gap) {
            ok = false;
            break;
          }
        }
      }
      if (!ok) continue;
      Polygon poly;
      for (double a : angles)
        poly.vertices.push_back(centre + radius * Vec2(std::cos(a), std::sin(a)));
      w->obstacles.push_back(poly);
      break;
    }
  }
}

}  // namespace

ValidationErrors WorldGeneratorConfig::Validate() const {
  ValidationErrors e;
  auto positive = [&](const char* name, double v) {
    if (!(std::isfinite(v) && v > 0.0))
      e.push_back(std::string(name) + " must be a finite number > 0, got " + Num(v));
  };
  auto non_negative = [&](const char* name, double v) {
    if (!(std::isfinite(v) && v >= 0.0))
      e.push_back(std::string(name) + " must be a finite number >= 0, got " + Num(v));
  };
  positive("width_m", width_m);
  positive("height_m", height_m);
  positive("wall_thickness_m", wall_thickness_m);
  positive("door_width_m", door_width_m);
  non_negative("corridor_width_m", corridor_width_m);
  positive("clutter_min_radius_m", clutter_min_radius_m);
  positive("clutter_max_radius_m", clutter_max_radius_m);
  non_negative("clutter_clearance_m", clutter_clearance_m);
  non_negative("beacon_min_wall_distance_m", beacon_min_wall_distance_m);
  non_negative("start_clearance_m", start_clearance_m);
  if (rooms_x < 1 || rooms_x > 20)
    e.push_back("rooms_x must lie in 1..20, got " + std::to_string(rooms_x));
  if (rooms_y < 1 || rooms_y > 20)
    e.push_back("rooms_y must lie in 1..20, got " + std::to_string(rooms_y));
  if (clutter_polygons < 0)
    e.push_back("clutter_polygons must be >= 0, got " + std::to_string(clutter_polygons));
  if (beacons < 0) e.push_back("beacons must be >= 0, got " + std::to_string(beacons));
  if (!(extra_door_probability >= 0.0 && extra_door_probability <= 1.0)) {
    e.push_back("extra_door_probability must lie in [0, 1], got " + Num(extra_door_probability));
  }
  if (clutter_min_radius_m > clutter_max_radius_m) {
    e.push_back("clutter_min_radius_m " + Num(clutter_min_radius_m) +
                " exceeds clutter_max_radius_m " + Num(clutter_max_radius_m));
  }
  if (!e.empty()) return e;
  // The loader's default grid (0.1 m, 1 m margin) must fit its 4,000,000-cell budget.
  if ((width_m + 2.0) * (height_m + 2.0) / 0.01 > 4.0e6) {
    e.push_back("width_m x height_m " + Num(width_m) + " x " + Num(height_m) +
                " exceeds the world loader's grid budget of 4000000 cells at 0.1 m");
  }
  const bool corridor = rooms_y >= 2 && corridor_width_m > 0.0;
  if (corridor_width_m > 0.0 && corridor_width_m < wall_thickness_m + 1.0) {
    e.push_back("corridor_width_m " + Num(corridor_width_m) +
                " must be 0 or at least wall_thickness_m + 1.0 m free width");
  }
  // The smallest room (after jitter) must hold a doorway away from its corners.
  const double need = door_width_m + 2.0 * kDoorMargin + wall_thickness_m;
  const double min_w = (1.0 - 2.0 * kJitter) * width_m / rooms_x - wall_thickness_m;
  const double min_h =
      (1.0 - 2.0 * kJitter) * (height_m - (corridor ? corridor_width_m : 0.0)) / rooms_y -
      wall_thickness_m;
  if (min_w < need) {
    e.push_back("width_m / rooms_x = " + Num(width_m / rooms_x) +
                " m gives rooms too narrow for a " + Num(door_width_m) +
                " m doorway (smallest room " + Num(min_w) + " m, need " + Num(need) + " m)");
  }
  if (min_h < need) {
    e.push_back("height_m / rooms_y = " + Num(height_m / rooms_y) +
                " m (minus the corridor) gives rooms too short for a " + Num(door_width_m) +
                " m doorway (smallest room " + Num(min_h) + " m, need " + Num(need) + " m)");
  }
  return e;
}

std::optional<RoomGrid> RoomGridFor(int rooms, double width_m, double height_m) {
  constexpr int kMaxSide = 20;
  if (rooms < 1 || rooms > kMaxSide * kMaxSide || !(std::isfinite(width_m) && width_m > 0.0) ||
      !(std::isfinite(height_m) && height_m > 0.0)) {
    return std::nullopt;
  }
  std::optional<RoomGrid> best;
  double best_skew = 0.0;
  int best_count = 0;
  for (int rx = 1; rx <= kMaxSide; ++rx) {
    const int ry = (rooms + rx - 1) / rx;
    if (ry > kMaxSide || rx * ry > rooms + rooms / 4) continue;
    const double skew = std::abs(std::log((width_m / rx) / (height_m / ry)));
    const int count = rx * ry;
    if (!best || skew < best_skew - 1e-12 ||
        (std::abs(skew - best_skew) <= 1e-12 && count < best_count)) {
      best = RoomGrid{rx, ry};
      best_skew = skew;
      best_count = count;
    }
  }
  return best;
}

std::optional<std::vector<Vec2>> SampleFreePoints(const World& world, int count, std::uint64_t seed,
                                                  double min_wall_distance_m, long max_attempts) {
  std::mt19937_64 rng(seed);
  const std::vector<Segment> walls = world.WallSegments();
  std::vector<Vec2> out;
  out.reserve(static_cast<size_t>(std::max(0, count)));
  for (long attempt = 0; attempt < max_attempts && static_cast<int>(out.size()) < count;
       ++attempt) {
    const Vec2 p(Range(rng, world.boundary_min.x(), world.boundary_max.x()),
                 Range(rng, world.boundary_min.y(), world.boundary_max.y()));
    if (!world.IsFree(p)) continue;
    bool clear = true;
    for (const Segment& s : walls) {
      if (PointSegmentDistance(p, s) < min_wall_distance_m) {
        clear = false;
        break;
      }
    }
    if (clear) out.push_back(p);
  }
  if (static_cast<int>(out.size()) < count) return std::nullopt;
  return out;
}

GeneratedWorld GenerateWorldLayout(const WorldGeneratorConfig& c) {
  ThrowIfErrors(c.Validate(), "invalid WorldGeneratorConfig:");
  std::mt19937_64 layout_rng(DeriveSeed(c.seed, "world_generator_layout"));
  std::mt19937_64 clutter_rng(DeriveSeed(c.seed, "world_generator_clutter"));

  const GridLines g = DrawGridLines(c, layout_rng);
  GeneratedWorld out;
  World& w = out.world;
  w.name = "generated_seed_" + std::to_string(c.seed);
  w.boundary_min = Vec2::Zero();
  w.boundary_max = Vec2(c.width_m, c.height_m);
  AddRooms(c, g, &out);

  const std::vector<WallSpec> walls = RoomWalls(c, g, out.rooms);
  const std::vector<bool> door = ChooseDoors(c, walls, g.nx * g.ny + 1, layout_rng);
  const std::vector<Vec2> door_centres = AddWalls(c, walls, door, layout_rng, &w);

  const auto start = SampleFreePoints(w, 1, DeriveSeed(c.seed, "world_generator_start"),
                                      c.start_clearance_m, 1000000);
  if (!start)
    throw std::runtime_error("GenerateWorld: no start position with the required clearance");
  w.start = (*start)[0];

  AddClutter(c, out.rooms, door_centres, clutter_rng, &w);

  const auto beacons = SampleFreePoints(w, c.beacons, DeriveSeed(c.seed, "world_generator_beacons"),
                                        c.beacon_min_wall_distance_m, 1000L * c.beacons + 100000L);
  if (!beacons) throw std::runtime_error("GenerateWorld: cannot place the beacons");
  w.beacons = *beacons;
  return out;
}

World GenerateWorld(const WorldGeneratorConfig& config) {
  return GenerateWorldLayout(config).world;
}

std::string WorldToYaml(const World& world, const std::string& image_file) {
  if (world.raster && image_file.empty()) {
    throw std::invalid_argument(
        "WorldToYaml: the world has an occupancy raster, an image_file is required");
  }
  auto pt = [](const Vec2& p) { return "[" + Exact(p.x()) + ", " + Exact(p.y()) + "]"; };
  auto quoted = [](const std::string& s) {
    const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char ch) {
      return std::isalnum(ch) || ch == '_' || ch == '-' || ch == '.';
    });
    if (plain && !std::isdigit(static_cast<unsigned char>(s[0])) && s[0] != '-' && s[0] != '.')
      return s;
    std::string q = "\"";
    for (char ch : s) {
      if (ch == '"' || ch == '\\') q += '\\';
      q += ch;
    }
    return q + "\"";
  };
  std::string y;
  if (!world.name.empty()) y += "name: " + quoted(world.name) + "\n";
  y += "boundary: {min: " + pt(world.boundary_min) + ", max: " + pt(world.boundary_max) + "}\n";
  y += "start: " + pt(world.start) + "\n";
  if (world.raster) {
    const GridInfo& g = world.raster->info;
    y += "image: {file: " + quoted(image_file) + ", resolution: " + Exact(g.resolution_m) +
         ", origin: " + pt(g.origin) + ", occupied_thresh: 0.65, free_thresh: 0.196, negate: 0}\n";
  }
  if (world.obstacles.empty()) {
    y += "obstacles: []\n";
  } else {
    y += "obstacles:\n";
    for (const Polygon& poly : world.obstacles) {
      y += "  - [";
      for (size_t i = 0; i < poly.vertices.size(); ++i) y += (i ? ", " : "") + pt(poly.vertices[i]);
      y += "]\n";
    }
  }
  if (world.beacons.empty()) {
    y += "beacons: []\n";
  } else {
    y += "beacons:\n";
    for (const Vec2& b : world.beacons) y += "  - " + pt(b) + "\n";
  }
  return y;
}

bool WriteRasterPgm(const OccupancyRaster& raster, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return false;
  const GridInfo& g = raster.info;
  out << "P5\n# entropy_explorer occupancy raster, resolution " << Exact(g.resolution_m) << " m\n"
      << g.width << " " << g.height << "\n255\n";
  for (int row = 0; row < g.height; ++row) {
    const int y = g.height - 1 - row;
    for (int x = 0; x < g.width; ++x) {
      out.put(static_cast<char>(raster.IsSolid(Cell(x, y)) ? 0 : 254));
    }
  }
  return static_cast<bool>(out);
}

}  // namespace entropy_explorer::world
