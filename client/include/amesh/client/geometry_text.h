// File: amesh/client/geometry_text.h
//
// The geometry text format (docs/geometry.md) read into a v1::Geometry, the curves a request
// carries in header.geometry. One statement per line, `#` starts a comment:
//
//   point ID X Y              a named point (ID: any word without spaces)
//   segment A B REF           the straight segment from point A to point B
//   arc A M B REF             the circular arc from A through M to B
//   circle CX CY R REF        a full circle, counter-clockwise: a loop by itself
//   spline P1 P2 ... Pn REF   the C2 cubic spline through the points (centripetal knots);
//                             Pn = P1 as a loop's only curve: a closed (periodic) spline
//
// Curves are listed in loop order: each starts at the point where the previous one ended, and
// a loop closes when a curve ends at the loop's first point; the next curve starts a new loop.
// Errors are INVALID_ARGUMENT "NAME:LINE: what", NAME being the file's name.
//
//   auto g = amesh::client::read_geometry_file("wing.geom");
//   if (!g) { std::cerr << g.error().to_string() << "\n"; return 2; }
//   *job.header.mutable_geometry() = *g;
#pragma once

#include <string>

#include "amesh/client/error.h"
#include "amesh/v1/mesh_adapter.pb.h"

namespace amesh::client {

Result<v1::Geometry> parse_geometry(const std::string& text, const std::string& name);
// The file's text parsed (NOT_FOUND naming the path when it cannot be read).
Result<v1::Geometry> read_geometry_file(const std::string& path);

}  // namespace amesh::client
