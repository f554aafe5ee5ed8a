#include "amesh/generate/front.h"

#include <algorithm>
#include <climits>
#include <cmath>

#include "amesh/generate/edge_measure.h"
#include "amesh/generate/inserter.h"
#include "amesh/generate/keyset.h"
#include "amesh/generate/placement.h"

namespace amesh::gen {
namespace {

constexpr double kFrontMin = 0.4;  // an active edge has metric length in [kFrontMin, kFrontMax]
constexpr double kFrontMax = 1.85;
constexpr double kLarge = 1.85;       // a triangle with an edge longer than this is still too large
constexpr double kTooClose = 0.7071;  // candidates closer than this to a vertex are rejected
// An equilateral edge of advancing-point longer than this is split at its midpoint instead of
// advanced: a front that expands (sizes growing slower than its perimeter) stretches its edges,
// and an apex over a long edge leaves that edge in the mesh (median edge 1.14 around a corner
// singularity without the split, 1.01 with it).
constexpr double kSplitFront = 1.5;
constexpr double kSameNormal = 0.94;  // normals closer than ~20 degrees share one placement
// Two points of one generation from neighbouring vertices of a row, too close to each other,
// where the metric is anisotropic (at least this ratio at the first, as evaluate.py counts
// anisotropic edges) and the two steps were nearly parallel (cosine above kColumnSameStep): the
// row drops a column there, as a layer whose long size grows away from its wall must. The first
// point stays above its own source. Their midpoint, above the middle of the row's edge, made
// every triangle of the next row there flat in a thin layer (an apex over the middle of an
// edge 100 times longer than the triangle is tall has an angle near 180 degrees), where the
// column's end costs one such angle: a cylinder's layer with first cells of 1e-5 had 3.0% of
// its angles above 160 degrees and has 1.05%. Fronts that meet (steps far from parallel) still
// meet at the midpoint: the rows from both walls of a narrow channel share its middle row.
constexpr double kColumnAniso = 2.0;
constexpr double kColumnSameStep = 0.9;

bool triangle_large(const Tri& tri, Index t) {
  const auto& v = tri.v[t];
  for (int j = 0; j < 3; ++j) {
    if (vertex_edge_longer(tri, v[next3(j)], v[prev3(j)], kLarge)) return true;
  }
  return false;
}

struct Candidate {
  Vec2 p;
  Index source;  // vertex it was placed from (kNone: edge midpoint)
  Index near_tri;
  int count = 1;
  bool walked = false;  // p is the end of the source's measured walk (not a merge of several)
};

struct FrontEdge {
  Index a, b;  // the triangle to advance into is on the left of a -> b
  Index t;
  bool other = false;  // a wall's second pass (kAlongWall): along the other eigenvector
};

// Triangles marked during one collect_front() call (the marks set are cleared on the next).
struct TriMarks {
  std::vector<char> mark;
  std::vector<Index> set;
  void clear() {
    for (Index t : set) mark[static_cast<std::size_t>(t)] = 0;
    set.clear();
  }
  // True when t was not marked (it is now).
  bool insert(Index t) {
    const std::size_t i = static_cast<std::size_t>(t);
    if (i >= mark.size()) mark.resize(std::max(i + 1, 2 * mark.size()), 0);
    if (mark[i]) return false;
    mark[i] = 1;
    set.push_back(t);
    return true;
  }
};

// Adds to `front` the active edges of the triangles around the vertices in `fresh`.
void collect_front(const Tri& tri, const std::vector<Index>& fresh, KeySet& used,
                   std::vector<FrontEdge>& front, std::vector<Index>& ring, TriMarks& done) {
  done.clear();
  for (Index x : fresh) {
    ring.clear();
    tri.ring(x, ring);
    for (Index t : ring) {
      // A triangle around several fresh vertices would add nothing the second time: its edges
      // are in `used` already. The comparisons mostly without the logarithm.
      if (!done.insert(t)) continue;
      // triangle_large() and the two bounds of each edge, from one pair of end lengths per edge.
      EdgeEnds ends[3];
      bool large = false;
      for (int j = 0; j < 3; ++j) {
        ends[j] = EdgeEnds(tri, tri.v[t][next3(j)], tri.v[t][prev3(j)]);
        large = large || ends[j].longer(kLarge);
      }
      if (!large) continue;
      for (int j = 0; j < 3; ++j) {
        if (ends[j].longer(kFrontMax) || !ends[j].longer(kFrontMin)) continue;
        const Index a = tri.v[t][next3(j)], b = tri.v[t][prev3(j)];
        if (tri.scaffold_alive > 0 && ((tri.vflag[a] | tri.vflag[b]) & kVScaffold)) continue;
        if (!used.insert(edge_key(a, b))) continue;
        front.push_back({a, b, t});
      }
    }
  }
}

// The pending front by level of the step it asks for: the metric size along the edge's normal
// (the finer of its two vertices), in 1/kLevelsPerOctave octaves. Each generation advances the
// finest level present, so a front that has entered a fine zone crosses it before a coarser
// front moves on, and fronts meet where the steps are coarse (as AFLR takes the smallest faces
// first). Across a shock or a tanh layer the rows then come from one side; generation by
// generation from every side instead, two fronts met in the layer's middle with their columns
// staggered: a seam of triangles near 180 degrees (diag: 2.2% of angles above 120 before, 0.2%).
class FrontQueue {
 public:
  // `parent`: the level of the generation whose points made f (INT_MAX: none).
  void push(const Tri& tri, const FrontEdge& f, int parent = INT_MAX) {
    const Vec2 n = normalized(perp(tri.xy[f.b] - tri.xy[f.a]));
    push_at(f, std::max(tri.met[f.a].length2(n), tri.met[f.b].length2(n)), parent);
  }
  // f at the level of a step of size l2^-1/2 (a wall's second pass, kAlongWall, gives the
  // other eigenvector's eigenvalue).
  void push_at(const FrontEdge& f, double l2, int parent = INT_MAX) {
    // h = l2^-1/2, log2 h = -0.5 log2 l2
    const double level = std::floor(-0.5 * std::log2(std::max(l2, 1e-300)) * kLevelsPerOctave);
    int i = static_cast<int>(std::clamp(level, -kOffset + 0.0, kOffset - 1.0)) + kOffset;
    if (parent < INT_MAX - kCarry) i = std::min(i, parent + kCarry);
    buckets_[static_cast<std::size_t>(i)].push_back(f);
    ++size_;
    first_ = std::min(first_, static_cast<std::size_t>(i));
  }
  bool empty() const { return size_ == 0; }
  // The level pop_finest() last moved out.
  int last_popped() const { return static_cast<int>(popped_); }
  // Moves the finest non-empty level into *out (empty when the queue is). Only that level: a
  // window of the levels up to an octave above it moved the fronts more in step and brought
  // the seams back (diag: 0.2% of angles above 120 degrees with none, 0.8% with a quarter
  // octave, 2.0% with an octave).
  void pop_finest(std::vector<FrontEdge>* out) {
    out->clear();
    for (; first_ < buckets_.size(); ++first_) {
      if (buckets_[first_].empty()) continue;
      out->swap(buckets_[first_]);
      size_ -= out->size();
      popped_ = first_;
      return;
    }
  }

