// File: amesh/io/medit_binary.cc
//
// libMeshb binary .meshb / .solb, reading (versions 1 to 4) and writing (versions 2 to 4).
// Layout (as libMeshb's GmfOpenMesh / GmfSetKwd write it):
//   int32 code word 1 (byte-swapped 1 = the other endianness), int32 version,
//   then keyword blocks: int32 keyword code, absolute offset of the next keyword
//   (int32 in v1-2, int64 in v3-4; 0 = none), then for counted keywords the count
//   (int32 up to v3, int64 in v4), for SolAt* keywords int32 number of types and one int32
//   type each, then the entries. Reals are float32 in v1, float64 from v2; integers int32 up
//   to v3, int64 in v4. Dimension (code 3) is an uncounted int32; End (54) closes the file.
// Every count is checked against the bytes before the next keyword before allocating.
#include <cmath>
#include <cstring>

#include "amesh/io/io_internal.h"
#include "amesh/io/medit_common.h"

namespace amesh::io::detail {
namespace {

constexpr std::int64_t kMaxCount = 0x7fffffff;

std::uint32_t bswap32(std::uint32_t v) {
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}
std::uint64_t bswap64(std::uint64_t v) {
  return (static_cast<std::uint64_t>(bswap32(static_cast<std::uint32_t>(v))) << 32) |
         bswap32(static_cast<std::uint32_t>(v >> 32));
}

struct Parsed {
  int version = 0, dim = 0;
  Mesh mesh;
  bool have_vertices = false, have_edges = false, have_sol = false;
  Solution sol;
};

class BinaryParser {
 public:
  BinaryParser(std::string_view bytes, const std::string& path) : b_(bytes), path_(path) {}
  Status run();
  Parsed& result() { return r_; }

 private:
  Status err(std::size_t offset, const std::string& what) const {
    return offset_error(path_, static_cast<std::int64_t>(offset), what);
  }
  bool has(std::size_t n) const { return pos_ <= limit_ && limit_ - pos_ >= n; }
  std::uint32_t raw32() {
    std::uint32_t v;
    std::memcpy(&v, b_.data() + pos_, 4);
    pos_ += 4;
    return swap_ ? bswap32(v) : v;
  }
  std::uint64_t raw64() {
    std::uint64_t v;
    std::memcpy(&v, b_.data() + pos_, 8);
    pos_ += 8;
    return swap_ ? bswap64(v) : v;
  }
  // Callers check has() first.
  std::int64_t get_int() {
    return int_size_ == 4 ? static_cast<std::int32_t>(raw32()) : static_cast<std::int64_t>(raw64());
  }
  double get_real() {
    if (real_size_ == 4) {
      const std::uint32_t u = raw32();
      float f;
      std::memcpy(&f, &u, 4);
      return f;
    }
    const std::uint64_t u = raw64();
    double d;
    std::memcpy(&d, &u, 8);
    return d;
  }
  Status read_count(const char* kw, std::size_t entry_bytes, std::int64_t& n);
  Status read_index(const char* kw, std::int64_t entry, bool bound_known, std::int64_t bound,
                    const char* of, Index& out);
  Status read_ref(const char* kw, std::int64_t entry, std::int32_t& ref);
  Status read_vertices();
  template <std::size_t K>
  Status read_cells(const char* kw, std::vector<std::array<Index, K>>& cells,
                    std::vector<std::int32_t>& refs, std::size_t& deferred);
  Status read_list(const char* kw, std::vector<Index>& list, bool bound_known, std::int64_t bound,
                   const char* of, std::size_t& deferred);
  Status read_sol();
  Status check_deferred();

