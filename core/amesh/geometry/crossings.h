// File: amesh/geometry/crossings.h
//
// find_crossing(): does any pair of segments of a set meet where it should not? Used to check
// that boundary loops are simple and do not cross each other (Domain::validate, check_valid).
// Broad phase: a uniform grid over the segments (each segment registered in the cells its
// pieces of length <= cell size overlap; overfull cells are re-gridded recursively); narrow
// phase: the exact segment_intersection() of predicates.h. About O(n) for boundary-like
// inputs (n segments of comparable length), never worse than O(n^2).
//
//   std::vector<Vec2> pts = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
//   std::vector<std::array<std::int32_t, 2>> segs = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
//   auto c = amesh::geometry::find_crossing(pts, segs);  // bow-tie: segments 0 and 2 cross
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "amesh/geometry/predicates.h"
#include "amesh/geometry/vec2.h"

namespace amesh::geometry {

struct Crossing {
  std::size_t first = 0;  // index into the segment list, first < second
  std::size_t second = 0;
  SegmentIntersection kind = SegmentIntersection::kNone;
};

// The segments are index pairs into `points`. Two segments sharing exactly one endpoint index
// may meet at that shared point only (consecutive edges of a polyline); any other contact —
// a proper crossing, a touch, a collinear overlap, a point repeated under another index — is
// reported. Segments with an out-of-range index or a non-finite end point are ignored (check
// them first). Returns one offending pair (deterministically the same for the same input), or
// nothing.
std::optional<Crossing> find_crossing(std::span<const Vec2> points,
                                      std::span<const std::array<std::int32_t, 2>> segments);

}  // namespace amesh::geometry
