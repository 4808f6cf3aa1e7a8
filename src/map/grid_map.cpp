// SPDX-License-Identifier: MIT
#include "magex/map/grid_map.hpp"

#include <algorithm>
#include <sstream>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"

namespace magex::map {

GridMap::GridMap(int width, int height, Occupancy fill)
    : width_(width),
      height_(height),
      cells_(static_cast<std::size_t>(std::max(width, 0)) *
                 static_cast<std::size_t>(std::max(height, 0)),
             fill) {
  MAGEX_CHECK(width >= 0 && height >= 0);
}

std::size_t GridMap::count_free() const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), Occupancy::kFree));
}

std::vector<Cell> GridMap::free_cells() const {
  std::vector<Cell> out;
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    if (cells_[i] == Occupancy::kFree) out.push_back(cell(i));
  }
  return out;
}

std::string GridMap::to_ascii() const {
  std::string out;
  out.reserve(cells_.size() + static_cast<std::size_t>(height_));
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) out.push_back(is_free(Cell{x, y}) ? '.' : '#');
    out.push_back('\n');
  }
  return out;
}

GridMap GridMap::from_ascii(const std::string& text) {
  std::vector<std::string> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    // Leading/trailing blanks let tests indent their pictures; blank lines are skipped.
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    const auto last = line.find_last_not_of(" \t\r");
    rows.push_back(line.substr(first, last - first + 1));
  }
  if (rows.empty()) return GridMap();
  const int width = static_cast<int>(rows.front().size());
  GridMap map(width, static_cast<int>(rows.size()));
  for (int y = 0; y < map.height(); ++y) {
    const std::string& row = rows[static_cast<std::size_t>(y)];
    if (static_cast<int>(row.size()) != width) {
      throw InputError("<ascii>", "row of " + std::to_string(row.size()) +
                                      " characters, expected " + std::to_string(width),
                       y + 1);
    }
    for (int x = 0; x < width; ++x) {
      const char ch = row[static_cast<std::size_t>(x)];
      if (ch == '.') {
        map.set(Cell{x, y}, Occupancy::kFree);
      } else if (ch != '#' && ch != '?') {
        throw InputError("<ascii>", std::string("unexpected character '") + ch +
                                        "', expected '#', '.' or '?'",
                         y + 1, x + 1);
      }
    }
  }
  return map;
}

}  // namespace magex::map