  std::string_view b_;
  const std::string& path_;
  Parsed r_;
  bool swap_ = false;
  int int_size_ = 4, real_size_ = 8, pos_size_ = 4, count_size_ = 4;
  std::size_t pos_ = 0, limit_ = 0;
  std::size_t edges_at_ = 0, tris_at_ = 0, quads_at_ = 0, corners_at_ = 0, reqv_at_ = 0,
              reqe_at_ = 0, ridges_at_ = 0;
};

Status BinaryParser::read_count(const char* kw, std::size_t entry_bytes, std::int64_t& n) {
  const std::size_t at = pos_;
  if (!has(static_cast<std::size_t>(count_size_))) {
    return err(at, std::string(kw) + ": truncated before its count");
  }
  n = count_size_ == 4 ? static_cast<std::int32_t>(raw32()) : static_cast<std::int64_t>(raw64());
  if (n < 0 || n > kMaxCount)
    return err(at, std::string(kw) + ": invalid count " + std::to_string(n));
  const std::size_t room = limit_ - pos_;
  if (entry_bytes > 0 && static_cast<std::uint64_t>(n) > room / entry_bytes) {
    return err(at, std::string(kw) + ": declared count " + std::to_string(n) + " of " +
                       std::to_string(entry_bytes) + "-byte entries needs " +
                       std::to_string(static_cast<std::uint64_t>(n) * entry_bytes) +
                       " bytes but only " + std::to_string(room) +
                       " remain in the block (truncated file or wrong count)");
  }
  return {};
}

Status BinaryParser::read_index(const char* kw, std::int64_t entry, bool bound_known,
                                std::int64_t bound, const char* of, Index& out) {
  const std::size_t at = pos_;
  const std::int64_t v = get_int();
  const std::int64_t hi = bound_known ? bound : kMaxCount;
  if (v == 0) {
    return err(at, std::string(kw) + " entry " + std::to_string(entry + 1) + ": " + of +
                       " index 0 is invalid (Medit indices start at 1)");
  }
  if (v < 1 || v > hi) {
    return err(at, std::string(kw) + " entry " + std::to_string(entry + 1) + ": " + of + " index " +
                       std::to_string(v) + " out of range [1, " + std::to_string(hi) + "]");
  }
  out = static_cast<Index>(v - 1);
  return {};
}

Status BinaryParser::read_ref(const char* kw, std::int64_t entry, std::int32_t& ref) {
  const std::size_t at = pos_;
  const std::int64_t v = get_int();
  if (v < INT32_MIN || v > INT32_MAX) {
    return err(at, std::string(kw) + " entry " + std::to_string(entry + 1) + ": ref " +
                       std::to_string(v) + " does not fit 32 bits");
  }
  ref = static_cast<std::int32_t>(v);
  return {};
}

Status BinaryParser::read_vertices() {
  if (r_.dim == 0) return err(pos_, "Vertices before Dimension (missing Dimension?)");
  if (r_.have_vertices) return err(pos_, "second Vertices block (only one is allowed)");
  r_.have_vertices = true;
  std::int64_t n;
  AMESH_RETURN_IF_ERROR(
      read_count("Vertices", static_cast<std::size_t>(r_.dim * real_size_ + int_size_), n));
  Mesh& m = r_.mesh;
  m.xy.resize(static_cast<std::size_t>(n));
  m.vertex_ref.resize(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    const std::size_t at = pos_;
    const double x = get_real(), y = get_real();
    const double z = r_.dim == 3 ? get_real() : 0.0;
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      return err(at, "Vertices entry " + std::to_string(i + 1) + ": non-finite coordinate");
    }
    if (z != 0.0) {
      return err(at, "Vertices entry " + std::to_string(i + 1) + ": z = " + fmt_double(z) +
                         "; only planar meshes (Dimension 3 with every z = 0) are read");
    }
    m.xy[i] = {x, y};
    AMESH_RETURN_IF_ERROR(read_ref("Vertices", i, m.vertex_ref[i]));
  }
  return {};
}

template <std::size_t K>
Status BinaryParser::read_cells(const char* kw, std::vector<std::array<Index, K>>& cells,
                                std::vector<std::int32_t>& refs, std::size_t& deferred) {
  if (!cells.empty()) return err(pos_, "second " + std::string(kw) + " block");
  const std::size_t block = pos_;
  std::int64_t n;
  AMESH_RETURN_IF_ERROR(read_count(kw, (K + 1) * static_cast<std::size_t>(int_size_), n));
  if (!r_.have_vertices) deferred = block;
  const std::int64_t nv = r_.mesh.num_vertices();
  cells.resize(static_cast<std::size_t>(n));
  refs.resize(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < K; ++j) {
      AMESH_RETURN_IF_ERROR(read_index(kw, i, r_.have_vertices, nv, "vertex", cells[i][j]));
    }
    AMESH_RETURN_IF_ERROR(read_ref(kw, i, refs[i]));
  }
  return {};
}

