// File: amesh/io/io.h
//
// Reading and writing meshes and per-vertex fields, the format chosen by file extension:
//   .mesh (Medit ASCII)  .meshb (libMeshb binary: read v1-4, written v2-4)  .msh (Gmsh 4.1 ASCII)
//   .vtu (VTK XML, write only)        fields: .sol (ASCII) / .solb (binary), Gmsh NodeData.
// A bad file gives PARSE_ERROR naming the problem and the line (ASCII) or byte offset
// (binary); nothing reads out of bounds, and declared counts are checked against the file
// size before anything is allocated.
//
//   AMESH_ASSIGN_OR_RETURN(amesh::Mesh m, amesh::io::read_mesh("bg.mesh"));
//   AMESH_ASSIGN_OR_RETURN(amesh::io::Solution s, amesh::io::read_sol("bg.sol", m.num_vertices()));
//   AMESH_RETURN_IF_ERROR(amesh::io::write_mesh(m, "out.vtu"));
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "amesh/common/status.h"
#include "amesh/mesh/mesh.h"

namespace amesh::io {

enum class Format { kMedit, kMeditBinary, kGmsh, kVtu, kSol, kSolBinary };
// By extension; NOT_FOUND-free: INVALID_ARGUMENT for an unknown extension.
Expected<Format> format_from_path(const std::string& path);

// Kinds of per-vertex field, as in Medit's SolAtVertices.
enum class FieldType {
  kScalar = 1,  // one value per vertex
  kVector = 2,  // 2 values per vertex
  kTensor = 3,  // symmetric 2x2 tensor, 3 values per vertex in Medit's 2D order m11 m12 m22
};
int num_components(FieldType type);

struct Field {
  std::string name;  // from Gmsh's NodeData string tag; "sol<i>" for Medit files
  FieldType type = FieldType::kScalar;
  std::vector<double> values;  // num_components(type) per vertex, vertex-major
};

// The per-vertex fields of a .sol/.solb file (or of a Gmsh file's NodeData).
struct Solution {
  Index num_vertices = 0;
  std::vector<Field> fields;
};

// A mesh file with the per-vertex fields that came in it (Gmsh NodeData); Medit meshes
// carry none (their fields live in a .sol beside them).
struct MeshWithFields {
  Mesh mesh;
  std::vector<Field> fields;
};

// Reads .mesh / .meshb / .msh. Refs are filled (zeros where the file has none) except
// vertex_ref from a .msh, which is set only when a corner has a nonzero physical tag. A .msh
// element's ref is the first physical tag of its entity (0 without one); vertices are
// numbered by increasing node tag. Medit's Corners, RequiredVertices, RequiredEdges and Ridges
// are kept in Mesh's lists of the same names. Orientation is kept as in the file.
Expected<Mesh> read_mesh(const std::string& path);
Expected<MeshWithFields> read_mesh_with_fields(const std::string& path);

// read_mesh_with_fields / read_sol of bytes already in memory (an upload, a fuzzer's input):
// `name` stands for the path, picking the format by its extension and naming it in errors.
Expected<MeshWithFields> read_mesh_with_fields_from_memory(std::string_view bytes,
                                                           const std::string& name);
Expected<Solution> read_sol_from_memory(std::string_view bytes, const std::string& name,
                                        Index expected_vertices = -1);

struct WriteOptions {
  // .meshb/.solb: 2 (32-bit ints, 64-bit reals), 3 (64-bit offsets) or 4 (64-bit ints too).
  int meshb_version = 2;
  // .vtu only: per-cell scalar fields (e.g. "quality_metric", "max_angle"), one value per
  // triangle followed by one per quad.
  std::vector<Field> cell_fields;
};
// Writes `mesh` (and for .msh/.vtu the given per-vertex fields; Medit files carry none, use
// write_sol) in the format of `path`. INVALID_ARGUMENT when an index is out of range, a ref
// array has the wrong size, a value is not finite or a field has the wrong size; IO_ERROR
// naming the path when the file cannot be written. Numbers are written in their shortest form
// that reads back to the same double.
// What each format keeps: Medit (.mesh/.meshb) everything but the adjacency; Gmsh keeps
// vertices, cells, edges and their refs, corners (as point elements, with their vertex_ref),
// not the refs of other vertices nor required entities and ridges; .vtu is for viewing.
Status write_mesh(const Mesh& mesh, const std::string& path,
                  const std::vector<Field>& vertex_fields = {}, const WriteOptions& options = {});

// Reads a .sol/.solb (fields named "sol0", "sol1", ...; a 3D file is read when planar), or the
// NodeData of a .msh. expected_vertices >= 0 checks the vertex count (PARSE_ERROR on mismatch).
// Values are not judged (a type-3 field need not be SPD); NaN/inf is a PARSE_ERROR.
Expected<Solution> read_sol(const std::string& path, Index expected_vertices = -1);
// Writes a .sol/.solb (all fields in one SolAtVertices block); .solb uses version 2.
Status write_sol(const Solution& sol, const std::string& path);
// Same, .solb in options.meshb_version (2, 3 or 4).
Status write_sol(const Solution& sol, const std::string& path, const WriteOptions& options);

}  // namespace amesh::io
