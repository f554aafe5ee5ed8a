// File: amesh/io/io.cc
//
// The public io entry points: format by extension, then the codec of that format.
#include "amesh/io/io.h"

#include <new>
#include <stdexcept>
#include <string_view>

#include "amesh/io/io_internal.h"

namespace amesh::io {
namespace {

// The codecs check every count against the file size before allocating; this catches what is
// left (a valid but larger-than-memory file) so that nothing throws out of the API.
template <typename F>
auto guarded(const std::string& path, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    return resource_exhausted("out of memory while handling '" + path + "'");
  } catch (const std::length_error&) {
    return resource_exhausted("out of memory while handling '" + path + "'");
  }
}

Expected<MeshWithFields> read_mesh_with_fields_impl(const std::string& path);
Expected<Format> mesh_format(const std::string& path);
Expected<MeshWithFields> parse_mesh(Format format, std::string_view bytes, const std::string& path);
Expected<Format> sol_format(const std::string& path);
Expected<Solution> parse_sol(Format format, std::string_view bytes, const std::string& path);
Expected<Solution> checked_count(Solution sol, const std::string& path, Index expected_vertices);
Status write_mesh_impl(const Mesh& mesh, const std::string& path,
                       const std::vector<Field>& vertex_fields, const WriteOptions& options);
Expected<Solution> read_sol_impl(const std::string& path, Index expected_vertices);
Status write_sol_impl(const Solution& sol, const std::string& path, const WriteOptions& options);

}  // namespace

int num_components(FieldType type) {
  switch (type) {
    case FieldType::kScalar:
      return 1;
    case FieldType::kVector:
      return 2;
    case FieldType::kTensor:
      return 3;
  }
  return 0;
}

Expected<Format> format_from_path(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of("/\\");
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) {
    return invalid_argument("'" + path + "' has no extension (.mesh .meshb .msh .vtu .sol .solb)");
  }
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  if (ext == "mesh") return Format::kMedit;
  if (ext == "meshb") return Format::kMeditBinary;
  if (ext == "msh") return Format::kGmsh;
  if (ext == "vtu") return Format::kVtu;
  if (ext == "sol") return Format::kSol;
  if (ext == "solb") return Format::kSolBinary;
  return invalid_argument("'" + path + "': unknown extension '." + ext +
                          "' (.mesh .meshb .msh .vtu .sol .solb)");
}

Expected<MeshWithFields> read_mesh_with_fields(const std::string& path) {
  return guarded(path, [&] { return read_mesh_with_fields_impl(path); });
}

Expected<Mesh> read_mesh(const std::string& path) {
  AMESH_ASSIGN_OR_RETURN(MeshWithFields m, read_mesh_with_fields(path));
  return std::move(m.mesh);
}

Expected<MeshWithFields> read_mesh_with_fields_from_memory(std::string_view bytes,
                                                           const std::string& name) {
  return guarded(name, [&]() -> Expected<MeshWithFields> {
    AMESH_ASSIGN_OR_RETURN(Format format, mesh_format(name));
    return parse_mesh(format, bytes, name);
  });
}

Expected<Solution> read_sol_from_memory(std::string_view bytes, const std::string& name,
                                        Index expected_vertices) {
  return guarded(name, [&]() -> Expected<Solution> {
    AMESH_ASSIGN_OR_RETURN(Format format, sol_format(name));
    if (format == Format::kGmsh) {
      AMESH_ASSIGN_OR_RETURN(MeshWithFields m, parse_mesh(format, bytes, name));
      return checked_count(Solution{m.mesh.num_vertices(), std::move(m.fields)}, name,
                           expected_vertices);
    }
    AMESH_ASSIGN_OR_RETURN(Solution sol, parse_sol(format, bytes, name));
    return checked_count(std::move(sol), name, expected_vertices);
  });
}

Status write_mesh(const Mesh& mesh, const std::string& path,
                  const std::vector<Field>& vertex_fields, const WriteOptions& options) {
  return guarded(path, [&] { return write_mesh_impl(mesh, path, vertex_fields, options); });
}

Expected<Solution> read_sol(const std::string& path, Index expected_vertices) {
  return guarded(path, [&] { return read_sol_impl(path, expected_vertices); });
}

Status write_sol(const Solution& sol, const std::string& path) {
  return write_sol(sol, path, WriteOptions{});
}

Status write_sol(const Solution& sol, const std::string& path, const WriteOptions& options) {
  return guarded(path, [&] { return write_sol_impl(sol, path, options); });
}