Status BinaryParser::read_list(const char* kw, std::vector<Index>& list, bool bound_known,
                               std::int64_t bound, const char* of, std::size_t& deferred) {
  if (!list.empty()) return err(pos_, "second " + std::string(kw) + " block");
  const std::size_t block = pos_;
  std::int64_t n;
  AMESH_RETURN_IF_ERROR(read_count(kw, static_cast<std::size_t>(int_size_), n));
  if (!bound_known) deferred = block;
  list.resize(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    AMESH_RETURN_IF_ERROR(read_index(kw, i, bound_known, bound, of, list[i]));
  }
  return {};
}

Status BinaryParser::read_sol() {
  if (r_.dim == 0) return err(pos_, "SolAtVertices before Dimension (missing Dimension?)");
  if (r_.have_sol) return err(pos_, "second SolAtVertices block (only one is allowed)");
  r_.have_sol = true;
  std::int64_t n;
  AMESH_RETURN_IF_ERROR(read_count("SolAtVertices", 0, n));
  if (!has(4)) return err(pos_, "SolAtVertices: truncated before the number of types");
  std::size_t at = pos_;
  const std::int32_t ntypes = static_cast<std::int32_t>(raw32());
  if (ntypes < 1 || ntypes > 1000) {
    return err(at, "SolAtVertices: invalid number of solution types " + std::to_string(ntypes));
  }
  if (!has(4 * static_cast<std::size_t>(ntypes))) {
    return err(pos_, "SolAtVertices: truncated in the type list");
  }
  std::vector<int> types(static_cast<std::size_t>(ntypes));
  std::size_t entry_values = 0;
  for (int k = 0; k < ntypes; ++k) {
    at = pos_;
    const std::int32_t t = static_cast<std::int32_t>(raw32());
    const int size = (t >= 1 && t <= 4) ? medit::sol_disk_size(t, r_.dim) : 0;
    std::string why;
    double probe[9] = {}, out[3];
    if (size == 0 || !medit::sol_to_2d(t, 2, probe, out, &why)) {
      if (why.empty()) why = "unknown solution type " + std::to_string(t);
      return err(at, "SolAtVertices field " + std::to_string(k + 1) + ": " + why);
    }
    types[k] = t;
    entry_values += static_cast<std::size_t>(size);
  }
  const std::size_t entry_bytes = entry_values * static_cast<std::size_t>(real_size_);
  if (static_cast<std::uint64_t>(n) > (limit_ - pos_) / entry_bytes) {
    return err(pos_, "SolAtVertices: declared count " + std::to_string(n) + " of " +
                         std::to_string(entry_bytes) + "-byte entries needs " +
                         std::to_string(static_cast<std::uint64_t>(n) * entry_bytes) +
                         " bytes but only " + std::to_string(limit_ - pos_) +
                         " remain in the block (truncated file or wrong count)");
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
      at = pos_;
      const int size = medit::sol_disk_size(types[k], r_.dim);
      for (int j = 0; j < size; ++j) {
        in[j] = get_real();
        if (!std::isfinite(in[j])) {
          return err(at, "SolAtVertices entry " + std::to_string(i + 1) + ", field " +
                             std::to_string(k + 1) + ": non-finite value " + fmt_double(in[j]));
        }
      }
      std::string why;
      if (!medit::sol_to_2d(types[k], r_.dim, in, out, &why)) {
        return err(at, "SolAtVertices entry " + std::to_string(i + 1) + ", field " +
                           std::to_string(k + 1) + ": " + why);
      }
      sol.fields[k].values.insert(sol.fields[k].values.end(), out,
                                  out + num_components(sol.fields[k].type));
    }
  }
  return {};
}

