// File: amesh/mesh/adjacency.cc
//
// build_adjacency(): triangle neighbours from the sorted half-edge table (O(n + nv), no
// hashing), v2t as CSR with the triangles of each vertex in increasing order.
#include <cstdio>
#include <string>

#include "amesh/mesh/edge_table_internal.h"
#include "amesh/mesh/mesh.h"

namespace amesh {
namespace internal {

std::vector<HalfEdge> sorted_half_edges(const Mesh& mesh, const HalfEdgeOptions& options) {
  const std::size_t nv = mesh.xy.size();
  std::vector<HalfEdge> raw;
  std::size_t n = 0;
  if (options.triangles) n += 3 * mesh.tri.size();
  if (options.quads) n += 4 * mesh.quad.size();
  raw.reserve(n);
  const auto push = [&raw](Index a, Index b, Index elem, int local, bool quad) {
    HalfEdge h;
    h.forward = a < b;
    h.lo = h.forward ? a : b;
    h.hi = h.forward ? b : a;
    h.elem = elem;
    h.local = static_cast<std::int8_t>(local);
    h.quad = quad;
    raw.push_back(h);
  };
  if (options.triangles) {
    for (std::size_t t = 0; t < mesh.tri.size(); ++t) {
      if (options.skip_tri != nullptr && (*options.skip_tri)[t]) continue;
      const auto& v = mesh.tri[t];
      for (int j = 0; j < 3; ++j) {
        push(v[kTriEdge[j][0]], v[kTriEdge[j][1]], static_cast<Index>(t), j, false);
      }
    }
  }
  if (options.quads) {
    for (std::size_t q = 0; q < mesh.quad.size(); ++q) {
      if (options.skip_quad != nullptr && (*options.skip_quad)[q]) continue;
      const auto& v = mesh.quad[q];
      for (int j = 0; j < 4; ++j) push(v[j], v[(j + 1) % 4], static_cast<Index>(q), j, true);
    }
  }
  // LSD radix: stable counting sort by hi, then by lo.
  std::vector<HalfEdge> tmp(raw.size());
  std::vector<std::size_t> count(nv + 1);
  const auto pass = [&](std::vector<HalfEdge>& in, std::vector<HalfEdge>& out, auto key) {
    std::fill(count.begin(), count.end(), 0);
    for (const HalfEdge& h : in) ++count[static_cast<std::size_t>(key(h)) + 1];
    for (std::size_t i = 1; i <= nv; ++i) count[i] += count[i - 1];
    for (const HalfEdge& h : in) out[count[static_cast<std::size_t>(key(h))]++] = h;
  };
  pass(raw, tmp, [](const HalfEdge& h) { return h.hi; });
  pass(tmp, raw, [](const HalfEdge& h) { return h.lo; });
  return raw;
}

std::string fmt_double(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string fmt_point(Vec2 p) { return "(" + fmt_double(p.x) + ", " + fmt_double(p.y) + ")"; }

}  // namespace internal

void Mesh::clear_adjacency() {
  tri_nbr.clear();
  tri_nbr_edge.clear();
  v2t_offsets.clear();
  v2t.clear();
}

Status build_adjacency(Mesh& mesh) {
  mesh.clear_adjacency();
  const Index nv = mesh.num_vertices();
  const Index nt = mesh.num_triangles();
  for (Index t = 0; t < nt; ++t) {
    const auto& v = mesh.tri[t];
    for (int k = 0; k < 3; ++k) {
      if (v[k] < 0 || v[k] >= nv) {
        return invalid_argument("build_adjacency: triangle " + std::to_string(t) +
                                ": vertex index " + std::to_string(v[k]) + " out of range [0, " +
                                std::to_string(nv) + ")");
      }
    }
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) {
      return invalid_argument("build_adjacency: triangle " + std::to_string(t) +
                              " repeats a vertex (" + std::to_string(v[0]) + ", " +
                              std::to_string(v[1]) + ", " + std::to_string(v[2]) + ")");
    }
  }
  std::vector<std::array<Index, 3>> nbr(mesh.tri.size(), {kNone, kNone, kNone});
  std::vector<std::array<std::int8_t, 3>> nbr_edge(mesh.tri.size(), {-1, -1, -1});
  const std::vector<internal::HalfEdge> he = internal::sorted_half_edges(mesh, {});
  Status status;
  internal::for_each_edge_run(he, [&](std::span<const internal::HalfEdge> run) {
    if (!status.ok()) return;
    if (run.size() == 2) {
      const internal::HalfEdge& a = run[0];
      const internal::HalfEdge& b = run[1];
      nbr[a.elem][a.local] = b.elem;
      nbr_edge[a.elem][a.local] = b.local;
      nbr[b.elem][b.local] = a.elem;
      nbr_edge[b.elem][b.local] = a.local;
    } else if (run.size() > 2) {
      std::string list;
      for (std::size_t i = 0; i < run.size() && i < 8; ++i) {
        list += (i ? ", " : "") + std::to_string(run[i].elem);
      }
      if (run.size() > 8) list += ", ...";
      status =
          invalid_argument("build_adjacency: edge (" + std::to_string(run[0].lo) + ", " +
                           std::to_string(run[0].hi) + ") is shared by " +
                           std::to_string(run.size()) + " triangles (" + list + "): non-manifold");
    }
  });
  if (!status.ok()) return status;
  // v2t (CSR), triangles in increasing order around each vertex.
  std::vector<Index> offsets(static_cast<std::size_t>(nv) + 1, 0);
  for (const auto& v : mesh.tri) {
    for (Index k : v) ++offsets[static_cast<std::size_t>(k) + 1];
  }
  for (std::size_t i = 1; i < offsets.size(); ++i) offsets[i] += offsets[i - 1];
  std::vector<Index> v2t(3 * mesh.tri.size());
  std::vector<Index> fill(offsets.begin(), offsets.end() - 1);
  for (Index t = 0; t < nt; ++t) {
    for (Index k : mesh.tri[t]) v2t[fill[k]++] = t;
  }
  mesh.tri_nbr = std::move(nbr);
  mesh.tri_nbr_edge = std::move(nbr_edge);
  mesh.v2t_offsets = std::move(offsets);
  mesh.v2t = std::move(v2t);
  return Status();
}

}  // namespace amesh
