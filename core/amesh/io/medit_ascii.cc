// File: amesh/io/medit_ascii.cc
//
// Medit ASCII .mesh / .sol, reading and writing. Keywords are case-insensitive, '#' starts a
// comment, indices are 1-based on disk and 0-based in memory. Read: MeshVersionFormatted 1-4,
// Dimension 2 (or 3 when every z is 0), Vertices, Edges, Triangles, Quadrilaterals (with refs),
// Corners, RequiredVertices, RequiredEdges, Ridges, SolAtVertices (types 1, 2, 3; several per line)
// and End; other libMeshb keywords are skipped by their counted layout, unknown ones up to the next
// word. Every count is checked against the bytes left before anything is allocated.
#include <cmath>

#include "amesh/io/io_internal.h"
#include "amesh/io/medit_common.h"
#include "amesh/io/text_cursor.h"

namespace amesh::io::detail {
namespace {

constexpr std::int64_t kMaxCount = 0x7fffffff;

bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

struct Parsed {
  int version = 0;
  int dim = 0;
  Mesh mesh;
  bool have_vertices = false, have_edges = false, have_tris = false, have_quads = false;
  bool have_corners = false, have_reqv = false, have_reqe = false, have_ridges = false;
  bool have_sol = false;
  Solution sol;
};

class AsciiParser {
 public:
  AsciiParser(std::string_view text, const std::string& path) : c_(text, true), path_(path) {}
  Status run();
  Parsed& result() { return r_; }

 private:
  Status err(const std::string& what) const { return line_error(path_, c_.line(), what); }
  std::string where(const char* kw, std::int64_t entry, std::int64_t count) const {
    return std::string(kw) + " entry " + std::to_string(entry + 1) + " of " + std::to_string(count);
  }
  Status number_error(TextCursor::Result res, const std::string& ctx, const char* expected) {
    if (res == TextCursor::kEnd) return err("unexpected end of file in " + ctx);
    std::string msg = ctx + ": expected " + expected + ", found " + quote_token(c_.last_token());
    if (!c_.last_token().empty() && is_alpha(c_.last_token()[0])) {
      msg += " (the declared count is larger than the data?)";
    }
    return err(msg);
  }
  Status read_int(const char* kw, std::int64_t entry, std::int64_t count, std::int64_t& v) {
    auto res = c_.read_int(v);
    if (res != TextCursor::kOk) return number_error(res, where(kw, entry, count), "an integer");
    return {};
  }
  Status read_ref(const char* kw, std::int64_t entry, std::int64_t count, std::int32_t& ref) {
    std::int64_t v;
    AMESH_RETURN_IF_ERROR(read_int(kw, entry, count, v));
    if (v < INT32_MIN || v > INT32_MAX) {
      return err(where(kw, entry, count) + ": ref " + std::to_string(v) + " does not fit 32 bits");
    }
    ref = static_cast<std::int32_t>(v);
    return {};
  }
  Status read_real(const char* kw, std::int64_t entry, std::int64_t count, double& v) {
    auto res = c_.read_double(v);
    if (res != TextCursor::kOk) return number_error(res, where(kw, entry, count), "a number");
    if (!std::isfinite(v)) {
      return err(where(kw, entry, count) + ": non-finite value " + quote_token(c_.last_token()));
    }
    return {};
  }
  // A 1-based index on disk -> 0-based; checked against `bound` when known (> 0 or known).
  Status read_index(const char* kw, std::int64_t entry, std::int64_t count, bool bound_known,
                    std::int64_t bound, const char* of, Index& out) {
    std::int64_t v;
    AMESH_RETURN_IF_ERROR(read_int(kw, entry, count, v));
    if (v == 0) {
      return err(where(kw, entry, count) + ": " + of +
                 " index 0 is invalid (Medit indices start at 1)");
    }
    const std::int64_t hi = bound_known ? bound : kMaxCount;
    if (v < 1 || v > hi) {
      return err(where(kw, entry, count) + ": " + of + " index " + std::to_string(v) +
                 " out of range [1, " + std::to_string(hi) + "]");
    }
    out = static_cast<Index>(v - 1);
    return {};
  }
  Status read_count(const char* kw, std::int64_t tokens_per_entry, std::int64_t& n) {
    auto res = c_.read_int(n);
    if (res != TextCursor::kOk) {
      return number_error(res, std::string(kw) + " count", "an integer count");
    }
    if (n < 0 || n > kMaxCount) {
      return err(std::string(kw) + ": invalid count " + std::to_string(n));
    }
    // Each value takes at least one character and one separator.
    const std::int64_t room = static_cast<std::int64_t>(c_.remaining() + 1) / 2;
    if (tokens_per_entry > 0 && n > room / tokens_per_entry) {
      return err(std::string(kw) + ": declared count " + std::to_string(n) + " needs at least " +
                 std::to_string(n * tokens_per_entry) + " values but only " +
                 std::to_string(c_.remaining()) + " bytes remain (truncated file or wrong count)");
    }
    return {};
  }
  Status need_dim(const char* kw) {
    if (r_.dim == 0) return err(std::string(kw) + " before Dimension (missing Dimension?)");
    return {};
  }
  Status once(bool& seen, const char* kw) {
    if (seen) return err("second " + std::string(kw) + " block (only one is allowed)");
    seen = true;
    return {};
  }

