// SPDX-License-Identifier: MIT
#include "seg/detail/grid_search.hpp"

#include <cmath>
#include <limits>

#include "magex/core/check.hpp"

namespace magex::seg::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTie = 1e-9;
constexpr double kSqrt2 = 1.4142135623730951;
constexpr std::size_t kRing = 4;  // a step adds at most sqrt(2) < 2, so 3 live buckets suffice
}  // namespace

void GridSearch::run(std::span<const std::uint8_t> passable, std::span<const Source> sources) {
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  MAGEX_CHECK_EQ(passable.size(), n);
  distance_.assign(n, kInf);
  label_.assign(n, -1);
  settled_.assign(n, 0);
  buckets_.resize(kRing);
  for (auto& b : buckets_) b.clear();
  std::size_t pending = 0;
  for (const Source& s : sources) {
    MAGEX_CHECK(s.index < n && passable[s.index] != 0);
    if (distance_[s.index] == 0.0 && label_[s.index] <= s.label) continue;
    if (distance_[s.index] != 0.0) {
      buckets_[0].push_back(static_cast<std::uint32_t>(s.index));
      ++pending;
    }
    distance_[s.index] = 0.0;
    label_[s.index] = s.label;
  }
  const int w = width_;
  const int h = height_;
  for (std::size_t k = 0; pending > 0; ++k) {
    std::vector<std::uint32_t>& bucket = buckets_[k % kRing];
    // Relaxations only ever push into later buckets, so `bucket` does not grow while we walk it.
    for (std::size_t q = 0; q < bucket.size(); ++q) {
      const std::uint32_t u = bucket[q];
      --pending;
      if (settled_[u] != 0 || static_cast<std::size_t>(distance_[u]) != k) continue;
      settled_[u] = 1;
      const int x = static_cast<int>(u % static_cast<std::uint32_t>(w));
      const int y = static_cast<int>(u / static_cast<std::uint32_t>(w));
      const double du = distance_[u];
      const int lu = label_[u];
      auto relax = [&](std::size_t v, double cost) {
        const double d = du + cost;
        if (d < distance_[v] - kTie) {
          distance_[v] = d;
          label_[v] = lu;
          buckets_[static_cast<std::size_t>(d) % kRing].push_back(static_cast<std::uint32_t>(v));
          ++pending;
        } else if (d <= distance_[v] + kTie && lu < label_[v]) {
          label_[v] = lu;
        }
      };
      const bool left = x > 0 && passable[u - 1] != 0;
      const bool right = x + 1 < w && passable[u + 1] != 0;
      const bool up = y > 0 && passable[u - static_cast<std::size_t>(w)] != 0;
      const bool down = y + 1 < h && passable[u + static_cast<std::size_t>(w)] != 0;
      const std::size_t uw = static_cast<std::size_t>(w);
      if (left) relax(u - 1, 1.0);
      if (right) relax(u + 1, 1.0);
      if (up) relax(u - uw, 1.0);
      if (down) relax(u + uw, 1.0);
      if (up && left && passable[u - uw - 1] != 0) relax(u - uw - 1, kSqrt2);
      if (up && right && passable[u - uw + 1] != 0) relax(u - uw + 1, kSqrt2);
      if (down && left && passable[u + uw - 1] != 0) relax(u + uw - 1, kSqrt2);
      if (down && right && passable[u + uw + 1] != 0) relax(u + uw + 1, kSqrt2);
    }
    bucket.clear();
  }
}

namespace {

// 1-D squared distance transform of f (0 at sites, +inf elsewhere, or any sampled function) with
// the argmin, by the lower envelope of parabolas (Felzenszwalb and Huttenlocher 2012).
void dt_1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& arg,
           std::vector<int>& v, std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  d.assign(f.size(), kInf);
  arg.assign(f.size(), -1);
  v.assign(f.size(), 0);
  z.assign(f.size() + 1, 0.0);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[static_cast<std::size_t>(q)] == kInf) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    // z[0] = -inf, so the loop stops at k = 0 at the latest.
    double s = 0.0;
    while (true) {
      const int p = v[static_cast<std::size_t>(k)];
      s = ((f[static_cast<std::size_t>(q)] + static_cast<double>(q) * q) -
           (f[static_cast<std::size_t>(p)] + static_cast<double>(p) * p)) /
          (2.0 * (q - p));
      if (s > z[static_cast<std::size_t>(k)]) break;
      --k;
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = s;
    z[static_cast<std::size_t>(k) + 1] = kInf;
  }
  if (k < 0) return;
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(j) + 1] < q) ++j;
    const int p = v[static_cast<std::size_t>(j)];
    d[static_cast<std::size_t>(q)] =
        static_cast<double>(q - p) * (q - p) + f[static_cast<std::size_t>(p)];
    arg[static_cast<std::size_t>(q)] = p;
  }
}

}  // namespace

DistanceTransform distance_transform(int width, int height,
                                     std::span<const std::uint8_t> is_obstacle) {
  MAGEX_CHECK_EQ(is_obstacle.size(), static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  // Pad by one obstacle cell on every side so that the border counts as a wall.
  const int pw = width + 2;
  const int ph = height + 2;
  auto obstacle = [&](int px, int py) {
    if (px == 0 || py == 0 || px == pw - 1 || py == ph - 1) return true;
    return is_obstacle[static_cast<std::size_t>(py - 1) * static_cast<std::size_t>(width) +
                       static_cast<std::size_t>(px - 1)] != 0;
  };
  const std::size_t pn = static_cast<std::size_t>(pw) * static_cast<std::size_t>(ph);
  std::vector<double> column_d2(pn);
  std::vector<int> column_site(pn);  // row of the nearest obstacle in the same column
  std::vector<double> f;
  std::vector<double> d;
  std::vector<int> arg;
  std::vector<int> v;
  std::vector<double> z;
  f.resize(static_cast<std::size_t>(ph));
  for (int x = 0; x < pw; ++x) {
    for (int y = 0; y < ph; ++y) f[static_cast<std::size_t>(y)] = obstacle(x, y) ? 0.0 : kInf;
    dt_1d(f, d, arg, v, z);
    for (int y = 0; y < ph; ++y) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(pw) +
                            static_cast<std::size_t>(x);
      column_d2[i] = d[static_cast<std::size_t>(y)];
      column_site[i] = arg[static_cast<std::size_t>(y)];
    }
  }
  DistanceTransform out;
  out.width = width;
  out.height = height;
  out.clearance.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  out.site.resize(out.clearance.size());
  f.resize(static_cast<std::size_t>(pw));
  for (int py = 1; py < ph - 1; ++py) {
    for (int x = 0; x < pw; ++x) {
      f[static_cast<std::size_t>(x)] =
          column_d2[static_cast<std::size_t>(py) * static_cast<std::size_t>(pw) +
                    static_cast<std::size_t>(x)];
    }
    dt_1d(f, d, arg, v, z);
    for (int px = 1; px < pw - 1; ++px) {
      const std::size_t o = static_cast<std::size_t>(py - 1) * static_cast<std::size_t>(width) +
                            static_cast<std::size_t>(px - 1);
      const int sx = arg[static_cast<std::size_t>(px)];
      const int sy = column_site[static_cast<std::size_t>(py) * static_cast<std::size_t>(pw) +
                                 static_cast<std::size_t>(sx)];
      out.clearance[o] = std::sqrt(d[static_cast<std::size_t>(px)]);
      out.site[o] = Cell{sx - 1, sy - 1};
    }
  }
  return out;
}

}  // namespace magex::seg::detail
