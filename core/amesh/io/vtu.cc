// File: amesh/io/vtu.cc
//
// VTK XML UnstructuredGrid (.vtu) writing, ASCII data arrays: points with z = 0, triangles
// (VTK type 5) then quads (type 9), point data (the vertex fields; vertex_ref as "vertex_ref"),
// cell data (tri/quad refs as "ref", then WriteOptions::cell_fields, one value per triangle
// followed by one per quad). Vectors are written with 3 components (z = 0), tensors with 9
// (xx xy 0 / xy yy 0 / 0 0 0), which ParaView shows as tensors.
#include "amesh/io/io_internal.h"

namespace amesh::io::detail {
namespace {

std::string xml_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&':
        r += "&amp;";
        break;
      case '<':
        r += "&lt;";
        break;
      case '>':
        r += "&gt;";
        break;
      case '"':
        r += "&quot;";
        break;
      default:
        r.push_back(c);
    }
  }
  return r;
}

void write_field(OutFile& out, const Field& f, std::size_t n) {
  const int nc = num_components(f.type);
  const int vtk_nc = nc == 1 ? 1 : nc == 2 ? 3 : 9;
  out.put("        <DataArray type=\"Float64\" Name=\"").put(xml_escape(f.name));
  out.put("\" NumberOfComponents=\"").put_int(vtk_nc).put("\" format=\"ascii\">\n");
  for (std::size_t i = 0; i < n; ++i) {
    const double* x = f.values.data() + i * nc;
    out.put("          ");
    if (nc == 1) {
      out.put_double(x[0]);
    } else if (nc == 2) {
      out.put_double(x[0]).put(' ').put_double(x[1]).put(" 0");
    } else {
      out.put_double(x[0]).put(' ').put_double(x[1]).put(" 0 ").put_double(x[1]).put(' ');
      out.put_double(x[2]).put(" 0 0 0 0");
    }
    out.put('\n');
  }
  out.put("        </DataArray>\n");
}

void write_int_array(OutFile& out, const char* name, const std::vector<std::int32_t>& a,
                     std::size_t n, std::size_t offset = 0,
                     const std::vector<std::int32_t>* b = nullptr, std::size_t nb = 0) {
  out.put("        <DataArray type=\"Int32\" Name=\"").put(name).put("\" format=\"ascii\">\n");
  for (std::size_t i = 0; i < n; ++i) {
    out.put("          ").put_int(a.empty() ? 0 : a[offset + i]).put('\n');
  }
  if (b) {
    for (std::size_t i = 0; i < nb; ++i)
      out.put("          ").put_int(b->empty() ? 0 : (*b)[i]).put('\n');
  }
  out.put("        </DataArray>\n");
}

}  // namespace

Status write_vtu(const Mesh& mesh, const std::vector<Field>& point_fields,
                 const std::vector<Field>& cell_fields, const std::string& path) {
  AMESH_RETURN_IF_ERROR(check_mesh_for_write(mesh));
  const std::size_t nv = mesh.xy.size(), nt = mesh.tri.size(), nq = mesh.quad.size();
  for (const Field& f : point_fields)
    AMESH_RETURN_IF_ERROR(check_field_for_write(f, nv, "vertices"));
  for (const Field& f : cell_fields) {
    AMESH_RETURN_IF_ERROR(check_field_for_write(f, nt + nq, "cells (triangles then quads)"));
  }
  OutFile out;
  AMESH_RETURN_IF_ERROR(out.open(path));
  out.put("<?xml version=\"1.0\"?>\n");
  out.put(
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n  <UnstructuredGrid>\n");
  out.put("    <Piece NumberOfPoints=\"").put_int(static_cast<std::int64_t>(nv));
  out.put("\" NumberOfCells=\"").put_int(static_cast<std::int64_t>(nt + nq)).put("\">\n");

  out.put("      <PointData>\n");
  if (!mesh.vertex_ref.empty()) write_int_array(out, "vertex_ref", mesh.vertex_ref, nv);
  for (const Field& f : point_fields) write_field(out, f, nv);
  out.put("      </PointData>\n");

  out.put("      <CellData>\n");
  if (!mesh.tri_ref.empty() || !mesh.quad_ref.empty()) {
    write_int_array(out, "ref", mesh.tri_ref, nt, 0, &mesh.quad_ref, nq);
  }
  for (const Field& f : cell_fields) write_field(out, f, nt + nq);
  out.put("      </CellData>\n");

  out.put(
      "      <Points>\n        <DataArray type=\"Float64\" Name=\"Points\" "
      "NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (const Vec2& p : mesh.xy) {
    out.put("          ").put_double(p.x).put(' ').put_double(p.y).put(" 0\n");
  }
  out.put("        </DataArray>\n      </Points>\n");

  out.put(
      "      <Cells>\n        <DataArray type=\"Int32\" Name=\"connectivity\" "
      "format=\"ascii\">\n");
  for (const auto& t : mesh.tri) {
    out.put("          ").put_int(t[0]).put(' ').put_int(t[1]).put(' ').put_int(t[2]).put('\n');
  }
  for (const auto& q : mesh.quad) {
    out.put("          ").put_int(q[0]).put(' ').put_int(q[1]).put(' ').put_int(q[2]).put(' ');
    out.put_int(q[3]).put('\n');
  }
  out.put(
      "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" "
      "format=\"ascii\">\n");
  std::int64_t off = 0;
  for (std::size_t i = 0; i < nt; ++i) out.put("          ").put_int(off += 3).put('\n');
  for (std::size_t i = 0; i < nq; ++i) out.put("          ").put_int(off += 4).put('\n');
  out.put(
      "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" "
      "format=\"ascii\">\n");
  for (std::size_t i = 0; i < nt; ++i) out.put("          5\n");
  for (std::size_t i = 0; i < nq; ++i) out.put("          9\n");
  out.put(
      "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
      "</VTKFile>\n");
  return out.close();
}

}  // namespace amesh::io::detail