  Status read_vertices();
  template <std::size_t K>
  Status read_cells(const char* kw, std::vector<std::array<Index, K>>& cells,
                    std::vector<std::int32_t>& refs, std::int64_t& deferred_line);
  Status read_list(const char* kw, std::vector<Index>& list, bool bound_known, std::int64_t bound,
                   const char* of, std::int64_t& deferred_line);
  Status read_sol();
  Status skip_layout(const char* kw, const medit::SkipLayout& layout);
  void skip_unknown();
  Status check_deferred();

  TextCursor c_;
  const std::string& path_;
  Parsed r_;
  std::int64_t edges_line_ = 0, tris_line_ = 0, quads_line_ = 0, corners_line_ = 0, reqv_line_ = 0,
               reqe_line_ = 0, ridges_line_ = 0;
};

Status AsciiParser::read_vertices() {
  AMESH_RETURN_IF_ERROR(need_dim("Vertices"));
  AMESH_RETURN_IF_ERROR(once(r_.have_vertices, "Vertices"));
  std::int64_t n;
  AMESH_RETURN_IF_ERROR(read_count("Vertices", r_.dim + 1, n));
  Mesh& m = r_.mesh;
  m.xy.resize(static_cast<std::size_t>(n));
  m.vertex_ref.resize(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    double x, y;
    AMESH_RETURN_IF_ERROR(read_real("Vertices", i, n, x));
    AMESH_RETURN_IF_ERROR(read_real("Vertices", i, n, y));
    if (r_.dim == 3) {
      double z;
      AMESH_RETURN_IF_ERROR(read_real("Vertices", i, n, z));
      if (z != 0.0) {
        return err(where("Vertices", i, n) + ": z = " + fmt_double(z) +
                   "; only planar meshes (Dimension 3 with every z = 0) are read");
      }
    }
    m.xy[i] = {x, y};
    AMESH_RETURN_IF_ERROR(read_ref("Vertices", i, n, m.vertex_ref[i]));
  }
  return {};
}

template <std::size_t K>
Status AsciiParser::read_cells(const char* kw, std::vector<std::array<Index, K>>& cells,
                               std::vector<std::int32_t>& refs, std::int64_t& deferred_line) {
  const std::int64_t block_line = c_.line();
  std::int64_t n;
  AMESH_RETURN_IF_ERROR(read_count(kw, K + 1, n));
  if (!r_.have_vertices) deferred_line = block_line;
  const std::int64_t nv = r_.mesh.num_vertices();
  cells.resize(static_cast<std::size_t>(n));
  refs.resize(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < K; ++j) {
      AMESH_RETURN_IF_ERROR(read_index(kw, i, n, r_.have_vertices, nv, "vertex", cells[i][j]));
    }
    AMESH_RETURN_IF_ERROR(read_ref(kw, i, n, refs[i]));
  }
  return {};
}

Status AsciiParser::read_list(const char* kw, std::vector<Index>& list, bool bound_known,
                              std::int64_t bound, const char* of, std::int64_t& deferred_line) {
  const std::int64_t block_line = c_.line();
  std::int64_t n;
  AMESH_RETURN_IF_ERROR(read_count(kw, 1, n));
  if (!bound_known) deferred_line = block_line;
  list.resize(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    AMESH_RETURN_IF_ERROR(read_index(kw, i, n, bound_known, bound, of, list[i]));
  }
  return {};
}

Status AsciiParser::read_sol() {
  AMESH_RETURN_IF_ERROR(need_dim("SolAtVertices"));
  AMESH_RETURN_IF_ERROR(once(r_.have_sol, "SolAtVertices"));
  std::int64_t n, ntypes;
  // The count is checked once the entry size is known.
  auto res = c_.read_int(n);
  if (res != TextCursor::kOk) return number_error(res, "SolAtVertices count", "an integer count");
  if (n < 0 || n > kMaxCount) return err("SolAtVertices: invalid count " + std::to_string(n));
  res = c_.read_int(ntypes);
  if (res != TextCursor::kOk) {
    return number_error(res, "SolAtVertices header", "the number of solution types");
  }
  if (ntypes < 1 || ntypes > 1000) {
    return err("SolAtVertices: invalid number of solution types " + std::to_string(ntypes));
  }
  std::vector<int> types(static_cast<std::size_t>(ntypes));
  std::int64_t entry_size = 0;
  for (std::int64_t k = 0; k < ntypes; ++k) {
    std::int64_t t;
    res = c_.read_int(t);
    if (res != TextCursor::kOk) return number_error(res, "SolAtVertices header", "a type");
    const int size = (t >= 1 && t <= 4) ? medit::sol_disk_size(static_cast<int>(t), r_.dim) : 0;
    std::string why;
    double probe[9] = {}, out[3];
    if (size == 0 || !medit::sol_to_2d(static_cast<int>(t), 2, probe, out, &why)) {
      if (why.empty()) why = "unknown solution type " + std::to_string(t);
      return err("SolAtVertices field " + std::to_string(k + 1) + ": " + why);
    }
    types[k] = static_cast<int>(t);
    entry_size += size;
  }
  const std::int64_t room = static_cast<std::int64_t>(c_.remaining() + 1) / 2;
  if (n > room / entry_size) {
    return err("SolAtVertices: declared count " + std::to_string(n) + " needs at least " +
               std::to_string(n * entry_size) + " values but only " +
               std::to_string(c_.remaining()) + " bytes remain (truncated file or wrong count)");
  }
  Solution& sol = r_.sol;
  sol.num_vertices = static_cast<Index>(n);
  sol.fields.resize(types.size());
  for (std::size_t k = 0; k < types.size(); ++k) {
    sol.fields[k].name = "sol" + std::to_string(k);
    sol.fields[k].type = static_cast<FieldType>(types[k]);
    sol.fields[k].values.reserve(static_cast<std::size_t>(n) * num_components(sol.fields[k].type));
  }
  double in[9], out[3];
  for (std::int64_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < types.size(); ++k) {
      const int size = medit::sol_disk_size(types[k], r_.dim);
      for (int j = 0; j < size; ++j) {
        AMESH_RETURN_IF_ERROR(read_real("SolAtVertices", i, n, in[j]));
      }
      std::string why;
      if (!medit::sol_to_2d(types[k], r_.dim, in, out, &why)) {
        return err(where("SolAtVertices", i, n) + ", field " + std::to_string(k + 1) + ": " + why);
      }
      const int nc = num_components(sol.fields[k].type);
      sol.fields[k].values.insert(sol.fields[k].values.end(), out, out + nc);
    }
  }
  return {};
}

