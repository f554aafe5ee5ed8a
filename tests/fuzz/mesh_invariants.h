// File: tests/fuzz/mesh_invariants.h
//
// What every mesh a reader accepts must satisfy, whatever the bytes were: indices in range,
// ref arrays empty or one per entity, finite coordinates. A reader that answers OK with less is
// a bug (the callers index with these numbers), so the harness aborts and libFuzzer reports it.
//
//   if (auto m = amesh::io::read_mesh_with_fields_from_memory(bytes, "x.mesh"); m)
//     amesh::fuzz::check_mesh(m->mesh);
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "amesh/io/io.h"
#include "amesh/mesh/mesh.h"

namespace amesh::fuzz {

[[noreturn]] inline void fail(const char* what) {
  std::fprintf(stderr, "mesh invariant broken: %s\n", what);
  std::abort();
}

template <typename Cells>
void check_indices(const Cells& cells, Index n, const char* what) {
  for (const auto& c : cells)
    for (Index v : c)
      if (v < 0 || v >= n) fail(what);
}

template <typename Refs>
void check_refs(const Refs& refs, std::size_t n, const char* what) {
  if (!refs.empty() && refs.size() != n) fail(what);
}

inline void check_mesh(const Mesh& m) {
  const Index nv = m.num_vertices();
  for (const Vec2& p : m.xy)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) fail("non-finite coordinate");
  check_indices(m.tri, nv, "triangle vertex out of range");
  check_indices(m.quad, nv, "quad vertex out of range");
  check_indices(m.edge, nv, "edge vertex out of range");
  for (Index v : m.corners)
    if (v < 0 || v >= nv) fail("corner out of range");
  for (Index v : m.required_vertices)
    if (v < 0 || v >= nv) fail("required vertex out of range");
  for (Index e : m.required_edges)
    if (e < 0 || e >= m.num_edges()) fail("required edge out of range");
  check_refs(m.vertex_ref, m.xy.size(), "vertex_ref size");
  check_refs(m.tri_ref, m.tri.size(), "tri_ref size");
  check_refs(m.quad_ref, m.quad.size(), "quad_ref size");
  check_refs(m.edge_ref, m.edge.size(), "edge_ref size");
}

inline void check_fields(const std::vector<io::Field>& fields, std::size_t num_vertices) {
  for (const io::Field& f : fields) {
    const int k = io::num_components(f.type);
    if (k == 0) fail("field of unknown type");
    if (f.values.size() != static_cast<std::size_t>(k) * num_vertices) fail("field size");
    for (double v : f.values)
      if (!std::isfinite(v)) fail("non-finite field value");
  }
}

}  // namespace amesh::fuzz
