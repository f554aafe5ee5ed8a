// File: amesh/io/medit_common.h  (private to core/amesh/io)
//
// What the Medit ASCII (.mesh/.sol) and libMeshb binary (.meshb/.solb) codecs share: keyword
// codes (libMeshb's GmfKwdFmt numbering), the per-entry layout of keywords amesh skips, and the
// conversion of solution entries (types 1 scalar, 2 vector, 3 symmetric tensor) from a file's
// dimension to amesh's 2D fields. In 3D files a vector is (x, y, z) and a symmetric tensor is
// (m11, m12, m22, m13, m23, m33); they are accepted only when planar (z = m13 = m23 = 0).
//
//   int n = medit::sol_disk_size(3, 2);   // 3 values: m11 m12 m22
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace amesh::io::medit {

// libMeshb keyword codes.
inline constexpr int kMeshVersionFormatted = 1;
inline constexpr int kDimension = 3;
inline constexpr int kVertices = 4;
inline constexpr int kEdges = 5;
inline constexpr int kTriangles = 6;
inline constexpr int kQuadrilaterals = 7;
inline constexpr int kCorners = 13;
inline constexpr int kRidges = 14;
inline constexpr int kRequiredVertices = 15;
inline constexpr int kRequiredEdges = 16;
inline constexpr int kEnd = 54;
inline constexpr int kSolAtVertices = 62;

// Solution types of SolAtVertices.
inline constexpr int kSolScalar = 1;
inline constexpr int kSolVector = 2;
inline constexpr int kSolSymTensor = 3;
inline constexpr int kSolMatrix = 4;

// Number of values one entry of a solution of `type` holds in a file of dimension `dim`
// (0 for an unknown type).
int sol_disk_size(int type, int dim);

// Converts one entry (sol_disk_size(type, dim) values at `in`) to amesh's 2D layout at `out`
// (1, 2 or 3 values). False with `why` set when the entry is not planar or the type is one
// amesh does not read (4 = full matrix).
bool sol_to_2d(int type, int dim, const double* in, double* out, std::string* why);

// A keyword that amesh does not store but can skip exactly in an ASCII file.
struct SkipLayout {
  bool counted = true;  // a count follows the keyword (else: one entry, no count)
  int ints = 0;         // integer values per entry
  int reals = 0;        // real values per entry
  int dim_reals = 0;    // groups of `dim` reals per entry
  bool sol = false;     // a solution header (number of types, types) follows the count
};
// The layout of a known libMeshb keyword (case-insensitive name), or nullptr.
const SkipLayout* find_skip_layout(std::string_view name);

}  // namespace amesh::io::medit