Status AsciiParser::skip_layout(const char* kw, const medit::SkipLayout& layout) {
  std::int64_t n = 1;
  std::int64_t per = layout.ints + layout.reals + layout.dim_reals * r_.dim;
  if (layout.dim_reals > 0) AMESH_RETURN_IF_ERROR(need_dim(kw));
  if (layout.counted) AMESH_RETURN_IF_ERROR(read_count(kw, 0, n));
  if (layout.sol) {
    AMESH_RETURN_IF_ERROR(need_dim(kw));
    std::int64_t ntypes, t;
    auto res = c_.read_int(ntypes);
    if (res != TextCursor::kOk) return number_error(res, std::string(kw) + " header", "a count");
    if (ntypes < 1 || ntypes > 1000) return err(std::string(kw) + ": invalid number of types");
    for (std::int64_t k = 0; k < ntypes; ++k) {
      res = c_.read_int(t);
      if (res != TextCursor::kOk) return number_error(res, std::string(kw) + " header", "a type");
      const int size = (t >= 1 && t <= 4) ? medit::sol_disk_size(static_cast<int>(t), r_.dim) : 0;
      if (size == 0) return err(std::string(kw) + ": unknown solution type " + std::to_string(t));
      per += size;
    }
  }
  const std::int64_t room = static_cast<std::int64_t>(c_.remaining() + 1) / 2;
  if (per > 0 && n > room / per) {
    return err(std::string(kw) + ": declared count " + std::to_string(n) +
               " exceeds what the rest of the file can hold");
  }
  for (std::int64_t i = 0; i < n; ++i) {
    for (std::int64_t j = 0; j < per; ++j) {
      double v;
      auto res = c_.read_double(v);
      if (res != TextCursor::kOk) return number_error(res, where(kw, i, n), "a number");
    }
  }
  return {};
}

