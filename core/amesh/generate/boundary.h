// File: amesh/generate/boundary.h  (internal)
//
// Step 1 of DESIGN.md §2: resample every boundary curve (the polyline between two corners, or
// a whole loop without corners) so that each boundary edge has metric length ~1: the metric arc
// length is integrated on pieces of the polyline refined until each is short in the metric
// (so thin features crossing the boundary are seen), the count is rounded, and the points are
// spread evenly in metric arc length. Corners and edge refs are kept; loops are oriented with
// the domain on their left (outer loops counter-clockwise, holes clockwise).
// A loop with curves (Domain geometry) is measured along its curves instead (Gauss-Legendre on
// parameter pieces, the same refinement), with AdaptOptions::hausd's curvature size: every
// new point is a point of its curve, every curve's start is kept, its edges carry its ref.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "amesh/generate/context.h"
#include "amesh/generate/domain.h"

namespace amesh::gen {

struct BoundaryPoints {
  std::vector<Vec2> xy;
  std::vector<std::uint8_t> corner;
  std::vector<Metric2> met;
  std::vector<LocateHint> hint;
  // Edges (indices into xy) with the domain on their left, and their refs.
  std::vector<std::array<Index, 2>> edges;
  std::vector<std::int32_t> edge_ref;
};

Expected<BoundaryPoints> discretize_boundary(const Domain& domain, Context& ctx);

}  // namespace amesh::gen