 private:
  static constexpr double kLevelsPerOctave = 16;
  // A front edge is queued no coarser than kCarry levels (3 octaves) above the generation that
  // made it. Past the finest point of a feature (a shock's core) the steps grow, and by its
  // own level alone the front that crossed it stopped there; the front from the other side
  // then came all the way to the core and the two met in it with their columns staggered.
  // Angles above 120 degrees without -> with the carry: straight Gaussian shock (hn = 1e-4)
  // 4.7 -> 2.4%, a curved one around a hole (hn = 2e-3) 2.9 -> 1.5%, (hn = 5e-4) 3.8 -> 2.5%,
  // diag 0.26 -> 0.16%; but chi 3.1 -> 3.5% and chi on an L-shape 3.1 -> 4.1%. Carrying less
  // far (1/16 to 2 octaves) let fronts run along chi's curved layers (chi: 4.1-6.1%).
  static constexpr int kCarry = 3 * static_cast<int>(kLevelsPerOctave);
  static constexpr int kOffset = 16 * 64;  // sizes from 2^-64 to 2^64
  std::vector<std::vector<FrontEdge>> buckets_ = std::vector<std::vector<FrontEdge>>(2 * kOffset);
  std::size_t size_ = 0;
  std::size_t first_ = 2 * kOffset;
  std::size_t popped_ = 0;
};

// Whether the point p of this generation from `source`, refused as too close to y (also of this
// generation, from another vertex), ends a column of its row rather than meeting another front
// (kColumnAniso, kColumnSameStep).
bool drops_a_column(const Tri& tri, const AdvanceScratch& per_vertex, Index y, Vec2 p,
                    Index source) {
  const Index sy = per_vertex.source_of(y);
  if (sy == kNone || tri.met[y].anisotropy() < kColumnAniso) return false;
  const Vec2 dy = tri.xy[y] - tri.xy[sy], dp = p - tri.xy[source];
  return dot(dy, dp) > kColumnSameStep * norm(dy) * norm(dp);
}

}  // namespace

Status advance_front(Tri& tri, Context& ctx, AdvanceStats& stats, const std::vector<Index>* seeds,
                     KeySet* walked, AdvanceScratch* scratch) {
  const AdaptOptions& opt = ctx.options();
  const bool ap = opt.placement == Placement::kAdvancingPoint;
  AdvanceScratch own;
  AdvanceScratch& per_vertex = scratch ? *scratch : own;
  per_vertex.begin_call(tri.xy.capacity());
  // The edges ever in the front: ~1.8 per vertex the front inserts (room reserved at once: its
  // doublings faulted in 64 MB at 1M vertices).
  KeySet used;
  if (!seeds) used.reserve(2 * (tri.xy.capacity() - static_cast<std::size_t>(tri.num_vertices())));
  std::vector<FrontEdge> front, next_front;
  std::vector<Index> ring;
  TriMarks done;
  // Initial front: the boundary edges, advancing into the domain; or the edges around seeds.
  for (Index t = 0; t < tri.num_tri_slots(); ++t) {
    if (!tri.alive[t]) continue;
    for (int j = 0; j < 3; ++j) {
      if (!tri.constrained(t, j)) continue;
      const Index a = tri.v[t][next3(j)], b = tri.v[t][prev3(j)];
      used.insert(edge_key(a, b));
      if (!seeds && triangle_large(tri, t)) front.push_back({a, b, t});
    }
  }
  if (seeds) collect_front(tri, *seeds, used, front, ring, done);
  FrontQueue queue;
  for (const FrontEdge& f : front) queue.push(tri, f);
  if (!seeds && ap && opt.aligned) {
    // The walls' second pass (kAlongWall), at the level of the other eigenvector's step (the
    // finer of the two ends', as push() takes): the edges whose placement from either end runs
    // along them.
    for (const FrontEdge& f : front) {
      const Vec2 n = normalized(perp(tri.xy[f.b] - tri.xy[f.a]));
      double lambda = 0;
      bool along = false;
      for (Index x : {f.a, f.b}) {
        const DirectionChoice c = direction_choice(tri.met[x], n);
        if (c.iso || !c.along) continue;
        along = true;
        lambda = std::max(lambda, c.first ? c.e.lambda2 : c.e.lambda1);
      }
      if (!along) continue;
      FrontEdge g = f;
      g.other = true;
      queue.push_at(g, lambda);
    }
  }
  queue.pop_finest(&front);
  Inserter ins(tri, ctx, stats);
  std::vector<Candidate> cands;
  struct Request {
    Index source;
    Vec2 n;
    Index t;
    bool other;  // FrontEdge::other
  };
  std::vector<Request> requests;
  std::vector<Index> fresh;
  std::vector<std::pair<Index, Index>> walked_from;  // this generation's (point, source) walked
  std::vector<Index> moved;                          // this generation's merged (moved) points
  while (!front.empty()) {
    ++stats.generations;
    if (ctx.cancelled(1)) return cancelled("cancelled while advancing the front");
    cands.clear();
    for (const FrontEdge& f : front) {
      // The front triangle may have changed: find a live triangle left of a -> b.
      Index t = f.t;
      if (!tri.alive[t] || tri.edge_index(t, f.a, f.b) < 0) {
        ring.clear();
        tri.ring(f.a, ring);
        t = kNone;
        for (Index r : ring) {
          const int i = tri.vertex_index(r, f.a);
          if (tri.v[r][next3(i)] == f.b) {
            t = r;
            break;
          }
        }
        if (t == kNone) continue;
      }
      if (!triangle_large(tri, t)) continue;
      const Vec2 pa = tri.xy[f.a], pb = tri.xy[f.b];
      const Vec2 n = normalized(perp(pb - pa));
      const bool equilateral = ap && opt.equilateral_below > 1.0 && !f.other &&
                               tri.met[f.a].anisotropy() < opt.equilateral_below &&
                               tri.met[f.b].anisotropy() < opt.equilateral_below;
      if (ap && !equilateral) {
        requests.push_back({f.a, n, t, f.other});
        requests.push_back({f.b, n, t, f.other});
      } else {
        const Vec2 mid = (pa + pb) * 0.5;
        const Metric2 mm = Metric2::exp((tri.lm[f.a] + tri.lm[f.b]) * 0.5);
        if (equilateral && mm.length(pb - pa) > kSplitFront) {
          cands.push_back({mid, kNone, t});
          continue;
        }
        LocateHint h = tri.hint[f.a];
        const Context::BendScope bend(ctx, std::max(tri.bend_at(f.a), tri.bend_at(f.b)));
        // An equilateral edge of advancing-point steps along the edge's normal in the metric
        // (M^-1 n, M-orthogonal to the edge): an apex along an eigenvector off it makes one long
        // and one short side.
        const Vec2 dir =
            equilateral
                ? normalized(Vec2{mm.m22() * n.x - mm.m12() * n.y, mm.m11() * n.y - mm.m12() * n.x})
                : n;
        PlacedPoint pl =
            place_point(ctx, mid, mm, h, dir, std::sqrt(3.0) / 2.0, opt.aligned && !equilateral);
        cands.push_back({pl.p, kNone, t});
      }
    }
    if (ap) {
      // One placement per vertex and direction: the two front edges at a vertex usually have
      // nearly the same normal, and would propose the same point twice.
      std::stable_sort(requests.begin(), requests.end(),
                       [](const Request& x, const Request& y) { return x.source < y.source; });
      for (std::size_t i = 0; i < requests.size();) {
        std::size_t j = i;
        while (j < requests.size() && requests[j].source == requests[i].source) ++j;
        for (std::size_t k = i; k < j; ++k) {
          if (requests[k].t == kNone) continue;
          Vec2 nsum = requests[k].n;
          const bool other = requests[k].other;
          for (std::size_t m = k + 1; m < j; ++m) {
            if (requests[m].t != kNone && requests[m].other == other &&
                dot(requests[m].n, requests[k].n) > kSameNormal) {
              nsum += requests[m].n;
              requests[m].t = kNone;
            }
          }
          const Index src = requests[k].source;
          const Vec2 nn = normalized(nsum);
          const Metric2& ms = tri.met[src];
          const Vec2 d0 = choose_direction(ms, nn, opt.aligned, other);
          // The two front edges at a vertex are often at different levels, so in different
          // generations: a second placement in a direction already taken from this vertex
          // would land on the point the first made (or be refused as the first was).
          if (!per_vertex.seen_or_add(src, opt.aligned ? d0 : nn,
                                      opt.aligned ? 0.999 : kSameNormal))
            continue;
          LocateHint h = tri.hint[src];
          const Context::BendScope bend(ctx, tri.bend_at(src));
          PlacedPoint pl = place_point(ctx, tri.xy[src], tri.met[src], tri.lm[src], h,
                                       normalized(nsum), 1.0, opt.aligned, other);
          cands.push_back({pl.p, src, requests[k].t, 1, true});
        }
        i = j;
      }
      requests.clear();
    }
    stats.proposed += static_cast<std::int64_t>(cands.size());
    // Merge near-duplicates proposed from the same vertex by neighbouring edges.
    if (ap) {
      std::stable_sort(cands.begin(), cands.end(),
                       [](const Candidate& x, const Candidate& y) { return x.source < y.source; });
      std::vector<Candidate> merged;
      merged.reserve(cands.size());
      for (std::size_t i = 0; i < cands.size();) {
        std::size_t j = i;
        while (j < cands.size() && cands[j].source == cands[i].source) ++j;
        const std::size_t first_out = merged.size();
        for (std::size_t k = i; k < j; ++k) {
          if (cands[k].source == kNone) {  // an equilateral edge's point: nothing to merge with
            merged.push_back(cands[k]);
            continue;
          }
          bool absorbed = false;
          const Metric2& ms = tri.met[cands[k].source];
          for (std::size_t m = first_out; m < merged.size(); ++m) {
            Candidate& c = merged[m];
            if (ms.length(c.p * (1.0 / c.count) - cands[k].p) < kMerge) {
              c.p += cands[k].p;
              ++c.count;
              c.walked = false;
              absorbed = true;
              break;
            }
          }
          if (!absorbed) {
            merged.push_back(cands[k]);
          }
        }
        for (std::size_t m = first_out; m < merged.size(); ++m) {
          merged[m].p = merged[m].p * (1.0 / merged[m].count);
          merged[m].count = 1;
        }
        i = j;
      }
      // Keep the processing order along the front (by proposing triangle creation order).
      cands.swap(merged);
    }
    fresh.clear();
    walked_from.clear();
    for (const Candidate& c : cands) {
      if (tri.num_vertices() >= opt.max_vertices) {
        return resource_exhausted("mesh reached max_vertices = " +
                                  std::to_string(opt.max_vertices));
      }
      if (ctx.cancelled(256)) return cancelled("cancelled while inserting points");
      Index start = c.near_tri;
      if (!tri.alive[start]) start = c.source != kNone ? tri.vt[c.source] : 0;
      if (c.source != kNone) start = tri.vt[c.source];
      const LocateHint hs = c.source != kNone ? tri.hint[c.source] : LocateHint{};
      const Context::BendScope bend(ctx, c.source != kNone ? tri.bend_at(c.source) : 0.0f);
      const Index x = ins.try_insert(c.p, start, hs, kTooClose);
      if (x != kNone) {
        fresh.push_back(x);
        ++stats.inserted;
        per_vertex.set_born(x, stats.generations, c.source);
        if (walked && c.walked) walked_from.push_back({x, c.source});
      } else if (c.source != kNone) {
        // Too close to a point of this generation from another vertex: both become their
        // midpoint, whichever came first (so mirror images of a symmetric input are merged
        // alike, not decided by the order of the vertex numbers), but for a row that drops a
        // column (kColumnAniso).
        const Index y = ins.last_near();
        if (y != kNone && per_vertex.born_elsewhere(y, stats.generations, c.source)) {
          if (drops_a_column(tri, per_vertex, y, c.p, c.source)) {
            ++stats.columns_dropped;
          } else if (ins.try_move(y, (tri.xy[y] + c.p) * 0.5)) {
            ++stats.merged;
            moved.push_back(y);
          }
        }
      }
    }
    if (walked) {
      std::sort(moved.begin(), moved.end());
      for (const auto& [x, src] : walked_from) {
        if (!std::binary_search(moved.begin(), moved.end(), x))
          walked->insert(edge_key(std::min(x, src), std::max(x, src)));
      }
      moved.clear();
    }
    next_front.clear();
    collect_front(tri, fresh, used, next_front, ring, done);
    const int parent = queue.last_popped();
    for (const FrontEdge& f : next_front) queue.push(tri, f, parent);
    queue.pop_finest(&front);
    ctx.progress("insert", 0.0, tri.num_vertices());
  }
  return {};
}

}  // namespace amesh::gen
