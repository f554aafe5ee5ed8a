// File: amesh/transfer/transfer_internal.h
//
// Private pieces of the transfer, exposed for its tests: the triangulated copy of a mesh,
// convex clipping of a triangle by a triangle, and exact integrals of products of linear
// functions on a convex polygon.
//
//   std::array<Vec2, 9> poly;
//   int n = clip_triangles(k, t, poly.data());        // K ∩ T, counter-clockwise, n = 0 or >= 3
//   double area = polygon_area(poly.data(), n);
#pragma once

#include <array>
#include <span>
#include <string_view>

#include "amesh/common/status.h"
#include "amesh/geometry/vec2.h"
#include "amesh/mesh/mesh.h"

namespace amesh::transfer_internal {

// Largest vertex count of the intersection of two triangles (3 + 3), with room to spare.
inline constexpr int kMaxClip = 9;

// `mesh`'s vertices and triangles, quads split into (v0 v1 v2), (v0 v2 v3), with adjacency.
// INVALID_ARGUMENT naming `what` ("source" / "target") and the element: an index out of range,
// a non-finite coordinate, an element not counter-clockwise. `need_elements`: fail when there
// are none.
Expected<Mesh> triangulated(const Mesh& mesh, std::string_view what, bool need_elements);

// Intersection of the counter-clockwise triangles k and t (Sutherland-Hodgman: k clipped by
// the three half-planes of t). Writes the polygon, counter-clockwise, to out[0 .. n) and
// returns n (0 when the intersection has no area; out needs kMaxClip entries).
int clip_triangles(const std::array<Vec2, 3>& k, const std::array<Vec2, 3>& t, Vec2* out);

// Signed area of a polygon (shoelace).
double polygon_area(const Vec2* p, int n);

// Barycentric coordinates of p in the triangle (a, b, c) (not clamped; they sum to 1 up to
// rounding, the third is 1 - the others).
std::array<double, 3> barycentric(const std::array<Vec2, 3>& tri, Vec2 p);

// out[i][j] += integral over the convex polygon p[0..n) of phi_i^k phi_j^t, where phi^k and
// phi^t are the linear barycentric basis functions of triangles k and t (exact: the polygon is
// fanned into triangles, and the product of two linear functions is integrated exactly on each
// by |S|/12 (sum f_a g_a + sum f_a sum g_a)). Returns the polygon's area.
double add_product_integrals(const Vec2* p, int n, const std::array<Vec2, 3>& k,
                             const std::array<Vec2, 3>& t,
                             std::array<std::array<double, 3>, 3>& out);

}  // namespace amesh::transfer_internal