void AsciiParser::skip_unknown() {
  for (;;) {
    std::string_view t = c_.peek();
    if (t.empty() || is_alpha(t[0])) return;
    c_.token();
  }
}

Status AsciiParser::check_deferred() {
  const Mesh& m = r_.mesh;
  const Index nv = m.num_vertices();
  auto bad = [&](std::int64_t line, const char* kw, std::size_t entry, Index v, Index bound,
                 const char* of) {
    return line_error(path_, line,
                      std::string(kw) + " block (read before its targets), entry " +
                          std::to_string(entry + 1) + ": " + of + " index " +
                          std::to_string(v + 1) + " out of range [1, " + std::to_string(bound) +
                          "]");
  };
  auto cells = [&](const auto& list, std::int64_t line, const char* kw) -> Status {
    if (line == 0) return {};
    for (std::size_t i = 0; i < list.size(); ++i) {
      for (Index v : list[i]) {
        if (v >= nv) return bad(line, kw, i, v, nv, "vertex");
      }
    }
    return {};
  };
  auto flat = [&](const std::vector<Index>& list, std::int64_t line, const char* kw, Index bound,
                  const char* of) -> Status {
    if (line == 0) return {};
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (list[i] >= bound) return bad(line, kw, i, list[i], bound, of);
    }
    return {};
  };
  AMESH_RETURN_IF_ERROR(cells(m.edge, edges_line_, "Edges"));
  AMESH_RETURN_IF_ERROR(cells(m.tri, tris_line_, "Triangles"));
  AMESH_RETURN_IF_ERROR(cells(m.quad, quads_line_, "Quadrilaterals"));
  AMESH_RETURN_IF_ERROR(flat(m.corners, corners_line_, "Corners", nv, "vertex"));
  AMESH_RETURN_IF_ERROR(flat(m.required_vertices, reqv_line_, "RequiredVertices", nv, "vertex"));
  AMESH_RETURN_IF_ERROR(flat(m.required_edges, reqe_line_, "RequiredEdges", m.num_edges(), "edge"));
  AMESH_RETURN_IF_ERROR(flat(m.ridges, ridges_line_, "Ridges", m.num_edges(), "edge"));
  return {};
}