Status BinaryParser::check_deferred() {
  const Mesh& m = r_.mesh;
  const Index nv = m.num_vertices();
  auto bad = [&](std::size_t at, const char* kw, std::size_t entry, Index v, Index bound,
                 const char* of) {
    return err(at, std::string(kw) + " block (read before its targets), entry " +
                       std::to_string(entry + 1) + ": " + of + " index " + std::to_string(v + 1) +
                       " out of range [1, " + std::to_string(bound) + "]");
  };
  auto cells = [&](const auto& list, std::size_t at, const char* kw) -> Status {
    if (at == 0) return {};
    for (std::size_t i = 0; i < list.size(); ++i) {
      for (Index v : list[i]) {
        if (v >= nv) return bad(at, kw, i, v, nv, "vertex");
      }
    }
    return {};
  };
  auto flat = [&](const std::vector<Index>& list, std::size_t at, const char* kw, Index bound,
                  const char* of) -> Status {
    if (at == 0) return {};
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (list[i] >= bound) return bad(at, kw, i, list[i], bound, of);
    }
    return {};
  };
  AMESH_RETURN_IF_ERROR(cells(m.edge, edges_at_, "Edges"));
  AMESH_RETURN_IF_ERROR(cells(m.tri, tris_at_, "Triangles"));
  AMESH_RETURN_IF_ERROR(cells(m.quad, quads_at_, "Quadrilaterals"));
  AMESH_RETURN_IF_ERROR(flat(m.corners, corners_at_, "Corners", nv, "vertex"));
  AMESH_RETURN_IF_ERROR(flat(m.required_vertices, reqv_at_, "RequiredVertices", nv, "vertex"));
  AMESH_RETURN_IF_ERROR(flat(m.required_edges, reqe_at_, "RequiredEdges", m.num_edges(), "edge"));
  AMESH_RETURN_IF_ERROR(flat(m.ridges, ridges_at_, "Ridges", m.num_edges(), "edge"));
  return {};
}