namespace {

Expected<Format> mesh_format(const std::string& path) {
  AMESH_ASSIGN_OR_RETURN(Format format, format_from_path(path));
  switch (format) {
    case Format::kVtu:
      return unimplemented("'" + path + "': .vtu files are written, not read");
    case Format::kSol:
    case Format::kSolBinary:
      return invalid_argument("'" + path + "' is a solution file; use read_sol");
    default:
      return format;
  }
}

Expected<MeshWithFields> parse_mesh(Format format, std::string_view bytes,
                                    const std::string& path) {
  switch (format) {
    case Format::kGmsh:
      return detail::read_gmsh(bytes, path);
    case Format::kMeditBinary: {
      AMESH_ASSIGN_OR_RETURN(Mesh m, detail::read_medit_binary(bytes, path));
      return MeshWithFields{std::move(m), {}};
    }
    default: {
      AMESH_ASSIGN_OR_RETURN(Mesh m, detail::read_medit_ascii(bytes, path));
      return MeshWithFields{std::move(m), {}};
    }
  }
}

Expected<MeshWithFields> read_mesh_with_fields_impl(const std::string& path) {
  AMESH_ASSIGN_OR_RETURN(Format format, mesh_format(path));
  AMESH_ASSIGN_OR_RETURN(std::string bytes, detail::read_file(path));
  return parse_mesh(format, bytes, path);
}

Status write_mesh_impl(const Mesh& mesh, const std::string& path,
                       const std::vector<Field>& vertex_fields, const WriteOptions& options) {
  AMESH_ASSIGN_OR_RETURN(Format format, format_from_path(path));
  if (!options.cell_fields.empty() && format != Format::kVtu) {
    return invalid_argument("'" + path + "': cell fields are written to .vtu files only");
  }
  switch (format) {
    case Format::kMedit:
      return detail::write_medit_ascii(mesh, path);
    case Format::kMeditBinary:
      return detail::write_medit_binary(mesh, path, options.meshb_version);
    case Format::kGmsh:
      return detail::write_gmsh(mesh, vertex_fields, path);
    case Format::kVtu:
      return detail::write_vtu(mesh, vertex_fields, options.cell_fields, path);
    case Format::kSol:
    case Format::kSolBinary:
      return invalid_argument("'" + path + "' is a solution file; use write_sol");
  }
  return internal_error("unhandled format");
}

Expected<Format> sol_format(const std::string& path) {
  AMESH_ASSIGN_OR_RETURN(Format format, format_from_path(path));
  if (format != Format::kSol && format != Format::kSolBinary && format != Format::kGmsh) {
    return invalid_argument("'" + path + "' is not a solution file (.sol .solb .msh)");
  }
  return format;
}

Expected<Solution> parse_sol(Format format, std::string_view bytes, const std::string& path) {
  if (format == Format::kSol) return detail::read_sol_ascii(bytes, path);
  return detail::read_sol_binary(bytes, path);
}

Expected<Solution> checked_count(Solution sol, const std::string& path, Index expected_vertices) {
  if (expected_vertices >= 0 && sol.num_vertices != expected_vertices) {
    return parse_error(path + ": " + std::to_string(sol.num_vertices) +
                       " solution values per field, the mesh has " +
                       std::to_string(expected_vertices) + " vertices");
  }
  return sol;
}

Expected<Solution> read_sol_impl(const std::string& path, Index expected_vertices) {
  AMESH_ASSIGN_OR_RETURN(Format format, sol_format(path));
  if (format == Format::kGmsh) {
    AMESH_ASSIGN_OR_RETURN(MeshWithFields m, read_mesh_with_fields_impl(path));
    return checked_count(Solution{m.mesh.num_vertices(), std::move(m.fields)}, path,
                         expected_vertices);
  }
  AMESH_ASSIGN_OR_RETURN(std::string bytes, detail::read_file(path));
  AMESH_ASSIGN_OR_RETURN(Solution sol, parse_sol(format, bytes, path));
  return checked_count(std::move(sol), path, expected_vertices);
}

Status write_sol_impl(const Solution& sol, const std::string& path, const WriteOptions& options) {
  AMESH_ASSIGN_OR_RETURN(Format format, format_from_path(path));
  if (format == Format::kSol) return detail::write_sol_ascii(sol, path);
  if (format == Format::kSolBinary) {
    return detail::write_sol_binary(sol, path, options.meshb_version);
  }
  return invalid_argument("'" + path + "': solutions are written to .sol or .solb files " +
                          "(fields of a .msh/.vtu go through write_mesh)");
}

}  // namespace
}  // namespace amesh::io
