#include "amesh/generate/boundary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "amesh/generate/complexity.h"
#include "amesh/geometry/predicates.h"
#include "amesh/metric/metric_field.h"

namespace amesh::gen {
namespace {

double loop_signed_area(const std::vector<Vec2>& p) {
  double a = 0;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) a += cross(p[i], p[(i + 1) % n]);
  return 0.5 * a;
}

bool point_in_loop(Vec2 q, const std::vector<Vec2>& p) {
  bool in = false;
  const std::size_t n = p.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    if ((p[i].y > q.y) != (p[j].y > q.y)) {
      const double x = p[j].x + (q.y - p[j].y) * (p[i].x - p[j].x) / (p[i].y - p[j].y);
      if (q.x < x) in = !in;
    }
  }
  return in;
}

// One oriented loop with per-vertex corner flags and per-edge refs.
struct Loop {
  std::vector<Vec2> p;
  std::vector<std::int32_t> ref;  // edge k = p[k] -> p[k+1]
  std::vector<std::uint8_t> corner;
  std::vector<geometry::Curve> curves;  // the loop's geometry in this orientation, or empty
};

// Metric length of pieces of a straight segment, refined until each piece is short.
struct Piece {
  Vec2 a, b;
  double len;
};

// Each piece is at most 1/4 in the metric: 8 pieces per boundary point at most when the mesh
// fits in max_vertices.
std::size_t piece_budget(const Context& ctx) {
  return static_cast<std::size_t>(
      std::min<std::int64_t>(8 * ctx.options().max_vertices + (1 << 20), 1LL << 31));
}

// Why measuring stopped: cancelled, or the pieces ran past piece_budget.
Status measuring_stopped(const Context& ctx) {
  if (ctx.was_cancelled()) return cancelled("cancelled during boundary discretisation");
  return resource_exhausted("the boundary alone would need more than max_vertices = " +
                            std::to_string(ctx.options().max_vertices) + " points in this metric");
}

// Raises the counts of the curves (each with `len` and `count`) to a triangle's worth of points
// in all, where the points are longest, and checks the total against max_vertices.
template <typename Measured>
Status settle_counts(std::vector<Measured>& ms, std::size_t points_so_far, const Context& ctx) {
  int total = 0;
  for (const Measured& m : ms) total += m.count;
  while (total < 3) {
    auto it = std::max_element(ms.begin(), ms.end(), [](const Measured& a, const Measured& b) {
      return a.len / a.count < b.len / b.count;
    });
    ++it->count;
    ++total;
  }
  if (static_cast<std::int64_t>(points_so_far) + total > ctx.options().max_vertices) {
    return resource_exhausted("boundary alone needs more than max_vertices = " +
                              std::to_string(ctx.options().max_vertices) + " points");
  }
  return {};
}

// Returns false when more than `budget` pieces would be needed (a metric no mesh can meet), or
// when the context is cancelled.
bool measure_segment(Vec2 a, Vec2 b, Context& ctx, LocateHint& hint, double piece_len,
                     std::vector<Piece>& out, std::size_t budget) {
  const double L = norm(b - a);
  const int m = std::max(1, static_cast<int>(std::min(1e6, std::ceil(L / piece_len))));
  // 2-point Gauss-Legendre on each piece; a piece longer than 0.25 in the metric is split into
  // as many pieces as its length asks for (at most 64 at a time, 8 levels deep).
  constexpr double g0 = 0.5 - 0.28867513459481287, g1 = 0.5 + 0.28867513459481287;
  struct Item {
    Vec2 a, b;
    int depth;
  };
  std::vector<Item> stack;
  for (int i = m - 1; i >= 0; --i) {
    stack.push_back({a + (b - a) * (static_cast<double>(i) / m),
                     a + (b - a) * (static_cast<double>(i + 1) / m), 0});
  }
  while (!stack.empty()) {
    if (out.size() + stack.size() > budget || ctx.cancelled(4096)) return false;
    Item it = stack.back();
    stack.pop_back();
    const Vec2 e = it.b - it.a;
    const double l = 0.5 * (ctx.metric(it.a + e * g0, hint).length(e) +
                            ctx.metric(it.a + e * g1, hint).length(e));
    if (l > 0.25 && it.depth < 8 && std::isfinite(l)) {
      const int k = static_cast<int>(std::clamp(std::ceil(l / 0.2), 2.0, 64.0));
      for (int i = k - 1; i >= 0; --i) {
        stack.push_back({it.a + e * (static_cast<double>(i) / k),
                         it.a + e * (static_cast<double>(i + 1) / k), it.depth + 1});
      }
      continue;
    }
    out.push_back({it.a, it.b, l});
  }
  return true;
}

