// File: amesh/generate/triangulation.h  (internal to the generator)
//
// Tri: the generator's mutable triangulation with explicit adjacency, a per-vertex metric and
// constrained (boundary) edges. Local numbering as in amesh/mesh/mesh.h: edge j of triangle t
// is (v[(j+1)%3], v[(j+2)%3]), opposite v[j]; nbr[t][j] is the triangle across it (-1: none);
// ref[t][j] >= 0 marks a constrained edge (never flipped, never crossed) and is its edge ref.
// Vertex -> triangle is one incident triangle per vertex (vt), kept valid by every operation.
//
// All topological operations keep the triangulation conforming and positively oriented as long
// as their documented preconditions hold (the callers test orientation with exact predicates).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "amesh/geometry/vec2.h"
#include "amesh/mesh/mesh.h"
#include "amesh/metric/metric2.h"
#include "amesh/metric/metric_field.h"

namespace amesh::gen {

enum VertexFlag : std::uint8_t {
  kVBoundary = 1,  // on a constrained edge
  kVCorner = 2,    // must be kept where it is
  kVBox = 4,       // auxiliary bounding-box vertex (removed after boundary recovery)
  kVScaffold = 8,  // coarse interior point that keeps the unmeshed region's triangles small;
                   // removed as the front nears it (never part of the final mesh)
};

inline int next3(int j) { return j == 2 ? 0 : j + 1; }
inline int prev3(int j) { return j == 0 ? 2 : j - 1; }

struct WalkResult {
  enum Kind { kInside, kOnEdge, kOnVertex, kBlocked, kFailed } kind = kFailed;
  Index tri = kNone;  // containing triangle (or the last one before the block)
  int local = -1;     // edge (kOnEdge / kBlocked) or vertex (kOnVertex) local index
};

class Tri {
 public:
  // Vertices.
  std::vector<Vec2> xy;
  std::vector<Metric2> met;
  std::vector<Sym2> lm;  // ln met, for log-Euclidean averages
  std::vector<LocateHint> hint;
  std::vector<std::uint8_t> vflag;
  std::vector<Index> vt;
  // Turn rate of the metric's directions at each vertex where it lets the bend cap bind
  // (Context::vertex_metric()); grown on the first nonzero one, 0 beyond its size.
  std::vector<float> bend;
  float bend_at(Index x) const {
    const auto i = static_cast<std::size_t>(x);
    return i < bend.size() ? bend[i] : 0.0f;
  }
  void set_bend(Index x, float rate) {
    const auto i = static_cast<std::size_t>(x);
    if (i >= bend.size()) {
      if (rate == 0.0f) return;
      bend.resize(std::max(i + 1, xy.capacity()), 0.0f);
    }
    bend[i] = rate;
  }
  // Triangles.
  std::vector<std::array<Index, 3>> v;
  std::vector<std::array<Index, 3>> nbr;
  std::vector<std::array<std::int32_t, 3>> ref;
  std::vector<std::uint8_t> alive;
  Index scaffold_alive = 0;  // vertices flagged kVScaffold (see insert_scaffold())

  Index num_vertices() const { return static_cast<Index>(xy.size()); }
  Index num_tri_slots() const { return static_cast<Index>(v.size()); }

  // Room for this many vertices and triangle slots without reallocating (address space only:
  // pages are touched as the arrays fill).
  void reserve(std::size_t vertices, std::size_t triangles);
  Index add_vertex(Vec2 p, const Metric2& m, LocateHint h, std::uint8_t flags);
  Index add_triangle(Index a, Index b, Index c);  // neighbours -1, refs -1
  void kill_triangle(Index t);

