// File: amesh/mesh/edge_table_internal.h  (private to core/amesh/mesh and generate/domain.cc)
//
// The half-edges of a mesh's elements sorted by their undirected edge (lo, hi), in O(n + nv)
// by two stable counting-sort passes. Runs of equal (lo, hi) are the elements sharing an edge:
// one = free (boundary) edge, two = interior edge, more = non-manifold.
//
//   std::vector<HalfEdge> he = sorted_half_edges(mesh, {.quads = true});
//   for_each_edge_run(he, [&](std::span<const HalfEdge> run) { ... });
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "amesh/mesh/mesh.h"

namespace amesh::internal {

struct HalfEdge {
  Index lo = kNone;       // smaller vertex of the edge
  Index hi = kNone;       // larger vertex
  Index elem = kNone;     // triangle or quad index
  std::int8_t local = 0;  // local edge index in the element (mesh.h numbering)
  bool forward = false;   // the element runs lo -> hi along this edge
  bool quad = false;      // elem is a quad
  Index from() const { return forward ? lo : hi; }
  Index to() const { return forward ? hi : lo; }
};

struct HalfEdgeOptions {
  bool triangles = true;
  bool quads = false;
  // Elements to leave out (one flag per triangle / quad), e.g. those with bad indices. Empty:
  // none; the caller guarantees then that every index is in [0, nv).
  const std::vector<char>* skip_tri = nullptr;
  const std::vector<char>* skip_quad = nullptr;
};

std::vector<HalfEdge> sorted_half_edges(const Mesh& mesh, const HalfEdgeOptions& options);

template <typename F>
void for_each_edge_run(const std::vector<HalfEdge>& he, F&& f) {
  std::size_t r = 0;
  while (r < he.size()) {
    std::size_t e = r + 1;
    while (e < he.size() && he[e].lo == he[r].lo && he[e].hi == he[r].hi) ++e;
    f(std::span<const HalfEdge>(he.data() + r, e - r));
    r = e;
  }
}

// Small message helpers (no <format> in GCC 12).
std::string fmt_double(double v);
std::string fmt_point(Vec2 p);

}  // namespace amesh::internal
