#include "entropy_explorer/core/planning/movingai.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace entropy_explorer::planning {

namespace {

[[noreturn]] void Fail(const std::string& path, int line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

std::string StripCarriageReturn(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

// Reads "key value" with an integer value > 0.
int ReadHeaderInt(std::istream& in, const std::string& path, int* line_no, const char* key) {
  std::string line;
  if (!std::getline(in, line)) Fail(path, *line_no + 1, std::string("missing '") + key + "' line");
  ++*line_no;
  std::istringstream fields(StripCarriageReturn(line));
  std::string word;
  long value = 0;
  std::string rest;
  if (!(fields >> word >> value) || word != key || (fields >> rest) || value <= 0 ||
      value > 1000000) {
    Fail(path, *line_no, std::string("expected '") + key + " <positive integer>', got '" + line +
                             "'");
  }
  return static_cast<int>(value);
}

}  // namespace

PlanningGrid LoadMovingAiMap(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open Moving AI map");
  int line_no = 0;
  std::string line;
  if (!std::getline(in, line) || StripCarriageReturn(line).rfind("type ", 0) != 0) {
    Fail(path, 1, "expected 'type octile' as the first line");
  }
  ++line_no;
  const int height = ReadHeaderInt(in, path, &line_no, "height");
  const int width = ReadHeaderInt(in, path, &line_no, "width");
  if (!std::getline(in, line) || StripCarriageReturn(line) != "map") {
    Fail(path, line_no + 1, "expected 'map' after the header");
  }
  ++line_no;

  PlanningGrid grid;
  grid.info.width = width;
  grid.info.height = height;
  grid.info.resolution_m = 1.0;
  grid.info.origin = Vec2::Zero();
  grid.blocked.assign(static_cast<std::size_t>(width) * height, 1);
  for (int y = 0; y < height; ++y) {
    if (!std::getline(in, line)) {
      Fail(path, line_no + 1,
           "map ends after " + std::to_string(y) + " rows, the header says " +
               std::to_string(height));
    }
    ++line_no;
    line = StripCarriageReturn(line);
    if (static_cast<int>(line.size()) != width) {
      Fail(path, line_no,
           "row has " + std::to_string(line.size()) + " characters, the header says " +
               std::to_string(width));
    }
    for (int x = 0; x < width; ++x) {
      const char ch = line[x];
      bool passable = false;
      switch (ch) {
        case '.':
        case 'G':
        case 'S':
          passable = true;
          break;
        case '@':
        case 'O':
        case 'T':
        case 'W':
          break;
        default:
          Fail(path, line_no, std::string("unknown map character '") + ch + "' at column " +
                                  std::to_string(x));
      }
      grid.blocked[static_cast<std::size_t>(y) * width + x] = passable ? 0 : 1;
    }
  }
  while (std::getline(in, line)) {
    ++line_no;
    if (!StripCarriageReturn(line).empty()) {
      Fail(path, line_no, "extra content after " + std::to_string(height) + " map rows");
    }
  }
  return grid;
}

std::vector<MovingAiScenario> LoadMovingAiScenarios(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open Moving AI scenario file");
  std::string line;
  int line_no = 1;
  if (!std::getline(in, line)) Fail(path, 1, "empty file, expected 'version 1'");
  {
    std::istringstream header(StripCarriageReturn(line));
    std::string word;
    double version = 0.0;
    if (!(header >> word >> version) || word != "version" || version != 1.0) {
      Fail(path, 1, "expected 'version 1' as the first line, got '" + line + "'");
    }
  }
  std::vector<MovingAiScenario> scenarios;
  while (std::getline(in, line)) {
    ++line_no;
    line = StripCarriageReturn(line);
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    // Split on tabs: the map column may contain spaces.
    std::vector<std::string> fields;
    std::size_t begin = 0;
    while (true) {
      const std::size_t tab = line.find('\t', begin);
      fields.push_back(line.substr(begin, tab == std::string::npos ? std::string::npos
                                                                    : tab - begin));
      if (tab == std::string::npos) break;
      begin = tab + 1;
    }
    if (fields.size() != 9) {
      Fail(path, line_no, "expected 9 tab-separated fields, got " + std::to_string(fields.size()));
    }
    MovingAiScenario s;
    s.map = fields[1];
    long ints[7] = {0, 0, 0, 0, 0, 0, 0};
    const int int_fields[7] = {0, 2, 3, 4, 5, 6, 7};
    for (int k = 0; k < 7; ++k) {
      const std::string& text = fields[int_fields[k]];
      std::size_t used = 0;
      try {
        ints[k] = std::stol(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != text.size() || ints[k] < 0 || ints[k] > 100000000) {
        Fail(path, line_no, "field " + std::to_string(int_fields[k] + 1) + " '" + text +
                                "' is not a non-negative integer");
      }
    }
    std::size_t used = 0;
    try {
      s.optimal_length = std::stod(fields[8], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || !std::isfinite(s.optimal_length) || s.optimal_length < 0.0) {
      Fail(path, line_no, "optimal_length '" + fields[8] + "' is not a number >= 0");
    }
    s.bucket = static_cast<int>(ints[0]);
    s.map_width = static_cast<int>(ints[1]);
    s.map_height = static_cast<int>(ints[2]);
    s.start = Cell(static_cast<int>(ints[3]), static_cast<int>(ints[4]));
    s.goal = Cell(static_cast<int>(ints[5]), static_cast<int>(ints[6]));
    if (s.start.x() >= s.map_width || s.start.y() >= s.map_height ||
        s.goal.x() >= s.map_width || s.goal.y() >= s.map_height) {
      Fail(path, line_no, "start or goal lies outside the stated " + std::to_string(s.map_width) +
                              " x " + std::to_string(s.map_height) + " map");
    }
    scenarios.push_back(s);
  }
  return scenarios;
}

}  // namespace entropy_explorer::planning
