// File: amesh/io/io_common.cc
//
// Shared pieces of the io formats: whole-file reading, the buffered writer, error builders and
// the pre-write checks (see io_internal.h).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "amesh/io/io_internal.h"

namespace amesh::io::detail {

Expected<std::string> read_file(const std::string& path) {
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    const int err = errno;
    std::string why = std::strerror(err);
    if (err == ENOENT || err == ENOTDIR) return not_found("cannot open '" + path + "': " + why);
    return io_error("cannot open '" + path + "': " + why);
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    std::fclose(f);
    return io_error("cannot read '" + path + "': it is a directory");
  }
  std::string data;
  // Regular files are read straight into the buffer; pipes and devices by chunks.
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > 0 && size < (std::uintmax_t{1} << 40)) {
    data.resize(static_cast<std::size_t>(size));
    data.resize(std::fread(data.data(), 1, data.size(), f));
  }
  char chunk[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(chunk, 1, sizeof chunk, f);
    data.append(chunk, n);
    if (n < sizeof chunk) break;
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) return io_error("cannot read '" + path + "': " + std::strerror(err));
  return data;
}

Status line_error(const std::string& path, std::int64_t line, const std::string& what) {
  return parse_error(path + ": line " + std::to_string(line) + ": " + what);
}

Status offset_error(const std::string& path, std::int64_t offset, const std::string& what) {
  return parse_error(path + ": byte offset " + std::to_string(offset) + ": " + what);
}

std::string quote_token(std::string_view token) {
  if (token.empty()) return "<end of file>";
  std::string s = "'";
  const std::size_t n = std::min<std::size_t>(token.size(), 40);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    s.push_back(c >= 32 && c < 127 ? static_cast<char>(c) : '?');
  }
  if (token.size() > n) s += "...";
  s += "'";
  return s;
}

std::string fmt_double(double v) {
  char tmp[32];
  auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  return std::string(tmp, r.ptr);
}

OutFile::~OutFile() {
  if (f_) std::fclose(f_);
}

Status OutFile::open(const std::string& path) {
  path_ = path;
  errno = 0;
  f_ = std::fopen(path.c_str(), "wb");
  if (!f_) return io_error("cannot create '" + path + "': " + std::strerror(errno));
  buf_.reserve(1u << 21);
  return {};
}

void OutFile::flush() {
  if (!f_ || buf_.empty()) return;
  if (std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size()) failed_ = true;
  flushed_ += buf_.size();
  buf_.clear();
}

Status OutFile::close() {
  if (!f_) return io_error("'" + path_ + "' is not open");
  flush();
  errno = 0;
  const bool close_failed = std::fclose(f_) != 0;
  f_ = nullptr;
  if (failed_ || close_failed) {
    return io_error("cannot write '" + path_ + "': " + std::strerror(errno ? errno : EIO));
  }
  return {};
}

namespace {

Status check_refs(std::size_t refs, std::size_t n, const char* what) {
  if (refs != 0 && refs != n) {
    return invalid_argument(std::string(what) + " has " + std::to_string(refs) + " refs for " +
                            std::to_string(n) + " entities (must be 0 or equal)");
  }
  return {};
}

template <std::size_t K>
Status check_cells(const std::vector<std::array<Index, K>>& cells, Index nv, const char* what) {
  for (std::size_t i = 0; i < cells.size(); ++i) {
    for (std::size_t j = 0; j < K; ++j) {
      if (cells[i][j] < 0 || cells[i][j] >= nv) {
        return invalid_argument(std::string(what) + " " + std::to_string(i) + ": vertex index " +
                                std::to_string(cells[i][j]) + " out of range [0, " +
                                std::to_string(nv) + ")");
      }
    }
  }
  return {};
}

Status check_list(const std::vector<Index>& list, Index n, const char* what, const char* of) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i] < 0 || list[i] >= n) {
      return invalid_argument(std::string(what) + " " + std::to_string(i) + ": " + of + " index " +
                              std::to_string(list[i]) + " out of range [0, " + std::to_string(n) +
                              ")");
    }
  }
  return {};
}

}  // namespace

Status check_mesh_for_write(const Mesh& mesh) {
  const Index nv = mesh.num_vertices();
  AMESH_RETURN_IF_ERROR(check_refs(mesh.vertex_ref.size(), mesh.xy.size(), "vertex_ref"));
  AMESH_RETURN_IF_ERROR(check_refs(mesh.tri_ref.size(), mesh.tri.size(), "tri_ref"));
  AMESH_RETURN_IF_ERROR(check_refs(mesh.quad_ref.size(), mesh.quad.size(), "quad_ref"));
  AMESH_RETURN_IF_ERROR(check_refs(mesh.edge_ref.size(), mesh.edge.size(), "edge_ref"));
  for (std::size_t i = 0; i < mesh.xy.size(); ++i) {
    if (!std::isfinite(mesh.xy[i].x) || !std::isfinite(mesh.xy[i].y)) {
      return invalid_argument("vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
  AMESH_RETURN_IF_ERROR(check_cells(mesh.tri, nv, "triangle"));
  AMESH_RETURN_IF_ERROR(check_cells(mesh.quad, nv, "quad"));
  AMESH_RETURN_IF_ERROR(check_cells(mesh.edge, nv, "edge"));
  AMESH_RETURN_IF_ERROR(check_list(mesh.corners, nv, "corner", "vertex"));
  AMESH_RETURN_IF_ERROR(check_list(mesh.required_vertices, nv, "required vertex", "vertex"));
  AMESH_RETURN_IF_ERROR(check_list(mesh.required_edges, mesh.num_edges(), "required edge", "edge"));
  AMESH_RETURN_IF_ERROR(check_list(mesh.ridges, mesh.num_edges(), "ridge", "edge"));
  return {};
}

Status check_field_for_write(const Field& field, std::size_t num_entities, const char* what) {
  const int nc = num_components(field.type);
  if (nc == 0) {
    return invalid_argument("field '" + field.name + "' has an unknown type " +
                            std::to_string(static_cast<int>(field.type)));
  }
  const std::size_t expected = num_entities * static_cast<std::size_t>(nc);
  if (field.values.size() != expected) {
    return invalid_argument("field '" + field.name + "' has " +
                            std::to_string(field.values.size()) + " values; " +
                            std::to_string(num_entities) + " " + what + " x " + std::to_string(nc) +
                            " components need " + std::to_string(expected));
  }
  for (std::size_t i = 0; i < field.values.size(); ++i) {
    if (!std::isfinite(field.values[i])) {
      return invalid_argument("field '" + field.name + "': value " + std::to_string(i % nc) +
                              " of entity " + std::to_string(i / nc) + " is not finite");
    }
  }
  return {};
}

}  // namespace amesh::io::detail