// The loops' metric length by the midpoint rule on `per` pieces of every segment: a cheap
// estimate of how many boundary points the metric asks for.
double estimate_length(const std::vector<Loop>& loops, Context& ctx, LocateHint& hint, int per) {
  double total = 0;
  for (const Loop& l : loops) {
    const std::size_t n = l.p.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 a = l.p[k], e = (l.p[(k + 1) % n] - a) * (1.0 / per);
      for (int i = 0; i < per; ++i) total += ctx.metric(a + e * (i + 0.5), hint).length(e);
      if (ctx.cancelled(256)) return total;
    }
  }
  return total;
}

// A point of a resampled curve, the index of the piece it lies on and (on a geometry curve)
// its parameter.
struct CurvePoint {
  Vec2 p;
  std::size_t piece;
  double t = 0.0;
};

// The quality report (and evaluate.py) measure an edge with 8 Gauss points; the curve's pieces
// measured it with 2 points per piece. A zone finer than a piece (a shock narrower than the
// coarse size crossing the boundary) can put a chord near unit by the pieces above 2 by those 8
// points. Such a chord (above kChordLong by 8 points) gets a point of the curve where half of
// its 8-point measure is reached, at most `budget` points in all. The points of unit chords,
// all of them in a metric without such zones, are left as they are.
// `onto(c, a, b)`: the point of the curve between a and b nearest to c.
template <typename Onto>
void split_long_chords(Context& ctx, LocateHint& hint, std::vector<CurvePoint>& pts,
                       std::size_t budget, const Onto& onto) {
  constexpr double kChordLong = 1.9;  // the generator's repair threshold (below the report's 2)
  constexpr int kMaxPerChord = 8;     // splits of one chord of the resampling
  std::size_t added = 0;
  std::vector<CurvePoint> res{pts.front()};
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    std::vector<CurvePoint> todo{pts[k + 1]};  // right ends still to reach, last first
    int splits = 0;
    while (!todo.empty()) {
      const CurvePoint a = res.back(), b = todo.back();
      if (splits < kMaxPerChord && added < budget &&
          edge_length(ctx.field(), a.p, b.p, hint, 8) > kChordLong) {
        // The chord's point where half of its 8-point measure is reached, onto the curve
        // between a and b (on a straight side, the point itself).
        const double t = edge_length_split(ctx.field(), a.p, b.p, hint, 0.5, 8);
        const Vec2 c = a.p + (b.p - a.p) * t;
        const CurvePoint best = onto(c, a, b);
        ++splits;
        if (best.p == a.p || best.p == b.p) continue;  // no room: keep the chord
        todo.push_back(best);
        ++added;
        continue;
      }
      res.push_back(b);
      todo.pop_back();
    }
  }
  pts.swap(res);
}

// The polyline's version of split_long_chords' projection: onto the pieces between a and b.
void split_long_chords(const std::vector<Piece>& pieces, Context& ctx, LocateHint& hint,
                       std::vector<CurvePoint>& pts, std::size_t budget) {
  if (pieces.empty()) return;
  split_long_chords(ctx, hint, pts, budget, [&](Vec2 c, const CurvePoint& a, const CurvePoint& b) {
    CurvePoint best{c, a.piece};
    double d2 = INFINITY;
    for (std::size_t i = a.piece; i <= b.piece && i < pieces.size(); ++i) {
      const Vec2 q = geometry::closest_point_on_segment(pieces[i].a, pieces[i].b, c);
      if (norm2(q - c) < d2) {
        d2 = norm2(q - c);
        best = {q, i};
      }
    }
    return best;
  });
}

// A parameter interval [t0, t1] of a geometry curve and its metric length.
struct CurvePiece {
  double t0, t1, len;
};

// Metric length of the curve's tangent at t; with hausd > 0, at least its length in the size
// sqrt(8 hausd / curvature) (a chord of that length stays within hausd of the curve), never
// finer than hmin.
double tangent_length(const geometry::Curve& c, double t, Context& ctx, LocateHint& hint,
                      double hausd) {
  const Vec2 d = c.derivative(t);
  double l = ctx.metric(c.point(t), hint).length(d);
  if (hausd > 0) {
    const double k = c.curvature(t);
    if (k > 0) {
      const double h = std::max(std::sqrt(8.0 * hausd / k), ctx.options().hmin);
      l = std::max(l, norm(d) / h);
    }
  }
  return l;
}