Status AsciiParser::run() {
  // The first word must be MeshVersionFormatted: this rejects other formats and garbage early.
  std::string_view first = c_.token();
  if (!iequals(first, "MeshVersionFormatted")) {
    if (first.empty()) return err("empty file: expected MeshVersionFormatted");
    return err("not a Medit file: expected MeshVersionFormatted, found " + quote_token(first));
  }
  std::int64_t v;
  auto res = c_.read_int(v);
  if (res != TextCursor::kOk) return number_error(res, "MeshVersionFormatted", "a version");
  if (v < 1 || v > 4) {
    return err("unsupported MeshVersionFormatted " + std::to_string(v) + " (expected 1 to 4)");
  }
  r_.version = static_cast<int>(v);
  Mesh& m = r_.mesh;
  std::string prev = "MeshVersionFormatted";
  for (;;) {
    std::string_view tok = c_.token();
    if (tok.empty()) break;
    if (!is_alpha(tok[0])) {
      return err("expected a keyword, found " + quote_token(tok) +
                 " (more data than the count of " + prev + " declares?)");
    }
    if (iequals(tok, "End")) break;
    if (iequals(tok, "Dimension")) {
      res = c_.read_int(v);
      if (res != TextCursor::kOk) return number_error(res, "Dimension", "a dimension");
      if (v != 2 && v != 3) {
        return err("Dimension " + std::to_string(v) +
                   " is not supported (2, or 3 with every z = 0)");
      }
      if (r_.dim != 0 && r_.dim != v) return err("second, different Dimension");
      r_.dim = static_cast<int>(v);
    } else if (iequals(tok, "MeshVersionFormatted")) {
      return err("second MeshVersionFormatted");
    } else if (iequals(tok, "Vertices")) {
      AMESH_RETURN_IF_ERROR(read_vertices());
    } else if (iequals(tok, "Edges")) {
      AMESH_RETURN_IF_ERROR(once(r_.have_edges, "Edges"));
      AMESH_RETURN_IF_ERROR(read_cells("Edges", m.edge, m.edge_ref, edges_line_));
    } else if (iequals(tok, "Triangles")) {
      AMESH_RETURN_IF_ERROR(once(r_.have_tris, "Triangles"));
      AMESH_RETURN_IF_ERROR(read_cells("Triangles", m.tri, m.tri_ref, tris_line_));
    } else if (iequals(tok, "Quadrilaterals")) {
      AMESH_RETURN_IF_ERROR(once(r_.have_quads, "Quadrilaterals"));
      AMESH_RETURN_IF_ERROR(read_cells("Quadrilaterals", m.quad, m.quad_ref, quads_line_));
    } else if (iequals(tok, "Corners")) {
      AMESH_RETURN_IF_ERROR(once(r_.have_corners, "Corners"));
      AMESH_RETURN_IF_ERROR(read_list("Corners", m.corners, r_.have_vertices, m.num_vertices(),
                                      "vertex", corners_line_));
    } else if (iequals(tok, "RequiredVertices")) {
      AMESH_RETURN_IF_ERROR(once(r_.have_reqv, "RequiredVertices"));
      AMESH_RETURN_IF_ERROR(read_list("RequiredVertices", m.required_vertices, r_.have_vertices,
                                      m.num_vertices(), "vertex", reqv_line_));
    } else if (iequals(tok, "RequiredEdges")) {
      AMESH_RETURN_IF_ERROR(once(r_.have_reqe, "RequiredEdges"));
      AMESH_RETURN_IF_ERROR(read_list("RequiredEdges", m.required_edges, r_.have_edges,
                                      m.num_edges(), "edge", reqe_line_));
    } else if (iequals(tok, "Ridges")) {
      AMESH_RETURN_IF_ERROR(once(r_.have_ridges, "Ridges"));
      AMESH_RETURN_IF_ERROR(
          read_list("Ridges", m.ridges, r_.have_edges, m.num_edges(), "edge", ridges_line_));
    } else if (iequals(tok, "SolAtVertices")) {
      AMESH_RETURN_IF_ERROR(read_sol());
    } else {
      std::string kw(tok);
      if (const medit::SkipLayout* layout = medit::find_skip_layout(kw)) {
        AMESH_RETURN_IF_ERROR(skip_layout(kw.c_str(), *layout));
      } else {
        skip_unknown();
      }
    }
    prev = std::string(tok);
  }
  if (r_.dim == 0) return line_error(path_, 1, "missing Dimension");
  return check_deferred();
}