Status BinaryParser::run() {
  limit_ = b_.size();
  if (b_.size() < 8) {
    return err(0, "not a libMeshb file: " + std::to_string(b_.size()) +
                      " bytes is too short for the header (code word and version)");
  }
  std::uint32_t code;
  std::memcpy(&code, b_.data(), 4);
  if (code == 1) {
    swap_ = false;
  } else if (bswap32(code) == 1) {
    swap_ = true;
  } else {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%08x", code);
    return err(0, std::string("not a libMeshb file: code word ") + hex +
                      " is neither 1 nor byte-swapped 1");
  }
  pos_ = 4;
  const std::int32_t ver = static_cast<std::int32_t>(raw32());
  if (ver < 1 || ver > 4) {
    return err(4, "unsupported libMeshb version " + std::to_string(ver) + " (expected 1 to 4)");
  }
  r_.version = ver;
  real_size_ = ver == 1 ? 4 : 8;
  int_size_ = ver >= 4 ? 8 : 4;
  count_size_ = ver >= 4 ? 8 : 4;
  pos_size_ = ver >= 3 ? 8 : 4;
  Mesh& m = r_.mesh;
  for (;;) {
    limit_ = b_.size();
    if (pos_ == b_.size()) break;  // no End keyword: tolerated
    const std::size_t kw_at = pos_;
    if (!has(4)) return err(kw_at, "truncated keyword code");
    const std::int32_t kw = static_cast<std::int32_t>(raw32());
    if (kw == medit::kEnd) break;
    if (!has(static_cast<std::size_t>(pos_size_))) {
      return err(pos_, "keyword " + std::to_string(kw) + ": truncated next-keyword offset");
    }
    const std::size_t next_at = pos_;
    const std::int64_t next =
        pos_size_ == 4 ? static_cast<std::int32_t>(raw32()) : static_cast<std::int64_t>(raw64());
    if (next != 0 &&
        (next <= static_cast<std::int64_t>(kw_at) || next > static_cast<std::int64_t>(b_.size()))) {
      return err(next_at, "keyword " + std::to_string(kw) + ": next-keyword offset " +
                              std::to_string(next) + " is outside (" + std::to_string(kw_at) +
                              ", " + std::to_string(b_.size()) + "] (corrupt or truncated file)");
    }
    limit_ = next != 0 ? static_cast<std::size_t>(next) : b_.size();
    switch (kw) {
      case medit::kDimension: {
        if (!has(4)) return err(pos_, "Dimension: truncated");
        const std::size_t at = pos_;
        const std::int32_t d = static_cast<std::int32_t>(raw32());
        if (d != 2 && d != 3) {
          return err(at, "Dimension " + std::to_string(d) +
                             " is not supported (2, or 3 with every z = 0)");
        }
        r_.dim = d;
        break;
      }
      case medit::kVertices:
        AMESH_RETURN_IF_ERROR(read_vertices());
        break;
      case medit::kEdges:
        AMESH_RETURN_IF_ERROR(read_cells("Edges", m.edge, m.edge_ref, edges_at_));
        r_.have_edges = true;
        break;
      case medit::kTriangles:
        AMESH_RETURN_IF_ERROR(read_cells("Triangles", m.tri, m.tri_ref, tris_at_));
        break;
      case medit::kQuadrilaterals:
        AMESH_RETURN_IF_ERROR(read_cells("Quadrilaterals", m.quad, m.quad_ref, quads_at_));
        break;
      case medit::kCorners:
        AMESH_RETURN_IF_ERROR(read_list("Corners", m.corners, r_.have_vertices, m.num_vertices(),
                                        "vertex", corners_at_));
        break;
      case medit::kRequiredVertices:
        AMESH_RETURN_IF_ERROR(read_list("RequiredVertices", m.required_vertices, r_.have_vertices,
                                        m.num_vertices(), "vertex", reqv_at_));
        break;
      case medit::kRequiredEdges:
        AMESH_RETURN_IF_ERROR(read_list("RequiredEdges", m.required_edges, r_.have_edges,
                                        m.num_edges(), "edge", reqe_at_));
        break;
      case medit::kRidges:
        AMESH_RETURN_IF_ERROR(
            read_list("Ridges", m.ridges, r_.have_edges, m.num_edges(), "edge", ridges_at_));
        break;
      case medit::kSolAtVertices:
        AMESH_RETURN_IF_ERROR(read_sol());
        break;
      default:
        break;  // not stored: jump over it
    }
    if (next == 0) break;
    pos_ = static_cast<std::size_t>(next);
  }
  if (r_.dim == 0) return err(8, "missing Dimension");
  return check_deferred();
}

// ---------------------------------------------------------------------------------------------
// Writing.

