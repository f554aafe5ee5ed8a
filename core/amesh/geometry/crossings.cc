// File: amesh/geometry/crossings.cc
#include "amesh/geometry/crossings.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace amesh::geometry {
namespace {

struct Box {
  double x0, y0, x1, y1;
};

struct Context {
  std::span<const Vec2> points;
  std::span<const std::array<std::int32_t, 2>> segments;
  std::optional<Crossing> found;
};

constexpr std::size_t kBruteForce = 24;  // cells with at most this many segments: all pairs
constexpr int kMaxDepth = 6;

// Exact test of one pair; records it when the contact is not allowed.
bool test_pair(Context& ctx, std::size_t i, std::size_t j) {
  const auto& s = ctx.segments[i];
  const auto& t = ctx.segments[j];
  const int shared = (s[0] == t[0]) + (s[0] == t[1]) + (s[1] == t[0]) + (s[1] == t[1]);
  const SegmentIntersection k =
      segment_intersection(ctx.points[s[0]], ctx.points[s[1]], ctx.points[t[0]], ctx.points[t[1]]);
  if (k == SegmentIntersection::kNone) return false;
  if (shared == 1 && s[0] != s[1] && t[0] != t[1] && k == SegmentIntersection::kTouching) {
    return false;  // consecutive edges meeting at their common vertex
  }
  Crossing c{std::min(i, j), std::max(i, j), k};
  if (!ctx.found || std::pair(c.first, c.second) < std::pair(ctx.found->first, ctx.found->second)) {
    ctx.found = c;
  }
  return true;
}

void brute_force(Context& ctx, const std::vector<std::size_t>& ids) {
  for (std::size_t a = 0; a < ids.size(); ++a) {
    for (std::size_t b = a + 1; b < ids.size(); ++b) {
      if (test_pair(ctx, ids[a], ids[b])) return;
    }
  }
}

// Clips the segment p0 + t (p1 - p0), t in [0, 1], to the box (Liang-Barsky); false if it misses.
bool clip(Vec2 p0, Vec2 p1, const Box& b, double& t0, double& t1) {
  t0 = 0.0;
  t1 = 1.0;
  const double d[2] = {p1.x - p0.x, p1.y - p0.y};
  const double lo[2] = {b.x0 - p0.x, b.y0 - p0.y};
  const double hi[2] = {b.x1 - p0.x, b.y1 - p0.y};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (lo[k] > 0.0 || hi[k] < 0.0) return false;
      continue;
    }
    double a = lo[k] / d[k];
    double c = hi[k] / d[k];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
    if (t0 > t1) return false;
  }
  return true;
}