void write_header(OutFile& out, int dim) {
  out.put("MeshVersionFormatted 2\n\nDimension ").put_int(dim).put("\n");
}

template <std::size_t K>
void write_cells(OutFile& out, const char* kw, const std::vector<std::array<Index, K>>& cells,
                 const std::vector<std::int32_t>& refs) {
  if (cells.empty()) return;
  out.put("\n").put(kw).put("\n").put_int(static_cast<std::int64_t>(cells.size())).put('\n');
  for (std::size_t i = 0; i < cells.size(); ++i) {
    for (std::size_t j = 0; j < K; ++j) out.put_int(cells[i][j] + 1).put(' ');
    out.put_int(refs.empty() ? 0 : refs[i]).put('\n');
  }
}

void write_list(OutFile& out, const char* kw, const std::vector<Index>& list) {
  if (list.empty()) return;
  out.put("\n").put(kw).put("\n").put_int(static_cast<std::int64_t>(list.size())).put('\n');
  for (Index v : list) out.put_int(v + 1).put('\n');
}

}  // namespace

Expected<Mesh> read_medit_ascii(std::string_view text, const std::string& path) {
  AsciiParser p(text, path);
  AMESH_RETURN_IF_ERROR(p.run());
  return std::move(p.result().mesh);
}

Expected<Solution> read_sol_ascii(std::string_view text, const std::string& path) {
  AsciiParser p(text, path);
  AMESH_RETURN_IF_ERROR(p.run());
  if (!p.result().have_sol) return parse_error(path + ": no SolAtVertices block");
  return std::move(p.result().sol);
}

Status write_medit_ascii(const Mesh& mesh, const std::string& path) {
  AMESH_RETURN_IF_ERROR(check_mesh_for_write(mesh));
  OutFile out;
  AMESH_RETURN_IF_ERROR(out.open(path));
  write_header(out, 2);
  out.put("\nVertices\n").put_int(mesh.num_vertices()).put('\n');
  for (std::size_t i = 0; i < mesh.xy.size(); ++i) {
    out.put_double(mesh.xy[i].x).put(' ').put_double(mesh.xy[i].y).put(' ');
    out.put_int(mesh.vertex_ref.empty() ? 0 : mesh.vertex_ref[i]).put('\n');
  }
  write_cells(out, "Edges", mesh.edge, mesh.edge_ref);
  write_cells(out, "Triangles", mesh.tri, mesh.tri_ref);
  write_cells(out, "Quadrilaterals", mesh.quad, mesh.quad_ref);
  write_list(out, "Corners", mesh.corners);
  write_list(out, "RequiredVertices", mesh.required_vertices);
  write_list(out, "RequiredEdges", mesh.required_edges);
  write_list(out, "Ridges", mesh.ridges);
  out.put("\nEnd\n");
  return out.close();
}

Status write_sol_ascii(const Solution& sol, const std::string& path) {
  if (sol.num_vertices < 0) return invalid_argument("negative num_vertices");
  if (sol.fields.empty()) return invalid_argument("a .sol file needs at least one field");
  for (const Field& f : sol.fields) {
    AMESH_RETURN_IF_ERROR(
        check_field_for_write(f, static_cast<std::size_t>(sol.num_vertices), "vertices"));
  }
  OutFile out;
  AMESH_RETURN_IF_ERROR(out.open(path));
  write_header(out, 2);
  out.put("\nSolAtVertices\n").put_int(sol.num_vertices).put('\n');
  out.put_int(static_cast<std::int64_t>(sol.fields.size()));
  for (const Field& f : sol.fields) out.put(' ').put_int(static_cast<int>(f.type));
  out.put('\n');
  for (Index i = 0; i < sol.num_vertices; ++i) {
    bool first = true;
    for (const Field& f : sol.fields) {
      const int nc = num_components(f.type);
      for (int j = 0; j < nc; ++j) {
        if (!first) out.put(' ');
        first = false;
        out.put_double(f.values[static_cast<std::size_t>(i) * nc + j]);
      }
    }
    out.put('\n');
  }
  out.put("\nEnd\n");
  return out.close();
}

}  // namespace amesh::io::detail