class BinaryWriter {
 public:
  BinaryWriter(OutFile& out, int version)
      : out_(out),
        ver_(version),
        pos_size_(version >= 3 ? 8 : 4),
        int_size_(version >= 4 ? 8 : 4) {}
  static std::uint64_t kw_bytes(int version, std::uint64_t payload) {
    return 4 + (version >= 3 ? 8 : 4) + payload;
  }
  void header() { out_.put_raw<std::int32_t>(1).put_raw<std::int32_t>(ver_); }
  // Keyword code and the offset of the next keyword (this one holds `payload` more bytes).
  void keyword(int code, std::uint64_t payload) {
    out_.put_raw<std::int32_t>(code);
    const std::uint64_t next =
        out_.bytes_written() + static_cast<std::uint64_t>(pos_size_) + payload;
    put_pos(code == medit::kEnd ? 0 : next);
  }
  void put_pos(std::uint64_t p) {
    if (pos_size_ == 4) {
      out_.put_raw<std::int32_t>(static_cast<std::int32_t>(p));
    } else {
      out_.put_raw<std::int64_t>(static_cast<std::int64_t>(p));
    }
  }
  void put_count(std::uint64_t n) { put_int(static_cast<std::int64_t>(n)); }
  void put_int(std::int64_t v) {
    if (int_size_ == 4) {
      out_.put_raw<std::int32_t>(static_cast<std::int32_t>(v));
    } else {
      out_.put_raw<std::int64_t>(v);
    }
  }
  void put_real(double v) { out_.put_raw<double>(v); }
  int int_size() const { return int_size_; }

 private:
  OutFile& out_;
  int ver_, pos_size_, int_size_;
};

Status check_version(int version) {
  if (version < 2 || version > 4) {
    return invalid_argument("meshb/solb version " + std::to_string(version) +
                            " is not written (2, 3 or 4)");
  }
  return {};
}

Status check_size(int version, std::uint64_t total) {
  if (version == 2 && total > 0x7fffffffu) {
    return resource_exhausted("the file would be " + std::to_string(total) +
                              " bytes, too large for version 2 (32-bit offsets); use version 3");
  }
  return {};
}

template <std::size_t K>
void write_cells(BinaryWriter& w, int code, const std::vector<std::array<Index, K>>& cells,
                 const std::vector<std::int32_t>& refs) {
  if (cells.empty()) return;
  const std::uint64_t is = static_cast<std::uint64_t>(w.int_size());
  w.keyword(code, is + cells.size() * (K + 1) * is);
  w.put_count(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    for (std::size_t j = 0; j < K; ++j) w.put_int(cells[i][j] + 1);
    w.put_int(refs.empty() ? 0 : refs[i]);
  }
}

void write_list(BinaryWriter& w, int code, const std::vector<Index>& list) {
  if (list.empty()) return;
  const std::uint64_t is = static_cast<std::uint64_t>(w.int_size());
  w.keyword(code, is + list.size() * is);
  w.put_count(list.size());
  for (Index v : list) w.put_int(v + 1);
}

}  // namespace

Expected<Mesh> read_medit_binary(std::string_view bytes, const std::string& path) {
  BinaryParser p(bytes, path);
  AMESH_RETURN_IF_ERROR(p.run());
  return std::move(p.result().mesh);
}

Expected<Solution> read_sol_binary(std::string_view bytes, const std::string& path) {
  BinaryParser p(bytes, path);
  AMESH_RETURN_IF_ERROR(p.run());
  if (!p.result().have_sol) return parse_error(path + ": no SolAtVertices block");
  return std::move(p.result().sol);
}

