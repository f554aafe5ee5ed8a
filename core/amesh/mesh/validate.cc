// File: amesh/mesh/validate.cc
//
// check_valid(), MeshCheck::status() and signed_area(). Every check is O(n) or O(n log n):
// element tests with exact predicates, the sorted half-edge table for conformity, the free
// edges for the boundary, angle sums for folds, a grid for boundary self-crossings.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "amesh/geometry/crossings.h"
#include "amesh/geometry/predicates.h"
#include "amesh/mesh/edge_table_internal.h"
#include "amesh/mesh/mesh.h"

namespace amesh {
namespace {

using geometry::orient2d;
using geometry::segment_intersection;
using geometry::SegmentIntersection;
using internal::fmt_double;
using internal::fmt_point;
using internal::HalfEdge;

constexpr double kTwoPi = 2.0 * std::numbers::pi;

class Problems {
 public:
  Problems(MeshCheck& check, int max) : check_(check), max_(static_cast<std::size_t>(max)) {}
  template <typename F>
  void add(F&& make_message) {
    ++check_.total_problems;
    if (check_.problems.size() < max_) check_.problems.push_back({make_message()});
  }

 private:
  MeshCheck& check_;
  std::size_t max_;
};

std::string str(std::int64_t v) { return std::to_string(v); }

std::string edge_str(Index a, Index b) { return "(" + str(a) + ", " + str(b) + ")"; }

std::string elem_str(const HalfEdge& h) { return (h.quad ? "quad " : "triangle ") + str(h.elem); }

std::uint64_t edge_key(Index a, Index b) {
  const auto lo = static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::min(a, b)));
  const auto hi = static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::max(a, b)));
  return (lo << 32) | hi;
}

// Counter-clockwise angle at v from direction (n - v) to direction (p - v), in [0, 2 pi).
double ccw_angle(Vec2 v, Vec2 n, Vec2 p) {
  const Vec2 a = n - v;
  const Vec2 b = p - v;
  double t = std::atan2(cross(a, b), dot(a, b));
  if (t < 0.0) t += kTwoPi;
  return t;
}

template <std::size_t N>
bool indices_ok(const std::array<Index, N>& v, Index nv, const char* kind, Index id, Problems& P) {
  bool ok = true;
  for (std::size_t k = 0; k < N; ++k) {
    if (v[k] < 0 || v[k] >= nv) {
      P.add([&] {
        return std::string(kind) + " " + str(id) + ": vertex index " + str(v[k]) +
               " out of range [0, " + str(nv) + ")";
      });
      ok = false;
    }
  }
  if (!ok) return false;
  for (std::size_t a = 0; a < N; ++a) {
    for (std::size_t b = a + 1; b < N; ++b) {
      if (v[a] == v[b]) {
        P.add([&] { return std::string(kind) + " " + str(id) + " repeats vertex " + str(v[a]); });
        return false;
      }
    }
  }
  return true;
}

// Validity of one quad: simple (opposite edges do not meet, consecutive edges do not fold)
// and counter-clockwise (the orientation at its lexicographically smallest vertex, which is
// convex for a simple polygon). Non-convex quads are valid. Empty string when valid.
std::string quad_problem(const std::array<Vec2, 4>& x, double area) {
  for (int j = 0; j < 4; ++j) {
    if (segment_intersection(x[j], x[(j + 1) % 4], x[(j + 1) % 4], x[(j + 2) % 4]) ==
        SegmentIntersection::kOverlap) {
      return "is degenerate (edges " + std::to_string(j) + " and " + std::to_string((j + 1) % 4) +
             " fold onto each other)";
    }
  }
  if (segment_intersection(x[0], x[1], x[2], x[3]) != SegmentIntersection::kNone ||
      segment_intersection(x[1], x[2], x[3], x[0]) != SegmentIntersection::kNone) {
    return "is self-intersecting (signed area " + fmt_double(area) + ")";
  }
  int k = 0;
  for (int j = 1; j < 4; ++j) {
    if (geometry::lex_compare(x[j], x[k]) < 0) k = j;
  }
  const int o = orient2d(x[(k + 3) % 4], x[k], x[(k + 1) % 4]);
  if (o < 0) return "is inverted (signed area " + fmt_double(area) + ")";
  if (o == 0) return "has zero area";
  return {};
}

}  // namespace

Status MeshCheck::status() const {
  if (ok()) return Status();
  std::string msg = "invalid mesh (" + std::to_string(total_problems) + " problem" +
                    (total_problems == 1 ? "" : "s") + "): ";
  const std::size_t shown = std::min<std::size_t>(problems.size(), 5);
  for (std::size_t i = 0; i < shown; ++i) msg += (i ? "; " : "") + problems[i].what;
  if (static_cast<std::int64_t>(shown) < total_problems) msg += "; ...";
  return invalid_argument(msg);
}

