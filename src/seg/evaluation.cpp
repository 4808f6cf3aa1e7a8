// SPDX-License-Identifier: MIT
#include "magex/seg/evaluation.hpp"

#include <algorithm>
#include <unordered_map>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "seg/detail/assign.hpp"

namespace magex::seg {

SegmentationScore score_segmentation(const std::vector<int>& segments,
                                     const std::vector<int>& rooms) {
  MAGEX_CHECK_EQ(segments.size(), rooms.size());
  // Overlap counts keyed on the (segment, room) pair of integer ids.
  std::unordered_map<long long, int> overlap;
  std::unordered_map<int, int> room_size;
  std::unordered_map<int, int> segment_size;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const int s = segments[i];
    const int r = rooms[i];
    if (s < 0 || r < 0) continue;
    ++overlap[(static_cast<long long>(s) << 32) | static_cast<unsigned>(r)];
    ++room_size[r];
    ++segment_size[s];
  }
  std::unordered_map<int, int> best_for_room;
  std::unordered_map<int, int> best_for_segment;
  for (const auto& [key, count] : overlap) {
    const int s = static_cast<int>(key >> 32);
    const int r = static_cast<int>(key & 0xFFFFFFFF);
    best_for_room[r] = std::max(best_for_room[r], count);
    best_for_segment[s] = std::max(best_for_segment[s], count);
  }
  SegmentationScore score;
  score.num_rooms = static_cast<int>(room_size.size());
  score.num_segments = static_cast<int>(segment_size.size());
  if (score.num_rooms == 0) return score;
  double recall = 0.0;
  for (const auto& [r, size] : room_size) recall += static_cast<double>(best_for_room[r]) / size;
  double precision = 0.0;
  for (const auto& [s, size] : segment_size) {
    precision += static_cast<double>(best_for_segment[s]) / size;
  }
  score.recall = recall / score.num_rooms;
  score.precision = precision / score.num_segments;
  return score;
}

void GroundTruthConfig::validate() const {
  if (free_above < 0 || free_above > 254) {
    throw ConfigError("free_above", std::to_string(free_above), "must be in 0..254");
  }
  if (min_room_pixels < 0) {
    throw ConfigError("min_room_pixels", std::to_string(min_room_pixels), "must be >= 0");
  }
}

std::vector<int> ground_truth_rooms(const map::GrayImage& image, const GroundTruthConfig& config) {
  config.validate();
  const int w = image.width;
  const int h = image.height;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::vector<int> rooms(n, -1);
  std::vector<std::size_t> members;
  std::vector<std::size_t> stack;
  int next = 0;
  auto is_room = [&](std::size_t i) { return image.pixels[i] > config.free_above; };
  for (std::size_t start = 0; start < n; ++start) {
    if (rooms[start] != -1 || !is_room(start)) continue;
    members.clear();
    stack.assign(1, start);
    rooms[start] = next;
    while (!stack.empty()) {
      const std::size_t u = stack.back();
      stack.pop_back();
      members.push_back(u);
      const int x = static_cast<int>(u % static_cast<std::size_t>(w));
      const int y = static_cast<int>(u / static_cast<std::size_t>(w));
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int vx = x + dx;
          const int vy = y + dy;
          if (vx < 0 || vy < 0 || vx >= w || vy >= h) continue;
          const std::size_t v = static_cast<std::size_t>(vy) * static_cast<std::size_t>(w) +
                                static_cast<std::size_t>(vx);
          if (rooms[v] != -1 || !is_room(v)) continue;
          rooms[v] = next;
          stack.push_back(v);
        }
      }
    }
    if (static_cast<int>(members.size()) < config.min_room_pixels) {
      // -2 marks a dropped speckle so it is not visited again; cleared below.
      for (std::size_t u : members) rooms[u] = -2;
    } else {
      ++next;
    }
  }
  for (int& r : rooms) {
    if (r == -2) r = -1;
  }
  return rooms;
}

std::vector<int> ground_truth_on_map(const map::GrayImage& image, const map::GridMap& raw_map,
                                     const map::MapPrepareConfig& prepare,
                                     const GroundTruthConfig& config, const std::string& source) {
  prepare.validate();
  if (image.width != raw_map.width() || image.height != raw_map.height()) {
    throw InputError(source, "ground truth is " + std::to_string(image.width) + " x " +
                                 std::to_string(image.height) + " px, but the map is " +
                                 std::to_string(raw_map.width()) + " x " +
                                 std::to_string(raw_map.height()) + " px; expected equal sizes");
  }
  const std::vector<int> rooms = ground_truth_rooms(image, config);
  map::Box box{0, 0, raw_map.width(), raw_map.height()};
  if (prepare.crop) box = map::content_box(raw_map, prepare.crop_margin_cells);
  const int f = prepare.downsample;
  const int cw = (box.width + f - 1) / f;
  const int ch = (box.height + f - 1) / f;
  std::vector<int> out(static_cast<std::size_t>(cw) * static_cast<std::size_t>(ch), -1);
  std::vector<std::pair<int, int>> counts;  // (room, count), small
  for (int cy = 0; cy < ch; ++cy) {
    for (int cx = 0; cx < cw; ++cx) {
      counts.clear();
      for (int y = box.y0 + cy * f; y < std::min(box.y0 + (cy + 1) * f, box.y0 + box.height); ++y) {
        for (int x = box.x0 + cx * f; x < std::min(box.x0 + (cx + 1) * f, box.x0 + box.width);
             ++x) {
          const int r = rooms[static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                              static_cast<std::size_t>(x)];
          if (r < 0) continue;
          auto it = std::find_if(counts.begin(), counts.end(),
                                 [r](const auto& c) { return c.first == r; });
          if (it == counts.end()) {
            counts.emplace_back(r, 1);
          } else {
            ++it->second;
          }
        }
      }
      int best = -1;
      int best_count = 0;
      for (const auto& [r, c] : counts) {
        if (c > best_count || (c == best_count && r < best)) {
          best = r;
          best_count = c;
        }
      }
      out[static_cast<std::size_t>(cy) * static_cast<std::size_t>(cw) +
          static_cast<std::size_t>(cx)] = best;
    }
  }
  return out;
}

SegmentVisibility segment_visibility(const map::GridMap& map, const Segmentation& segmentation,
                                     int range_cells) {
  MAGEX_CHECK(range_cells >= 0);
  SegmentVisibility out;
  const std::vector<int> sizes = segmentation.sizes();
  double sum = 0.0;
  for (int id = 0; id < segmentation.num_segments(); ++id) {
    const int seen = detail::visible_cells(map, segmentation, id,
                                           segmentation.centres[static_cast<std::size_t>(id)],
                                           range_cells);
    const double f = sizes[static_cast<std::size_t>(id)] > 0
                         ? static_cast<double>(seen) / sizes[static_cast<std::size_t>(id)]
                         : 1.0;
    out.fraction.push_back(f);
    sum += f;
    out.worst = std::min(out.worst, f);
  }
  out.mean = out.fraction.empty() ? 1.0 : sum / static_cast<double>(out.fraction.size());
  return out;
}

}  // namespace magex::seg
