// File: amesh/mesh/locator.h
//
// Locator: point location with a bounded cost for every query, also for points outside the
// mesh or behind a concave boundary. It walks like amesh::locate() and, when the walk leaves
// the mesh, answers from a uniform grid (about one triangle per cell) instead of scanning all
// triangles: the triangles whose bounding box meets p's cell are tested exactly; for points
// outside, the nearest boundary edge is found by searching rings of cells around p.
//
// The locator stores no pointer to the mesh: pass the same, unchanged mesh (with adjacency)
// it was built from. A mesh of another triangle count is detected and answered by the plain
// locate(). Built in O(n); queries allocate nothing and may run concurrently.
//
//   amesh::Locator loc = amesh::Locator::build(mesh);
//   amesh::Location l = loc.locate(mesh, {0.5, 1.2}, hint);  // outside: O(1) expected
#pragma once

#include <vector>

#include "amesh/geometry/vec2.h"
#include "amesh/mesh/mesh.h"

namespace amesh {

class Locator {
 public:
  Locator() = default;
  // Grid over the triangles of `mesh` (which should have adjacency, for the walk and for
  // knowing its boundary edges; without it every triangle edge counts as boundary).
  static Locator build(const Mesh& mesh);

  // The same answer as amesh::locate(mesh, p, hint) (containing triangle and barycentrics,
  // or the nearest boundary triangle and point), at a bounded cost.
  Location locate(const Mesh& mesh, Vec2 p, Index hint = kNone) const;

  bool empty() const { return num_triangles_ == 0; }

 private:
  std::size_t cell_of(Vec2 p, int& ix, int& iy) const;

  Index num_triangles_ = 0;
  Vec2 lo_{}, hi_{};
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<Index> tri_start_, tri_list_;    // triangles whose bbox meets each cell (CSR)
  std::vector<Index> edge_start_, edge_list_;  // boundary edges (3 t + j) meeting each cell
};

}  // namespace amesh