// measure_segment along a geometry curve: pieces of the parameter between its breaks, each at
// most piece_len long, refined until each is short in the metric (the same rule).
bool measure_curve(const geometry::Curve& c, Context& ctx, LocateHint& hint, double piece_len,
                   double hausd, std::vector<CurvePiece>& out, std::size_t budget) {
  const GaussRule g = gauss_legendre_01(2);
  struct Item {
    double a, b;
    int depth;
  };
  std::vector<Item> stack;
  const std::vector<double> br = c.breaks();
  for (std::size_t i = br.size() - 1; i-- > 0;) {
    const double a = br[i], b = br[i + 1];
    const int m =
        std::max(1, static_cast<int>(std::min(1e6, std::ceil(c.length(a, b) / piece_len))));
    for (int j = m - 1; j >= 0; --j) {
      stack.push_back({a + (b - a) * (static_cast<double>(j) / m),
                       j + 1 == m ? b : a + (b - a) * (static_cast<double>(j + 1) / m), 0});
    }
  }
  while (!stack.empty()) {
    if (out.size() + stack.size() > budget || ctx.cancelled(4096)) return false;
    const Item it = stack.back();
    stack.pop_back();
    const double w = it.b - it.a;
    double l = 0;
    for (int k = 0; k < g.n; ++k) {
      l += g.w[k] * w * tangent_length(c, it.a + w * g.t[k], ctx, hint, hausd);
    }
    if (l > 0.25 && it.depth < 8 && std::isfinite(l)) {
      const int k = static_cast<int>(std::clamp(std::ceil(l / 0.2), 2.0, 64.0));
      for (int i = k - 1; i >= 0; --i) {
        stack.push_back({it.a + w * (static_cast<double>(i) / k),
                         i + 1 == k ? it.b : it.a + w * (static_cast<double>(i + 1) / k),
                         it.depth + 1});
      }
      continue;
    }
    out.push_back({it.a, it.b, l});
  }
  return true;
}

// One loop given by its curves (in the loop's orientation): each curve measured along itself in
// the metric, its count of edges rounded, the points spread evenly in metric arc length and
// put on the curve; every curve's start is kept (a corner when the loop has several curves).
Status discretize_curves(const std::vector<geometry::Curve>& curves, Context& ctx, LocateHint& hint,
                         double piece_len, double hausd, BoundaryPoints& out) {
  struct Measured {
    std::vector<CurvePiece> pieces;
    double len = 0;
    int count = 1;
  };
  std::vector<Measured> ms(curves.size());
  const std::size_t budget = piece_budget(ctx);
  for (std::size_t c = 0; c < curves.size(); ++c) {
    if (ctx.cancelled(64)) return cancelled("cancelled during boundary discretisation");
    if (!measure_curve(curves[c], ctx, hint, piece_len, hausd, ms[c].pieces, budget))
      return measuring_stopped(ctx);
    for (const CurvePiece& pc : ms[c].pieces) ms[c].len += pc.len;
    ms[c].count = std::max(1, static_cast<int>(std::lround(ms[c].len)));
  }
  AMESH_RETURN_IF_ERROR(settle_counts(ms, out.xy.size(), ctx));
  const Index first = static_cast<Index>(out.xy.size());
  std::vector<int> counts(curves.size());
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const geometry::Curve& cu = curves[c];
    Measured& m = ms[c];
    out.xy.push_back(cu.start());
    out.corner.push_back(curves.size() > 1 ? 1 : 0);
    const double step = m.len / m.count;
    double acc = 0;
    std::size_t pi = 0;
    std::vector<CurvePoint> pts{{cu.start(), 0, 0.0}};
    for (int k = 1; k < m.count; ++k) {
      const double target = k * step;
      while (pi < m.pieces.size() && acc + m.pieces[pi].len < target) acc += m.pieces[pi++].len;
      if (pi >= m.pieces.size()) pi = m.pieces.size() - 1;
      const CurvePiece& pc = m.pieces[pi];
      const double f = pc.len > 0 ? std::clamp((target - acc) / pc.len, 0.0, 1.0) : 0.5;
      const double t = pc.t0 + (pc.t1 - pc.t0) * f;
      pts.push_back({cu.point(t), pi, t});
    }
    pts.push_back({cu.end(), m.pieces.empty() ? 0 : m.pieces.size() - 1, 1.0});
    const auto used = static_cast<std::int64_t>(out.xy.size() + pts.size());
    const std::int64_t cap = ctx.options().max_vertices;
    split_long_chords(ctx, hint, pts, used < cap ? static_cast<std::size_t>(cap - used) : 0,
                      [&](Vec2 q, const CurvePoint& a, const CurvePoint& b) {
                        const geometry::Curve::Projection pr = cu.project(q, a.t, b.t);
                        std::size_t i = a.piece;
                        while (i < b.piece && m.pieces[i].t1 < pr.t) ++i;
                        return CurvePoint{pr.point, i, pr.t};
                      });
    for (std::size_t k = 1; k + 1 < pts.size(); ++k) {
      out.xy.push_back(pts[k].p);
      out.corner.push_back(0);
    }
    counts[c] = static_cast<int>(pts.size()) - 1;
  }
  const Index last = static_cast<Index>(out.xy.size());
  Index idx = first;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    for (int k = 0; k < counts[c]; ++k) {
      const Index a = idx, b = (idx + 1 < last) ? idx + 1 : first;
      out.edges.push_back({a, b});
      out.edge_ref.push_back(curves[c].ref());
      ++idx;
    }
  }
  return {};
}

}  // namespace

