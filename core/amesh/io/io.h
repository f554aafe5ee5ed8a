// File: amesh/io/io.h
//
// Reading and writing meshes and per-vertex fields, the format chosen by file extension:
//   .mesh (Medit ASCII)  .meshb (Medit binary, versions 2 and 3)  .msh (Gmsh 4.1 ASCII)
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

Expected<Mesh> read_mesh(const std::string& path);
Expected<MeshWithFields> read_mesh_with_fields(const std::string& path);

struct WriteOptions {
  int meshb_version = 2;  // .meshb: 2 (32-bit ints, 64-bit reals) or 3 (64-bit offsets)
  // .vtu only: per-cell scalar fields (e.g. "quality_metric", "max_angle"), one value per
  // triangle followed by one per quad.
  std::vector<Field> cell_fields;
};
// Writes `mesh` (and for .msh/.vtu the given per-vertex fields) in the format of `path`.
Status write_mesh(const Mesh& mesh, const std::string& path,
                  const std::vector<Field>& vertex_fields = {}, const WriteOptions& options = {});

// Reads a .sol/.solb. expected_vertices >= 0 checks the vertex count (PARSE_ERROR on mismatch).
Expected<Solution> read_sol(const std::string& path, Index expected_vertices = -1);
Status write_sol(const Solution& sol, const std::string& path);

}  // namespace amesh::io
