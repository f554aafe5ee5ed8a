// File: amesh/mesh/mesh.h
//
// Mesh: a 2D mixed triangle/quad mesh as a struct of arrays, 0-based indices, -1 = none.
//
// Local numbering (drawn once; used everywhere in amesh):
//
//              v2                    Triangle t = (v0, v1, v2), counter-clockwise.
//             /  \                   Local edge j is the edge OPPOSITE vertex j:
//         e1 /    \ e0                 edge j = (v[(j+1)%3], v[(j+2)%3])   (kTriEdge[j])
//           /      \                 tri_nbr[t][j]      = triangle across edge j, or -1
//         v0 ------ v1               tri_nbr_edge[t][j] = that neighbour's local index of the
//              e2                                         same edge (undefined when -1)
//
//   Quad q = (v0, v1, v2, v3), counter-clockwise; quad edge j = (v[j], v[(j+1)%4]).
//   Boundary edge i = (edge[i][0], edge[i][1]), oriented with the domain on its LEFT
//   (outer loops counter-clockwise, holes clockwise), ref edge_ref[i].
//
// Adjacency (tri_nbr, tri_nbr_edge, v2t_offsets/v2t) is derived data: build_adjacency()
// rebuilds it from tri; any edit of tri makes it stale. v2t is CSR: the triangles around
// vertex v are v2t[v2t_offsets[v] .. v2t_offsets[v + 1]).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "amesh/common/status.h"
#include "amesh/geometry/vec2.h"

namespace amesh {

using Index = std::int32_t;
inline constexpr Index kNone = -1;
inline constexpr std::array<std::array<int, 2>, 3> kTriEdge = {{{1, 2}, {2, 0}, {0, 1}}};

struct Mesh {
  // Vertices.
  std::vector<Vec2> xy;
  std::vector<std::int32_t> vertex_ref;  // empty or one per vertex
  // Elements.
  std::vector<std::array<Index, 3>> tri;
  std::vector<std::int32_t> tri_ref;  // empty or one per triangle
  std::vector<std::array<Index, 4>> quad;
  std::vector<std::int32_t> quad_ref;  // empty or one per quad
  // Boundary (and other required) edges with their refs.
  std::vector<std::array<Index, 2>> edge;
  std::vector<std::int32_t> edge_ref;  // empty or one per edge
  // Vertices that must be kept (geometric corners) and other required entities.
  std::vector<Index> corners;
  std::vector<Index> required_vertices;
  std::vector<Index> required_edges;  // indices into `edge`
  // Feature edges (Medit Ridges, indices into `edge`): the boundary is not smoothed across
  // their ends (Domain::from_mesh_boundary makes those ends required points).
  std::vector<Index> ridges;

  // Derived adjacency (see the header comment), filled by build_adjacency().
  std::vector<std::array<Index, 3>> tri_nbr;
  std::vector<std::array<std::int8_t, 3>> tri_nbr_edge;
  std::vector<Index> v2t_offsets;
  std::vector<Index> v2t;

  Index num_vertices() const { return static_cast<Index>(xy.size()); }
  Index num_triangles() const { return static_cast<Index>(tri.size()); }
  Index num_quads() const { return static_cast<Index>(quad.size()); }
  Index num_edges() const { return static_cast<Index>(edge.size()); }
  bool has_adjacency() const { return tri_nbr.size() == tri.size() && !tri.empty(); }
  // Drops the derived adjacency (call after editing tri by hand).
  void clear_adjacency();
};

// Builds tri_nbr, tri_nbr_edge and v2t from tri. Fails (INVALID_ARGUMENT naming the edge)
// when an edge is shared by more than two triangles or a vertex index is out of range.
Status build_adjacency(Mesh& mesh);

// Everything check_valid() found wrong, each with where it is.
struct MeshProblem {
  std::string what;  // "triangle 12 is inverted (signed area -1e-5)"
};
struct MeshCheck {
  bool ok() const { return problems.empty(); }
  std::vector<MeshProblem> problems;  // at most `max_problems` entries
  std::int64_t total_problems = 0;    // all of them, counted
  Status status() const;              // OK, or INVALID_ARGUMENT with the first problems
};

struct CheckOptions {
  bool require_boundary_edges = true;  // every mesh boundary edge must be in `edge`
  int max_problems = 20;
};

// Validity (DESIGN.md §4): indices in range, positive orientation, no zero-area element,
// conformity (each interior edge shared by exactly two elements, consistently oriented),
// adjacency symmetry when adjacency is present, a closed boundary and `edge` matching it,
// corners and required entities in range.
MeshCheck check_valid(const Mesh& mesh, const CheckOptions& options = {});

// Total signed area of triangles and quads (split along v0-v2).
double signed_area(const Mesh& mesh);

// Point location by walking (needs adjacency), exact orientation tests.
struct Location {
  Index triangle = kNone;               // containing triangle, or kNone when outside
  std::array<double, 3> bary{0, 0, 0};  // barycentric coordinates in `triangle`
  // When outside: the nearest boundary triangle and the nearest point of the mesh boundary.
  Index nearest_triangle = kNone;
  Vec2 nearest_point{};
  bool inside() const { return triangle != kNone; }
};
// Walks from `hint` (any triangle, or kNone) towards p; never fails: when the walk leaves the
// mesh or cycles it falls back to a search that always answers for points inside, and gives
// the nearest boundary point for points outside.
Location locate(const Mesh& mesh, Vec2 p, Index hint = kNone);
// (Added notes: triangles only, quads are not searched. The walk costs O(walk length); the
// fallback scans all triangles, O(n): for many queries outside or behind concave boundaries use
// amesh::Locator in mesh/locator.h. Barycentrics sum to 1 up to 2 ulps; a point on an edge or
// vertex gets exact zeros.)

}  // namespace amesh