double signed_area(const Mesh& mesh) {
  const Index nv = mesh.num_vertices();
  const auto ok = [nv](Index v) { return v >= 0 && v < nv; };
  double area = 0.0;
  for (const auto& t : mesh.tri) {
    if (!ok(t[0]) || !ok(t[1]) || !ok(t[2])) continue;
    const Vec2 a = mesh.xy[t[0]];
    area += 0.5 * cross(mesh.xy[t[1]] - a, mesh.xy[t[2]] - a);
  }
  for (const auto& q : mesh.quad) {
    if (!ok(q[0]) || !ok(q[1]) || !ok(q[2]) || !ok(q[3])) continue;
    const Vec2 a = mesh.xy[q[0]];
    const Vec2 c = mesh.xy[q[2]] - a;
    area += 0.5 * (cross(mesh.xy[q[1]] - a, c) + cross(c, mesh.xy[q[3]] - a));
  }
  return area;
}

MeshCheck check_valid(const Mesh& mesh, const CheckOptions& options) {
  MeshCheck check;
  Problems P(check, std::max(1, options.max_problems));
  const Index nv = mesh.num_vertices();
  const Index nt = mesh.num_triangles();
  const Index nq = mesh.num_quads();
  const Index ne = mesh.num_edges();

  // Per-entity arrays must be empty or one per entity.
  const auto sized = [&](const char* name, std::size_t size, Index n, const char* per) {
    if (size != 0 && size != static_cast<std::size_t>(n)) {
      P.add([&] {
        return std::string(name) + " has " + str(static_cast<std::int64_t>(size)) +
               " entries, expected 0 or " + str(n) + " (one per " + per + ")";
      });
    }
  };
  sized("vertex_ref", mesh.vertex_ref.size(), nv, "vertex");
  sized("tri_ref", mesh.tri_ref.size(), nt, "triangle");
  sized("quad_ref", mesh.quad_ref.size(), nq, "quad");
  sized("edge_ref", mesh.edge_ref.size(), ne, "edge");

  std::vector<char> finite(nv, 1);
  for (Index v = 0; v < nv; ++v) {
    if (!is_finite(mesh.xy[v])) {
      finite[v] = 0;
      P.add([&] {
        return "vertex " + str(v) + " has a non-finite coordinate " + fmt_point(mesh.xy[v]);
      });
    }
  }

  // Elements. skip_*: bad indices, left out of the topology. irregular: vertices next to a
  // bad element or edge, left out of the angle-sum test (already reported).
  std::vector<char> skip_tri(nt, 0), skip_quad(nq, 0), irregular(nv, 0), used(nv, 0);
  for (Index t = 0; t < nt; ++t) {
    const auto& v = mesh.tri[t];
    if (!indices_ok(v, nv, "triangle", t, P)) {
      skip_tri[t] = 1;
      continue;
    }
    for (Index k : v) used[k] = 1;
    if (!finite[v[0]] || !finite[v[1]] || !finite[v[2]]) {
      for (Index k : v) irregular[k] = 1;
      continue;
    }
    const Vec2 a = mesh.xy[v[0]], b = mesh.xy[v[1]], c = mesh.xy[v[2]];
    const int o = orient2d(a, b, c);
    if (o <= 0) {
      for (Index k : v) irregular[k] = 1;
      const double area = 0.5 * cross(b - a, c - a);
      P.add([&] {
        return o < 0 ? "triangle " + str(t) + " is inverted (signed area " + fmt_double(area) + ")"
                     : "triangle " + str(t) + " has zero area";
      });
    }
  }
  for (Index q = 0; q < nq; ++q) {
    const auto& v = mesh.quad[q];
    if (!indices_ok(v, nv, "quad", q, P)) {
      skip_quad[q] = 1;
      continue;
    }
    for (Index k : v) used[k] = 1;
    if (!finite[v[0]] || !finite[v[1]] || !finite[v[2]] || !finite[v[3]]) {
      for (Index k : v) irregular[k] = 1;
      continue;
    }
    const std::array<Vec2, 4> x = {mesh.xy[v[0]], mesh.xy[v[1]], mesh.xy[v[2]], mesh.xy[v[3]]};
    const Vec2 c = x[2] - x[0];
    const double area = 0.5 * (cross(x[1] - x[0], c) + cross(c, x[3] - x[0]));
    const std::string problem = quad_problem(x, area);
    if (!problem.empty()) {
      for (Index k : v) irregular[k] = 1;
      P.add([&] { return "quad " + str(q) + " " + problem; });
    }
  }

  std::vector<char> skip_edge(ne, 0);
  for (Index i = 0; i < ne; ++i) {
    const auto& e = mesh.edge[i];
    for (int k = 0; k < 2; ++k) {
      if (e[k] < 0 || e[k] >= nv) {
        P.add([&] {
          return "edge " + str(i) + ": vertex index " + str(e[k]) + " out of range [0, " + str(nv) +
                 ")";
        });
        skip_edge[i] = 1;
      }
    }
    if (!skip_edge[i] && e[0] == e[1]) {
      P.add([&] { return "edge " + str(i) + " is degenerate " + edge_str(e[0], e[1]); });
      skip_edge[i] = 1;
    }
  }
  const auto in_range = [&](const std::vector<Index>& list, const char* name, Index n,
                            const char* of) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (list[i] < 0 || list[i] >= n) {
        P.add([&] {
          return std::string(name) + "[" + str(static_cast<std::int64_t>(i)) +
                 "] = " + str(list[i]) + " is out of range [0, " + str(n) + ") of " + of;
        });
      }
    }
  };
  in_range(mesh.corners, "corners", nv, "vertices");
  in_range(mesh.required_vertices, "required_vertices", nv, "vertices");
  in_range(mesh.required_edges, "required_edges", ne, "edges");
  in_range(mesh.ridges, "ridges", ne, "edges");

  // Conformity over the sorted half-edges of all (index-valid) elements.
  internal::HalfEdgeOptions heo;
  heo.quads = true;
  heo.skip_tri = &skip_tri;
  heo.skip_quad = &skip_quad;
  const std::vector<HalfEdge> he = internal::sorted_half_edges(mesh, heo);
  std::vector<HalfEdge> free_he;
  std::vector<char> on_boundary(nv, 0);
  internal::for_each_edge_run(he, [&](std::span<const HalfEdge> run) {
    if (run.size() == 1) {
      free_he.push_back(run[0]);
      on_boundary[run[0].lo] = on_boundary[run[0].hi] = 1;
    } else if (run.size() == 2) {
      if (run[0].forward == run[1].forward) {
        irregular[run[0].lo] = irregular[run[0].hi] = 1;
        P.add([&] {
          return "edge " + edge_str(run[0].lo, run[0].hi) + " is shared by " + elem_str(run[0]) +
                 " and " + elem_str(run[1]) + " with the same orientation";
        });
      }
    } else {
      irregular[run[0].lo] = irregular[run[0].hi] = 1;
      on_boundary[run[0].lo] = on_boundary[run[0].hi] = 1;
      P.add([&] {
        std::string list;
        for (std::size_t i = 0; i < run.size() && i < 6; ++i)
          list += (i ? ", " : "") + elem_str(run[i]);
        if (run.size() > 6) list += ", ...";
        return "edge " + edge_str(run[0].lo, run[0].hi) + " is shared by " +
               str(static_cast<std::int64_t>(run.size())) + " elements (" + list +
               "): non-manifold";
      });
    }
  });

  // Closed boundary: at every vertex as many free edges leave as arrive.
  std::vector<int> n_in(nv, 0), n_out(nv, 0);
  std::vector<Index> prev_of(nv, kNone), next_of(nv, kNone);
  for (const HalfEdge& h : free_he) {
    ++n_out[h.from()];
    ++n_in[h.to()];
    next_of[h.from()] = h.to();
    prev_of[h.to()] = h.from();
  }
  for (Index v = 0; v < nv; ++v) {
    if (n_in[v] != n_out[v]) {
      irregular[v] = 1;
      P.add([&] {
        return "boundary is open at vertex " + str(v) + " (" + str(n_in[v]) +
               " free edges arrive, " + str(n_out[v]) + " leave)";
      });
    }
  }

  if (options.require_boundary_edges) {
    std::vector<std::pair<std::uint64_t, Index>> keys;
    keys.reserve(mesh.edge.size());
    for (Index i = 0; i < ne; ++i) {
      if (!skip_edge[i]) keys.emplace_back(edge_key(mesh.edge[i][0], mesh.edge[i][1]), i);
    }
    std::sort(keys.begin(), keys.end());
    for (std::size_t k = 1; k < keys.size(); ++k) {
      if (keys[k].first == keys[k - 1].first) {
        const Index i = keys[k].second;
        P.add([&] {
          return "edge " + str(i) + " " + edge_str(mesh.edge[i][0], mesh.edge[i][1]) +
                 " duplicates edge " + str(keys[k - 1].second);
        });
      }
    }
    for (const HalfEdge& h : free_he) {
      const std::uint64_t key = edge_key(h.lo, h.hi);
      const auto it = std::lower_bound(keys.begin(), keys.end(), std::pair(key, Index{-1}));
      if (it == keys.end() || it->first != key) {
        P.add([&] {
          return "free edge " + edge_str(h.from(), h.to()) + " of " + elem_str(h) +
                 " is not in mesh.edge (a hole or a missing boundary edge)";
        });
      }
    }
    for (const auto& [key, i] : keys) {
      const Index lo = std::min(mesh.edge[i][0], mesh.edge[i][1]);
      const Index hi = std::max(mesh.edge[i][0], mesh.edge[i][1]);
      const auto it = std::lower_bound(he.begin(), he.end(), std::pair(lo, hi),
                                       [](const HalfEdge& h, const std::pair<Index, Index>& e) {
                                         return std::pair(h.lo, h.hi) < e;
                                       });
      if (it == he.end() || it->lo != lo || it->hi != hi) {
        // Captured by copy: clang before 16 cannot capture a structured binding.
        P.add([&, e = i] {
          return "edge " + str(e) + " " + edge_str(mesh.edge[e][0], mesh.edge[e][1]) +
                 " is not an edge of any element";
        });
      }
    }
  }

  // Adjacency, when present, must be what build_adjacency() would produce.
  if (!mesh.tri_nbr.empty() || !mesh.tri_nbr_edge.empty()) {
    if (mesh.tri_nbr.size() != mesh.tri.size() || mesh.tri_nbr_edge.size() != mesh.tri.size()) {
      P.add([&] {
        return "adjacency is stale: tri_nbr has " +
               str(static_cast<std::int64_t>(mesh.tri_nbr.size())) + " entries and tri_nbr_edge " +
               str(static_cast<std::int64_t>(mesh.tri_nbr_edge.size())) + " for " + str(nt) +
               " triangles (call build_adjacency)";
      });
    } else {
      const auto expect = [&](Index t, int j, Index u, int k) {
        const Index got = mesh.tri_nbr[t][j];
        const int got_k = mesh.tri_nbr_edge[t][j];
        if (got != u || (u != kNone && got_k != k)) {
          P.add([&] {
            return "adjacency: triangle " + str(t) + " edge " + str(j) + " has neighbour " +
                   str(got) + " (edge " + str(got_k) + "), expected " + str(u) +
                   (u != kNone ? " (edge " + str(k) + ")" : std::string());
          });
        }
      };
      internal::for_each_edge_run(he, [&](std::span<const HalfEdge> run) {
        const HalfEdge* tris[3] = {nullptr, nullptr, nullptr};
        std::size_t count = 0;
        for (const HalfEdge& h : run) {
          if (!h.quad && count < 3) tris[count++] = &h;
        }
        if (count == 1) {
          expect(tris[0]->elem, tris[0]->local, kNone, 0);
        } else if (count == 2 && run.size() == 2) {
          expect(tris[0]->elem, tris[0]->local, tris[1]->elem, tris[1]->local);
          expect(tris[1]->elem, tris[1]->local, tris[0]->elem, tris[0]->local);
        } else if (count == 2) {
          // one of a non-manifold fan, reported above; only the range is checked below.
        }
      });
      for (Index t = 0; t < nt; ++t) {
        for (int j = 0; j < 3; ++j) {
          const Index u = mesh.tri_nbr[t][j];
          const int k = mesh.tri_nbr_edge[t][j];
          if (u < kNone || u >= nt || (u != kNone && (k < 0 || k > 2))) {
            P.add([&] {
              return "adjacency: triangle " + str(t) + " edge " + str(j) + " has neighbour " +
                     str(u) + " (edge " + str(k) + ") out of range";
            });
          }
        }
      }
    }
  }
  if (!mesh.v2t_offsets.empty() || !mesh.v2t.empty()) {
    const auto& off = mesh.v2t_offsets;
    bool shape = off.size() == static_cast<std::size_t>(nv) + 1 && off[0] == 0 &&
                 off.back() == static_cast<Index>(mesh.v2t.size()) &&
                 mesh.v2t.size() == 3 * mesh.tri.size();
    for (std::size_t v = 0; shape && v + 1 < off.size(); ++v) shape = off[v] <= off[v + 1];
    if (!shape) {
      P.add([&] {
        return "v2t is stale: " + str(static_cast<std::int64_t>(off.size())) + " offsets and " +
               str(static_cast<std::int64_t>(mesh.v2t.size())) + " entries for " + str(nv) +
               " vertices and " + str(nt) + " triangles (call build_adjacency)";
      });
    } else {
      std::vector<Index> degree(nv, 0);
      for (Index t = 0; t < nt; ++t) {
        if (!skip_tri[t]) {
          for (Index k : mesh.tri[t]) ++degree[k];
        }
      }
      std::vector<Index> seen(nt, kNone);
      for (Index v = 0; v < nv; ++v) {
        const Index n = off[v + 1] - off[v];
        bool ok = n == degree[v];
        for (Index i = off[v]; ok && i < off[v + 1]; ++i) {
          const Index t = mesh.v2t[i];
          ok = t >= 0 && t < nt && seen[t] != v && !skip_tri[t] &&
               (mesh.tri[t][0] == v || mesh.tri[t][1] == v || mesh.tri[t][2] == v);
          if (ok) seen[t] = v;
        }
        if (!ok) {
          P.add([&] {
            return "v2t: the triangles listed around vertex " + str(v) +
                   " are not the triangles that use it (" + str(degree[v]) + " expected)";
          });
        }
      }
    }
  }

  // Duplicate vertices (exactly equal coordinates).
  {
    std::vector<Index> order;
    order.reserve(nv);
    for (Index v = 0; v < nv; ++v) {
      if (finite[v]) order.push_back(v);
    }
    std::sort(order.begin(), order.end(), [&](Index a, Index b) {
      const int c = geometry::lex_compare(mesh.xy[a], mesh.xy[b]);
      return c < 0 || (c == 0 && a < b);
    });
    for (std::size_t i = 1; i < order.size(); ++i) {
      if (mesh.xy[order[i]] == mesh.xy[order[i - 1]]) {
        P.add([&] {
          return "vertices " + str(order[i - 1]) + " and " + str(order[i]) + " coincide at " +
                 fmt_point(mesh.xy[order[i]]);
        });
      }
    }
  }
  for (Index v = 0; v < nv; ++v) {
    if (!used[v]) P.add([&] { return "vertex " + str(v) + " is not used by any element"; });
  }

  // Folds: the element angles around an interior vertex sum to 2 pi, around a boundary vertex
  // to its boundary angle. A multiple of 2 pi more means elements overlap there.
  {
    std::vector<double> angle(nv, 0.0);
    const auto add_corners = [&](const auto& v) {
      const std::size_t n = v.size();
      for (std::size_t k = 0; k < n; ++k) {
        angle[v[k]] +=
            ccw_angle(mesh.xy[v[k]], mesh.xy[v[(k + 1) % n]], mesh.xy[v[(k + n - 1) % n]]);
      }
    };
    for (Index t = 0; t < nt; ++t) {
      if (!skip_tri[t]) add_corners(mesh.tri[t]);
    }
    for (Index q = 0; q < nq; ++q) {
      if (!skip_quad[q]) add_corners(mesh.quad[q]);
    }
    for (Index v = 0; v < nv; ++v) {
      if (!used[v] || irregular[v] || !finite[v]) continue;
      double expected = kTwoPi;
      if (on_boundary[v]) {
        if (n_in[v] != 1 || n_out[v] != 1) continue;  // pinch vertex: not checked
        const Vec2 n = mesh.xy[next_of[v]];
        const Vec2 p = mesh.xy[prev_of[v]];
        if (!is_finite(n) || !is_finite(p)) continue;
        expected = ccw_angle(mesh.xy[v], n, p);
        if (expected <= 0.0) expected += kTwoPi;
      }
      if (std::abs(angle[v] - expected) > std::numbers::pi) {
        P.add([&] {
          return "elements overlap around vertex " + str(v) + " (angle sum " +
                 fmt_double(angle[v] * 180.0 / std::numbers::pi) + " degrees, expected " +
                 fmt_double(expected * 180.0 / std::numbers::pi) + ")";
        });
      }
    }
  }

  // The boundary must not cross or touch itself (except loops meeting at a shared vertex).
  {
    std::vector<std::array<std::int32_t, 2>> segs;
    segs.reserve(free_he.size());
    for (const HalfEdge& h : free_he) segs.push_back({h.from(), h.to()});
    if (const auto c = geometry::find_crossing(mesh.xy, segs)) {
      P.add([&] {
        const auto& a = segs[c->first];
        const auto& b = segs[c->second];
        const char* how = c->kind == SegmentIntersection::kProper    ? "cross"
                          : c->kind == SegmentIntersection::kOverlap ? "overlap"
                                                                     : "touch";
        return "boundary edges " + edge_str(a[0], a[1]) + " and " + edge_str(b[0], b[1]) + " " +
               how;
      });
    }
  }
  return check;
}

}  // namespace amesh
