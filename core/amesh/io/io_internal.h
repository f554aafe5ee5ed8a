// File: amesh/io/io_internal.h  (private to core/amesh/io)
//
// What the format files share: whole-file reading, a buffered writer with exact (shortest
// round-trip) number formatting, error builders that name the file and the line / byte offset,
// the checks a mesh or a field must pass before it is written, and the per-format entry points
// that io.cc dispatches to.
//
//   AMESH_ASSIGN_OR_RETURN(std::string text, detail::read_file(path));
//   detail::OutFile out;
//   AMESH_RETURN_IF_ERROR(out.open(path));
//   out.put("Vertices\n").put_int(n).put('\n');
//   AMESH_RETURN_IF_ERROR(out.close());
#pragma once

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "amesh/common/status.h"
#include "amesh/io/io.h"
#include "amesh/mesh/mesh.h"

namespace amesh::io::detail {

// The whole file as bytes. NOT_FOUND when it does not exist, IO_ERROR when it cannot be read;
// both name the path.
Expected<std::string> read_file(const std::string& path);

// PARSE_ERROR "<path>: line <line>: <what>" / "<path>: byte offset <offset>: <what>".
Status line_error(const std::string& path, std::int64_t line, const std::string& what);
Status offset_error(const std::string& path, std::int64_t offset, const std::string& what);
// "'tok'" shortened to a printable excerpt for messages ("<end of file>" when empty).
std::string quote_token(std::string_view token);
// Shortest round-trip text of a double ("0.5", "1e-300", "nan").
std::string fmt_double(double v);

// Buffered output to a file (flushes every ~1 MiB). Numbers are written with std::to_chars:
// doubles in their shortest form that reads back to the same bits.
class OutFile {
 public:
  OutFile() = default;
  OutFile(const OutFile&) = delete;
  OutFile& operator=(const OutFile&) = delete;
  ~OutFile();

  Status open(const std::string& path);  // IO_ERROR naming the path
  OutFile& put(std::string_view s) {
    buf_.append(s);
    maybe_flush();
    return *this;
  }
  OutFile& put(char c) {
    buf_.push_back(c);
    return *this;
  }
  OutFile& put_int(std::int64_t v) {
    char tmp[24];
    auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    buf_.append(tmp, r.ptr);
    maybe_flush();
    return *this;
  }
  OutFile& put_double(double v) {
    char tmp[32];
    auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    buf_.append(tmp, r.ptr);
    maybe_flush();
    return *this;
  }
  // Raw bytes in host byte order (binary formats).
  template <typename T>
  OutFile& put_raw(T v) {
    buf_.append(reinterpret_cast<const char*>(&v), sizeof v);
    maybe_flush();
    return *this;
  }
  std::uint64_t bytes_written() const { return flushed_ + buf_.size(); }
  // Flushes and closes; IO_ERROR naming the path when any write failed.
  Status close();

 private:
  void maybe_flush() {
    if (buf_.size() >= (1u << 20)) flush();
  }
  void flush();

  std::FILE* f_ = nullptr;
  std::string path_;
  std::string buf_;
  std::uint64_t flushed_ = 0;
  bool failed_ = false;
};

// INVALID_ARGUMENT unless every index of `mesh` is in range, every ref array is empty or of
// the right size and every coordinate is finite: what a writer needs to produce a valid file.
Status check_mesh_for_write(const Mesh& mesh);
// INVALID_ARGUMENT unless `field` has num_components(type) finite values per entity.
Status check_field_for_write(const Field& field, std::size_t num_entities, const char* what);

// Per-format entry points (io.cc dispatches by extension).
Expected<Mesh> read_medit_ascii(std::string_view text, const std::string& path);
Expected<Solution> read_sol_ascii(std::string_view text, const std::string& path);
Status write_medit_ascii(const Mesh& mesh, const std::string& path);
Status write_sol_ascii(const Solution& sol, const std::string& path);

Expected<Mesh> read_medit_binary(std::string_view bytes, const std::string& path);
Expected<Solution> read_sol_binary(std::string_view bytes, const std::string& path);
Status write_medit_binary(const Mesh& mesh, const std::string& path, int version);
Status write_sol_binary(const Solution& sol, const std::string& path, int version);

Expected<MeshWithFields> read_gmsh(std::string_view text, const std::string& path);
Status write_gmsh(const Mesh& mesh, const std::vector<Field>& fields, const std::string& path);

Status write_vtu(const Mesh& mesh, const std::vector<Field>& point_fields,
                 const std::vector<Field>& cell_fields, const std::string& path);

}  // namespace amesh::io::detail