Expected<BoundaryPoints> discretize_boundary(const Domain& domain, Context& ctx) {
  const double corner_cos = std::cos(ctx.options().corner_angle_deg * std::numbers::pi / 180.0);
  Vec2 lo, hi;
  domain.bounds(lo, hi);
  const double diag = norm(hi - lo);
  const double piece_len = diag / 512.0;
  const double hausd = ctx.options().hausd < 0 ? 0.01 * diag : ctx.options().hausd;

  // Orient loops by nesting depth: even depth counter-clockwise, odd clockwise.
  std::vector<Loop> loops;
  for (std::size_t li = 0; li < domain.loops.size(); ++li) {
    const BoundaryLoop& bl = domain.loops[li];
    Loop l;
    l.p = bl.points;
    const std::size_t n = l.p.size();
    l.ref.resize(n);
    l.corner.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      l.ref[k] = bl.edge_refs.empty() ? 0 : bl.edge_refs[k];
      const bool kept = !bl.required.empty() && bl.required[k];
      l.corner[k] = (bl.corner.empty() ? 0 : (bl.corner[k] ? 1 : 0)) | (kept ? 1 : 0);
    }
    int depth = 0;
    for (std::size_t o = 0; o < domain.loops.size(); ++o) {
      if (o != li && point_in_loop(l.p[0], domain.loops[o].points)) ++depth;
    }
    const bool want_ccw = depth % 2 == 0;
    if ((loop_signed_area(l.p) > 0) != want_ccw) {
      // Reverse: vertex k -> n-1-k; edge k (p_k -> p_k+1) becomes edge n-2-k.
      std::reverse(l.p.begin(), l.p.end());
      std::reverse(l.corner.begin(), l.corner.end());
      std::vector<std::int32_t> r(n);
      for (std::size_t k = 0; k < n; ++k) r[(2 * n - 2 - k) % n] = l.ref[k];
      l.ref = r;
      for (auto c = bl.curves.rbegin(); c != bl.curves.rend(); ++c)
        l.curves.push_back(c->reversed());
    } else {
      l.curves = bl.curves;
    }
    // Corners by angle and where the edge ref changes.
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 e0 = normalized(l.p[k] - l.p[(k + n - 1) % n]);
      const Vec2 e1 = normalized(l.p[(k + 1) % n] - l.p[k]);
      if (bl.corner.empty() && dot(e0, e1) < corner_cos) l.corner[k] = 1;
    }
    loops.push_back(std::move(l));
  }

  BoundaryPoints out;
  LocateHint hint;
  std::vector<Piece> pieces;
  // A boundary far longer in the metric than max_vertices points is refused before it is
  // measured piece by piece, which allocates up to 8 pieces a point first (a uniform size of
  // 1e-9: 51 s and 7 GB). Refused only when two estimates both exceed twice the limit and
  // agree within a factor 2: a sample that lands in a spot finer than the samples' spacing
  // overestimates, and the two then disagree.
  const double b1 = estimate_length(loops, ctx, hint, 2);
  if (ctx.cancelled(1)) return cancelled("cancelled during boundary discretisation");
  if (b1 > 2.0 * static_cast<double>(ctx.options().max_vertices)) {
    AMESH_RETURN_IF_ERROR(refuse_estimates(
        b1, [&] { return estimate_length(loops, ctx, hint, 16); }, ctx.options().max_vertices,
        "the boundary alone", "points in this metric"));
  }
  for (const Loop& l : loops) {
    if (!l.curves.empty()) {
      AMESH_RETURN_IF_ERROR(discretize_curves(l.curves, ctx, hint, piece_len, hausd, out));
      continue;
    }
    const std::size_t n = l.p.size();
    // Break points: corners and ref changes; a loop without any starts at its first vertex.
    std::vector<std::size_t> breaks;
    for (std::size_t k = 0; k < n; ++k) {
      if (l.corner[k] || l.ref[k] != l.ref[(k + n - 1) % n]) breaks.push_back(k);
    }
    const bool smooth_loop = breaks.empty();
    if (smooth_loop) breaks.push_back(0);
    const Index first = static_cast<Index>(out.xy.size());
    // Measure each curve, decide counts.
    struct Curve {
      std::vector<Piece> pieces;
      double len = 0;
      int count = 1;
      std::int32_t ref = 0;
      std::size_t start = 0;
    };
    std::vector<Curve> curves(breaks.size());
    for (std::size_t c = 0; c < breaks.size(); ++c) {
      const std::size_t s = breaks[c];
      const std::size_t e = (c + 1 < breaks.size()) ? breaks[c + 1] : breaks[0] + n;
      Curve& cu = curves[c];
      cu.start = s;
      cu.ref = l.ref[s];
      for (std::size_t k = s; k < e; ++k) {
        pieces.clear();
        if (ctx.cancelled(64)) return cancelled("cancelled during boundary discretisation");
        if (!measure_segment(l.p[k % n], l.p[(k + 1) % n], ctx, hint, piece_len, pieces,
                             piece_budget(ctx)))
          return measuring_stopped(ctx);
        cu.pieces.insert(cu.pieces.end(), pieces.begin(), pieces.end());
      }
      for (const Piece& pc : cu.pieces) cu.len += pc.len;
      cu.count = std::max(1, static_cast<int>(std::lround(cu.len)));
      if (ctx.cancelled(1)) return cancelled("cancelled during boundary discretisation");
    }
    AMESH_RETURN_IF_ERROR(settle_counts(curves, out.xy.size(), ctx));
    for (Curve& cu : curves) {
      // Start point of the curve.
      const Vec2 s = l.p[cu.start];
      out.xy.push_back(s);
      out.corner.push_back(smooth_loop ? 0 : 1);  // corners and ref changes are kept
      // Interior points at arc lengths k L / n, each with the piece it lies on.
      const double step = cu.len / cu.count;
      double acc = 0;
      std::size_t pi = 0;
      std::vector<CurvePoint> pts{{s, 0}};
      for (int k = 1; k < cu.count; ++k) {
        const double target = k * step;
        while (pi < cu.pieces.size() && acc + cu.pieces[pi].len < target)
          acc += cu.pieces[pi++].len;
        if (pi >= cu.pieces.size()) pi = cu.pieces.size() - 1;
        const Piece& pc = cu.pieces[pi];
        const double f = pc.len > 0 ? std::clamp((target - acc) / pc.len, 0.0, 1.0) : 0.5;
        pts.push_back({pc.a + (pc.b - pc.a) * f, pi});
      }
      pts.push_back({cu.pieces.empty() ? s : cu.pieces.back().b,
                     cu.pieces.empty() ? 0 : cu.pieces.size() - 1});
      const auto used = static_cast<std::int64_t>(out.xy.size() + pts.size());
      const std::int64_t cap = ctx.options().max_vertices;
      split_long_chords(cu.pieces, ctx, hint, pts,
                        used < cap ? static_cast<std::size_t>(cap - used) : 0);
      for (std::size_t k = 1; k + 1 < pts.size(); ++k) {
        out.xy.push_back(pts[k].p);
        out.corner.push_back(0);
      }
      cu.count = static_cast<int>(pts.size()) - 1;
    }
    const Index last = static_cast<Index>(out.xy.size());
    // Edges, with the ref of the curve they lie on.
    Index idx = first;
    for (const Curve& cu : curves) {
      for (int k = 0; k < cu.count; ++k) {
        const Index a = idx, b = (idx + 1 < last) ? idx + 1 : first;
        out.edges.push_back({a, b});
        out.edge_ref.push_back(cu.ref);
        ++idx;
      }
    }
  }
  out.met.resize(out.xy.size());
  out.hint.resize(out.xy.size());
  for (std::size_t i = 0; i < out.xy.size(); ++i) out.met[i] = ctx.metric(out.xy[i], out.hint[i]);
  return out;
}

}  // namespace amesh::gen