  bool constrained(Index t, int j) const { return ref[t][j] >= 0; }
  // Local index of vertex x in t, or -1.
  int vertex_index(Index t, Index x) const {
    const auto& tv = v[t];
    return tv[0] == x ? 0 : tv[1] == x ? 1 : tv[2] == x ? 2 : -1;
  }
  // Local index j of the edge of t whose ends are {x, y} (either order), or -1.
  int edge_index(Index t, Index x, Index y) const {
    const auto& tv = v[t];
    for (int j = 0; j < 3; ++j) {
      const Index p = tv[next3(j)], q = tv[prev3(j)];
      if ((p == x && q == y) || (p == y && q == x)) return j;
    }
    return -1;
  }
  // Local index of the edge of t shared with triangle `other`, or -1.
  int nbr_index(Index t, Index other) const {
    const auto& tn = nbr[t];
    return tn[0] == other ? 0 : tn[1] == other ? 1 : tn[2] == other ? 2 : -1;
  }
  // Replaces, in triangle t (if any), the neighbour across edge {x, y} by `with`.
  void relink(Index t, Index x, Index y, Index with);

  // Splits t at the new vertex p (strictly inside t). The three triangles are t and two new
  // ones, returned in out[0..2]; edge 2 of each (opposite p) is an old edge of t.
  void split_triangle(Index t, Index p, std::array<Index, 3>& out);
  // Splits edge j of t at the new vertex p (strictly inside the edge, not constrained unless
  // split_constrained). Returns the new triangles (2 or 4) in out, count in *n.
  void split_edge(Index t, int j, Index p, std::array<Index, 4>& out, int* n);
  // Inserts the new vertex x where the walk w found it (kInside: split_triangle; kOnEdge:
  // split_edge) and appends to `stack` the edges opposite x of the new triangles, in the split's
  // order: the edges a Lawson reconnection starts from.
  void split_at(const WalkResult& w, Index x, std::vector<std::pair<Index, int>>& stack);
  // Flips edge j of t (must be interior, unconstrained, the quad strictly convex).
  // Afterwards t = (a, b, d) and the neighbour u = (d, c, a), where t was (a, b, c) with
  // a = v[t][j] and d the vertex of u opposite the edge.
  void flip(Index t, int j);
  // True when flipping edge j of t gives two positively oriented triangles (exact).
  bool flippable(Index t, int j) const;

  // Visibility walk from `start` towards p with exact orientation tests; stops at a
  // constrained edge or the hull (kBlocked). Bounded number of steps (kFailed beyond).
  // go_around: at a constrained edge that p is beyond, leave by another edge p is beyond when
  // there is one (kBlocked only when every such edge is constrained): across a domain with holes
  // or re-entrant corners, where the first edge tested may face the boundary.
  WalkResult walk(Index start, Vec2 p, int max_steps = 1 << 20, bool go_around = false) const;

  // The triangles around vertex x in counter-clockwise order, starting at vt[x] (for a vertex on
  // the hull the fan starts at its first triangle). Appends to out.
  void ring(Index x, std::vector<Index>& out) const;

  // Removes the interior vertex x (no constrained edge at it): flips its edges away until three
  // triangles are left (each flip exact-checked), then merges those into one. The triangles it
  // changed are appended to `changed` (for a reconnection). x keeps its slot, with no triangle
  // (vt[x] = kNone) and flagged kVBox, until compact(). With four triangles left and no edge
  // flippable (x exactly on a diagonal of its link), the four become two on that diagonal.
  // False when x is on a constrained edge or the hull, or no edge at it can be flipped with more
  // than four triangles left (x on a chord of every ear); the flips made before stay (the
  // triangulation is valid either way).
  bool remove_vertex(Index x, std::vector<Index>& changed);

  // Removes dead triangle slots and vertices flagged kVBox (they must have no live triangle).
  void compact();

 private:
  // remove_vertex() of x with the four triangles r around it (ring order) when no edge at x can
  // be flipped: two triangles on the diagonal of its link that leaves both positive.
  bool merge_star4(Index x, const std::vector<Index>& r, std::vector<Index>& changed);
};

// A live triangle with the edge {a, b} (found in a's ring, which `ring` is left holding), or
// kNone when the edge is gone.
Index triangle_with_edge(const Tri& tri, Index a, Index b, std::vector<Index>& ring);

// Debug aid: the first inconsistency found (orientation, neighbour symmetry, vt), or "".
std::string check_tri(const Tri& tri);
}  // namespace amesh::gen