void process(Context& ctx, const std::vector<std::size_t>& ids, const Box& box, int depth) {
  if (ctx.found) return;
  if (ids.size() <= kBruteForce || depth >= kMaxDepth) {
    brute_force(ctx, ids);
    return;
  }
  const double w = box.x1 - box.x0;
  const double h = box.y1 - box.y0;
  const std::size_t m = ids.size();
  // The part of each segment inside the (padded) box, and the total length of those parts.
  const double pad0 =
      1e-9 * std::max(w, h) +
      1e-13 * std::max({std::abs(box.x0), std::abs(box.x1), std::abs(box.y0), std::abs(box.y1)});
  const Box padded{box.x0 - pad0, box.y0 - pad0, box.x1 + pad0, box.y1 + pad0};
  std::vector<std::array<double, 2>> range(m);
  double total_len = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    const auto& s = ctx.segments[ids[k]];
    const Vec2 p0 = ctx.points[s[0]];
    const Vec2 p1 = ctx.points[s[1]];
    double t0 = 0.0, t1 = 1.0;
    if (!clip(p0, p1, padded, t0, t1)) t0 = 1.0, t1 = 0.0;  // misses the box
    range[k] = {t0, t1};
    if (t1 >= t0) total_len += norm(p1 - p0) * (t1 - t0);
  }
  // Cell size: about one segment per cell, enlarged when the segments are so long that they
  // would make more than about 4 m pieces; never zero.
  double cell = std::sqrt(w * h / static_cast<double>(m));
  cell = std::max(
      {cell, total_len / (4.0 * static_cast<double>(m)), std::max(w, h) / static_cast<double>(m)});
  const auto cells_along = [&](double len) {
    return static_cast<std::size_t>(std::clamp(std::floor(len / cell) + 1.0, 1.0, 4096.0));
  };
  const std::size_t nx = cells_along(w);
  const std::size_t ny = cells_along(h);
  if (nx * ny == 1) {
    brute_force(ctx, ids);
    return;
  }
  const double cw = w / static_cast<double>(nx);
  const double ch = h / static_cast<double>(ny);
  const double pad =
      1e-9 * std::max(cw, ch) +
      1e-13 * std::max({std::abs(box.x0), std::abs(box.x1), std::abs(box.y0), std::abs(box.y1)});
  const auto cell_x = [&](double x) {
    const double f = cw > 0.0 ? std::floor((x - box.x0) / cw) : 0.0;
    return static_cast<std::size_t>(std::clamp(f, 0.0, static_cast<double>(nx - 1)));
  };
  const auto cell_y = [&](double y) {
    const double f = ch > 0.0 ? std::floor((y - box.y0) / ch) : 0.0;
    return static_cast<std::size_t>(std::clamp(f, 0.0, static_cast<double>(ny - 1)));
  };
  // (cell, segment) registrations, each once (stamp: the last segment registered per cell),
  // then grouped by cell with a counting sort (segments stay in input order within a cell).
  const std::size_t ncell = nx * ny;
  constexpr std::size_t kNoSeg = static_cast<std::size_t>(-1);
  std::vector<std::size_t> stamp(ncell, kNoSeg);
  std::vector<std::pair<std::size_t, std::size_t>> reg;
  reg.reserve(4 * m);
  for (std::size_t n = 0; n < m; ++n) {
    const std::size_t id = ids[n];
    const auto& s = ctx.segments[id];
    const Vec2 p0 = ctx.points[s[0]];
    const Vec2 p1 = ctx.points[s[1]];
    const double t0 = range[n][0], t1 = range[n][1];
    if (t1 < t0) continue;
    const double len = norm(p1 - p0) * (t1 - t0);
    const std::size_t pieces =
        static_cast<std::size_t>(std::clamp(std::ceil(len / cell), 1.0, 1e6));
    for (std::size_t k = 0; k < pieces; ++k) {
      const double ta = t0 + (t1 - t0) * static_cast<double>(k) / static_cast<double>(pieces);
      const double tb = t0 + (t1 - t0) * static_cast<double>(k + 1) / static_cast<double>(pieces);
      const Vec2 a = p0 + (p1 - p0) * ta;
      const Vec2 b = p0 + (p1 - p0) * tb;
      const std::size_t ix0 = cell_x(std::min(a.x, b.x) - pad);
      const std::size_t ix1 = cell_x(std::max(a.x, b.x) + pad);
      const std::size_t iy0 = cell_y(std::min(a.y, b.y) - pad);
      const std::size_t iy1 = cell_y(std::max(a.y, b.y) + pad);
      for (std::size_t iy = iy0; iy <= iy1; ++iy) {
        for (std::size_t ix = ix0; ix <= ix1; ++ix) {
          const std::size_t c = iy * nx + ix;
          if (stamp[c] == id) continue;
          stamp[c] = id;
          reg.emplace_back(c, id);
        }
      }
    }
  }
  std::vector<std::size_t> start(ncell + 1, 0);
  for (const auto& r : reg) ++start[r.first + 1];
  for (std::size_t c = 0; c < ncell; ++c) start[c + 1] += start[c];
  std::vector<std::size_t> members(reg.size());
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (const auto& r : reg) members[fill[r.first]++] = r.second;
  }
  std::vector<std::size_t> cell_ids;
  for (std::size_t c = 0; c < ncell && !ctx.found; ++c) {
    const std::size_t count = start[c + 1] - start[c];
    if (count < 2) continue;
    cell_ids.assign(members.begin() + static_cast<std::ptrdiff_t>(start[c]),
                    members.begin() + static_cast<std::ptrdiff_t>(start[c + 1]));
    if (count > kBruteForce && count < m) {
      const double bx = box.x0 + cw * static_cast<double>(c % nx);
      const double by = box.y0 + ch * static_cast<double>(c / nx);
      process(ctx, cell_ids, Box{bx, by, bx + cw, by + ch}, depth + 1);
    } else {
      brute_force(ctx, cell_ids);
    }
  }
}

}  // namespace

std::optional<Crossing> find_crossing(std::span<const Vec2> points,
                                      std::span<const std::array<std::int32_t, 2>> segments) {
  Context ctx{points, segments, std::nullopt};
  std::vector<std::size_t> ids;
  ids.reserve(segments.size());
  Box box{INFINITY, INFINITY, -INFINITY, -INFINITY};
  const auto np = static_cast<std::int64_t>(points.size());
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const auto& s = segments[i];
    if (s[0] < 0 || s[1] < 0 || s[0] >= np || s[1] >= np) continue;
    const Vec2 a = points[s[0]];
    const Vec2 b = points[s[1]];
    if (!is_finite(a) || !is_finite(b)) continue;
    ids.push_back(i);
    box.x0 = std::min({box.x0, a.x, b.x});
    box.y0 = std::min({box.y0, a.y, b.y});
    box.x1 = std::max({box.x1, a.x, b.x});
    box.y1 = std::max({box.y1, a.y, b.y});
  }
  if (ids.size() < 2) return std::nullopt;
  process(ctx, ids, box, 0);
  return ctx.found;
}

}  // namespace amesh::geometry