Status write_medit_binary(const Mesh& mesh, const std::string& path, int version) {
  AMESH_RETURN_IF_ERROR(check_version(version));
  AMESH_RETURN_IF_ERROR(check_mesh_for_write(mesh));
  const std::uint64_t is = version >= 4 ? 8 : 4;
  auto cells_bytes = [&](std::uint64_t n, std::uint64_t per) {
    return n == 0 ? 0 : BinaryWriter::kw_bytes(version, is + n * per * is);
  };
  const std::uint64_t total =
      8 + BinaryWriter::kw_bytes(version, 4) +
      BinaryWriter::kw_bytes(version, is + mesh.xy.size() * (16 + is)) +
      cells_bytes(mesh.edge.size(), 3) + cells_bytes(mesh.tri.size(), 4) +
      cells_bytes(mesh.quad.size(), 5) + cells_bytes(mesh.corners.size(), 1) +
      cells_bytes(mesh.required_vertices.size(), 1) + cells_bytes(mesh.required_edges.size(), 1) +
      cells_bytes(mesh.ridges.size(), 1) + BinaryWriter::kw_bytes(version, 0);
  AMESH_RETURN_IF_ERROR(check_size(version, total));
  OutFile out;
  AMESH_RETURN_IF_ERROR(out.open(path));
  BinaryWriter w(out, version);
  w.header();
  w.keyword(medit::kDimension, 4);
  out.put_raw<std::int32_t>(2);
  w.keyword(medit::kVertices, is + mesh.xy.size() * (16 + is));
  w.put_count(mesh.xy.size());
  for (std::size_t i = 0; i < mesh.xy.size(); ++i) {
    w.put_real(mesh.xy[i].x);
    w.put_real(mesh.xy[i].y);
    w.put_int(mesh.vertex_ref.empty() ? 0 : mesh.vertex_ref[i]);
  }
  write_cells(w, medit::kEdges, mesh.edge, mesh.edge_ref);
  write_cells(w, medit::kTriangles, mesh.tri, mesh.tri_ref);
  write_cells(w, medit::kQuadrilaterals, mesh.quad, mesh.quad_ref);
  write_list(w, medit::kCorners, mesh.corners);
  write_list(w, medit::kRequiredVertices, mesh.required_vertices);
  write_list(w, medit::kRequiredEdges, mesh.required_edges);
  write_list(w, medit::kRidges, mesh.ridges);
  w.keyword(medit::kEnd, 0);
  if (out.bytes_written() != total) {
    return internal_error("meshb writer: wrote " + std::to_string(out.bytes_written()) +
                          " bytes, expected " + std::to_string(total));
  }
  return out.close();
}

Status write_sol_binary(const Solution& sol, const std::string& path, int version) {
  AMESH_RETURN_IF_ERROR(check_version(version));
  if (sol.num_vertices < 0) return invalid_argument("negative num_vertices");
  if (sol.fields.empty()) return invalid_argument("a .solb file needs at least one field");
  std::uint64_t entry_values = 0;
  for (const Field& f : sol.fields) {
    AMESH_RETURN_IF_ERROR(
        check_field_for_write(f, static_cast<std::size_t>(sol.num_vertices), "vertices"));
    entry_values += static_cast<std::uint64_t>(num_components(f.type));
  }
  const std::uint64_t is = version >= 4 ? 8 : 4;
  const std::uint64_t payload = is + 4 + 4 * sol.fields.size() +
                                static_cast<std::uint64_t>(sol.num_vertices) * entry_values * 8;
  const std::uint64_t total = 8 + BinaryWriter::kw_bytes(version, 4) +
                              BinaryWriter::kw_bytes(version, payload) +
                              BinaryWriter::kw_bytes(version, 0);
  AMESH_RETURN_IF_ERROR(check_size(version, total));
  OutFile out;
  AMESH_RETURN_IF_ERROR(out.open(path));
  BinaryWriter w(out, version);
  w.header();
  w.keyword(medit::kDimension, 4);
  out.put_raw<std::int32_t>(2);
  w.keyword(medit::kSolAtVertices, payload);
  w.put_count(static_cast<std::uint64_t>(sol.num_vertices));
  out.put_raw<std::int32_t>(static_cast<std::int32_t>(sol.fields.size()));
  for (const Field& f : sol.fields) out.put_raw<std::int32_t>(static_cast<std::int32_t>(f.type));
  for (Index i = 0; i < sol.num_vertices; ++i) {
    for (const Field& f : sol.fields) {
      const int nc = num_components(f.type);
      for (int j = 0; j < nc; ++j) w.put_real(f.values[static_cast<std::size_t>(i) * nc + j]);
    }
  }
  w.keyword(medit::kEnd, 0);
  return out.close();
}

}  // namespace amesh::io::detail
