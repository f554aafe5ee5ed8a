// File: amesh/io/medit_common.cc
//
// Solution-type conversion and the table of skippable Medit keywords (see medit_common.h).
// The layouts follow libMeshb's keyword format table (i = integer, r = real, d = dimension).
#include "amesh/io/medit_common.h"

#include <iterator>

#include "amesh/io/io_internal.h"
#include "amesh/io/text_cursor.h"

namespace amesh::io::medit {

int sol_disk_size(int type, int dim) {
  switch (type) {
    case kSolScalar:
      return 1;
    case kSolVector:
      return dim;
    case kSolSymTensor:
      return dim * (dim + 1) / 2;
    case kSolMatrix:
      return dim * dim;
    default:
      return 0;
  }
}

bool sol_to_2d(int type, int dim, const double* in, double* out, std::string* why) {
  switch (type) {
    case kSolScalar:
      out[0] = in[0];
      return true;
    case kSolVector:
      if (dim == 3 && in[2] != 0.0) {
        *why = "3D vector with z = " + detail::fmt_double(in[2]) + " (only planar data is read)";
        return false;
      }
      out[0] = in[0];
      out[1] = in[1];
      return true;
    case kSolSymTensor:
      // 2D: m11 m12 m22; 3D: m11 m12 m22 m13 m23 m33.
      if (dim == 3 && (in[3] != 0.0 || in[4] != 0.0)) {
        *why = "3D tensor with m13 = " + detail::fmt_double(in[3]) +
               ", m23 = " + detail::fmt_double(in[4]) +
               " (only planar tensors, m13 = m23 = 0, are read)";
        return false;
      }
      out[0] = in[0];
      out[1] = in[1];
      out[2] = in[2];
      return true;
    case kSolMatrix:
      *why = "solution type 4 (full matrix) is not supported (1 scalar, 2 vector, 3 tensor)";
      return false;
    default:
      *why = "unknown solution type " + std::to_string(type);
      return false;
  }
}

namespace {

struct NamedLayout {
  const char* name;
  SkipLayout layout;
};

// {counted, ints, reals, dim_reals, sol}
const NamedLayout kSkippable[] = {
    {"RequiredTriangles", {true, 1, 0, 0, false}},
    {"RequiredQuadrilaterals", {true, 1, 0, 0, false}},
    {"Tetrahedra", {true, 5, 0, 0, false}},
    {"Prisms", {true, 7, 0, 0, false}},
    {"Hexahedra", {true, 9, 0, 0, false}},
    {"Pyramids", {true, 6, 0, 0, false}},
    {"EdgesP2", {true, 4, 0, 0, false}},
    {"TrianglesP2", {true, 7, 0, 0, false}},
    {"QuadrilateralsQ2", {true, 10, 0, 0, false}},
    {"TangentAtEdgeVertices", {true, 3, 0, 0, false}},
    {"NormalAtVertices", {true, 2, 0, 0, false}},
    {"NormalAtTriangleVertices", {true, 3, 0, 0, false}},
    {"NormalAtQuadrilateralVertices", {true, 4, 0, 0, false}},
    {"TangentAtVertices", {true, 2, 0, 0, false}},
    {"Normals", {true, 0, 0, 1, false}},
    {"Tangents", {true, 0, 0, 1, false}},
    {"VerticesOnGeometricVertices", {true, 2, 0, 0, false}},
    {"VerticesOnGeometricEdges", {true, 2, 2, 0, false}},
    {"VerticesOnGeometricTriangles", {true, 2, 3, 0, false}},
    {"VerticesOnGeometricQuadrilaterals", {true, 2, 3, 0, false}},
    {"EdgesOnGeometricEdges", {true, 2, 0, 0, false}},
    {"AngleOfCornerBound", {false, 0, 1, 0, false}},
    {"Iterations", {false, 1, 0, 0, false}},
    {"Time", {false, 0, 1, 0, false}},
    {"SolAtEdges", {true, 0, 0, 0, true}},
    {"SolAtTriangles", {true, 0, 0, 0, true}},
    {"SolAtQuadrilaterals", {true, 0, 0, 0, true}},
    {"SolAtTetrahedra", {true, 0, 0, 0, true}},
    {"SolAtPrisms", {true, 0, 0, 0, true}},
    {"SolAtHexahedra", {true, 0, 0, 0, true}},
    {"SolAtPyramids", {true, 0, 0, 0, true}},
};

}  // namespace

const SkipLayout* find_skip_layout(std::string_view name) {
  for (const NamedLayout& k : kSkippable) {
    if (detail::iequals(name, k.name)) return &k.layout;
  }
  return nullptr;
}

}  // namespace amesh::io::medit
