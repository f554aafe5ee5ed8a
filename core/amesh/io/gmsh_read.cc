// File: amesh/io/gmsh_read.cc
//
// Reading Gmsh MSH 4.1 ASCII: $MeshFormat, $PhysicalNames (skipped), $Entities (physical tags
// give the refs), $Nodes (entity blocks, parametric or not, tags in any order and with gaps),
// $Elements (15 point -> corner, 1 line -> boundary edge, 2 triangle, 3 quad), $NodeData
// (1 component -> scalar, 3 -> 2D vector (z dropped), 9 -> symmetric tensor m11, (m12+m21)/2,
// m22). Other sections are skipped to their $End marker.
//
// Refs: an element's ref is the first physical tag of its entity, 0 when the entity has none
// (or when there is no $Entities section). A corner's nonzero ref becomes its vertex_ref.
// Vertices are numbered by increasing node tag.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <type_traits>
#include <unordered_map>

#include "amesh/io/io_internal.h"
#include "amesh/io/text_cursor.h"

namespace amesh::io::detail {
namespace {

constexpr std::int64_t kMaxCount = 0x7fffffff;

const char* kDimName[4] = {"point", "curve", "surface", "volume"};

// Nodes per element for the types amesh reads (0 = unsupported), and the type's dimension.
int type_nodes(std::int64_t type) {
  switch (type) {
    case 15:
      return 1;
    case 1:
      return 2;
    case 2:
      return 3;
    case 3:
      return 4;
    default:
      return 0;
  }
}
int type_dim(std::int64_t type) { return type == 15 ? 0 : type == 1 ? 1 : 2; }
std::string type_description(std::int64_t type) {
  switch (type) {
    case 4:
      return "4 (tetrahedron)";
    case 5:
      return "5 (hexahedron)";
    case 6:
      return "6 (prism)";
    case 7:
      return "7 (pyramid)";
    case 8:
      return "8 (3-node line)";
    case 9:
      return "9 (6-node triangle)";
    case 10:
      return "10 (9-node quadrangle)";
    case 16:
      return "16 (8-node quadrangle)";
    default:
      return std::to_string(type);
  }
}

class GmshParser {
 public:
  GmshParser(std::string_view text, const std::string& path) : c_(text, false), path_(path) {}
  Status run();
  MeshWithFields& result() { return out_; }

 private:
  Status err(const std::string& what) const { return line_error(path_, c_.line(), what); }
  Status num_error(TextCursor::Result res, const std::string& ctx, const char* expected) {
    if (res == TextCursor::kEnd) return err("unexpected end of file in " + ctx);
    std::string msg = ctx + ": expected " + expected + ", found " + quote_token(c_.last_token());
    if (!c_.last_token().empty() && c_.last_token()[0] == '$') {
      msg += " (the declared count is larger than the data?)";
    }
    return err(msg);
  }
  // Contexts are strings or callables returning one (built only when an error is reported).
  template <typename C>
  static std::string text_of(const C& ctx) {
    if constexpr (std::is_invocable_v<const C&>) {
      return ctx();
    } else {
      return std::string(ctx);
    }
  }
  template <typename C>
  Status get_int(const C& ctx, std::int64_t& v) {
    auto res = c_.read_int(v);
    return res == TextCursor::kOk ? Status() : num_error(res, text_of(ctx), "an integer");
  }
  template <typename C>
  Status get_real(const C& ctx, double& v) {
    auto res = c_.read_double(v);
    if (res != TextCursor::kOk) return num_error(res, text_of(ctx), "a number");
    if (!std::isfinite(v)) {
      return err(text_of(ctx) + ": non-finite value " + quote_token(c_.last_token()));
    }
    return {};
  }
  // A count that `min_bytes` bytes per item must fit in the rest of the file.
  Status get_count(const std::string& ctx, std::int64_t min_bytes, std::int64_t& n) {
    AMESH_RETURN_IF_ERROR(get_int(ctx, n));
    if (n < 0 || n > kMaxCount) return err(ctx + ": invalid count " + std::to_string(n));
    if (n > static_cast<std::int64_t>(c_.remaining() / static_cast<std::size_t>(min_bytes))) {
      return err(ctx + ": declared count " + std::to_string(n) + " cannot fit in the " +
                 std::to_string(c_.remaining()) + " bytes left (truncated file or wrong count)");
    }
    return {};
  }
  Status expect_end(const char* section) {
    std::string_view t = c_.token();
    const std::string want = std::string("$End") + section;
    if (t == want) return {};
    if (t.empty()) return err("unexpected end of file: missing " + want);
    return err("expected " + want + ", found " + quote_token(t) +
               " (more data than the declared counts?)");
  }
  template <typename C>
  Status node_index(std::int64_t tag, const C& ctx, Index& out) const {
    Index v = kNone;
    if (tag >= min_tag_ && tag <= max_tag_) {
      // A header declaring no nodes keeps its tag range but maps nothing (found by fuzzing).
      if (dense_) {
        const auto i = static_cast<std::size_t>(tag - min_tag_);
        if (i < dense_map_.size()) v = dense_map_[i];
      } else if (auto it = sparse_map_.find(tag); it != sparse_map_.end()) {
        v = it->second;
      }
    }
    if (v == kNone) return err(text_of(ctx) + ": unknown node tag " + std::to_string(tag));
    out = v;
    return {};
  }

  Status read_format();
  Status read_physical_names();
  Status read_entities();
  Status read_nodes();
  Status read_elements();
  Status read_node_data();
  Status skip_section(const std::string& name);

  TextCursor c_;
  const std::string& path_;
  MeshWithFields out_;
  bool have_entities_ = false, have_nodes_ = false, have_elements_ = false;
  std::unordered_map<std::int64_t, std::int32_t> entity_ref_[4];
  // Node tag -> vertex index.
  bool dense_ = true;
  std::int64_t min_tag_ = 1, max_tag_ = 0;
  std::vector<Index> dense_map_;
  std::unordered_map<std::int64_t, Index> sparse_map_;
};

Status GmshParser::read_format() {
  std::string_view vtok = c_.token();
  double version = 0;
  auto r = std::from_chars(vtok.data(), vtok.data() + vtok.size(), version);
  if (vtok.empty() || r.ec != std::errc() || r.ptr != vtok.data() + vtok.size()) {
    return err("$MeshFormat: expected a version number, found " + quote_token(vtok));
  }
  if (std::abs(version - 4.1) > 1e-9) {
    return err("MSH version " + std::string(vtok) + " is not supported (only 4.1 is read)");
  }
  std::int64_t file_type, data_size;
  AMESH_RETURN_IF_ERROR(get_int("$MeshFormat file-type", file_type));
  if (file_type != 0) {
    return err("binary MSH files are not supported (file-type " + std::to_string(file_type) +
               "); save as ASCII MSH 4.1");
  }
  AMESH_RETURN_IF_ERROR(get_int("$MeshFormat data-size", data_size));
  return expect_end("MeshFormat");
}

Status GmshParser::read_physical_names() {
  std::int64_t n;
  AMESH_RETURN_IF_ERROR(get_count("$PhysicalNames count", 6, n));
  for (std::int64_t i = 0; i < n; ++i) {
    std::int64_t dim, tag;
    const std::string ctx = "$PhysicalNames entry " + std::to_string(i + 1);
    AMESH_RETURN_IF_ERROR(get_int(ctx, dim));
    AMESH_RETURN_IF_ERROR(get_int(ctx, tag));
    std::string name;
    auto res = c_.read_quoted(name);
    if (res == TextCursor::kEnd) return err("unexpected end of file in " + ctx);
    if (res == TextCursor::kBad)
      return err(ctx + ": unterminated name " + quote_token(c_.last_token()));
  }
  return expect_end("PhysicalNames");
}

Status GmshParser::read_entities() {
  if (have_entities_) return err("second $Entities section");
  have_entities_ = true;
  std::int64_t counts[4];
  for (int d = 0; d < 4; ++d) {
    AMESH_RETURN_IF_ERROR(get_count("$Entities header", 8, counts[d]));
  }
  for (int d = 0; d < 4; ++d) {
    for (std::int64_t i = 0; i < counts[d]; ++i) {
      const std::string ctx = std::string("$Entities ") + kDimName[d] + " " + std::to_string(i + 1);
      std::int64_t tag, nphys, nbound, t;
      double x;
      AMESH_RETURN_IF_ERROR(get_int(ctx, tag));
      for (int k = 0; k < (d == 0 ? 3 : 6); ++k) AMESH_RETURN_IF_ERROR(get_real(ctx, x));
      AMESH_RETURN_IF_ERROR(get_count(ctx + " physical tags", 2, nphys));
      std::int32_t ref = 0;
      for (std::int64_t k = 0; k < nphys; ++k) {
        AMESH_RETURN_IF_ERROR(get_int(ctx, t));
        if (k == 0) {
          if (t < INT32_MIN || t > INT32_MAX) return err(ctx + ": physical tag out of range");
          ref = static_cast<std::int32_t>(t);
        }
      }
      if (d > 0) {
        AMESH_RETURN_IF_ERROR(get_count(ctx + " bounding entities", 2, nbound));
        for (std::int64_t k = 0; k < nbound; ++k) AMESH_RETURN_IF_ERROR(get_int(ctx, t));
      }
      if (!entity_ref_[d].emplace(tag, ref).second) {
        return err(ctx + ": duplicate " + kDimName[d] + " tag " + std::to_string(tag));
      }
    }
  }
  return expect_end("Entities");
}

Status GmshParser::read_nodes() {
  if (have_nodes_) return err("second $Nodes section");
  have_nodes_ = true;
  std::int64_t nblocks, nnodes;
  AMESH_RETURN_IF_ERROR(get_count("$Nodes header", 8, nblocks));
  AMESH_RETURN_IF_ERROR(get_count("$Nodes header", 8, nnodes));
  AMESH_RETURN_IF_ERROR(get_int("$Nodes header", min_tag_));
  AMESH_RETURN_IF_ERROR(get_int("$Nodes header", max_tag_));
  if (nnodes > 0 && (min_tag_ < 1 || max_tag_ < min_tag_ || max_tag_ - min_tag_ + 1 < nnodes)) {
    return err("$Nodes header: node tag range [" + std::to_string(min_tag_) + ", " +
               std::to_string(max_tag_) + "] cannot hold " + std::to_string(nnodes) + " nodes");
  }
  const std::int64_t span = nnodes > 0 ? max_tag_ - min_tag_ + 1 : 0;
  dense_ = span <= 4 * nnodes + 1024;
  if (dense_) dense_map_.assign(static_cast<std::size_t>(span), kNone);
  Mesh& m = out_.mesh;
  m.xy.resize(static_cast<std::size_t>(nnodes));
  std::vector<std::int64_t> tags(static_cast<std::size_t>(nnodes));
  std::int64_t filled = 0;
  for (std::int64_t b = 0; b < nblocks; ++b) {
    const std::string ctx = "$Nodes block " + std::to_string(b + 1);
    std::int64_t edim, etag, parametric, n;
    AMESH_RETURN_IF_ERROR(get_int(ctx, edim));
    AMESH_RETURN_IF_ERROR(get_int(ctx, etag));
    AMESH_RETURN_IF_ERROR(get_int(ctx, parametric));
    AMESH_RETURN_IF_ERROR(get_count(ctx, 8, n));
    if (edim < 0 || edim > 3)
      return err(ctx + ": invalid entity dimension " + std::to_string(edim));
    if (parametric != 0 && parametric != 1) return err(ctx + ": invalid parametric flag");
    if (n > nnodes - filled) {
      return err(ctx + ": " + std::to_string(n) + " more nodes exceed the " +
                 std::to_string(nnodes) + " the $Nodes header declares");
    }
    for (std::int64_t i = 0; i < n; ++i) {
      std::int64_t tag;
      AMESH_RETURN_IF_ERROR(get_int(ctx, tag));
      if (tag < min_tag_ || tag > max_tag_) {
        return err(ctx + ": node tag " + std::to_string(tag) + " outside the header's range [" +
                   std::to_string(min_tag_) + ", " + std::to_string(max_tag_) + "]");
      }
      const Index idx = static_cast<Index>(filled + i);
      bool fresh;
      if (dense_) {
        Index& slot = dense_map_[static_cast<std::size_t>(tag - min_tag_)];
        fresh = slot == kNone;
        slot = idx;
      } else {
        fresh = sparse_map_.emplace(tag, idx).second;
      }
      if (!fresh) return err(ctx + ": duplicate node tag " + std::to_string(tag));
      tags[static_cast<std::size_t>(idx)] = tag;
    }
    const int nparams = parametric ? static_cast<int>(edim) : 0;
    for (std::int64_t i = 0; i < n; ++i) {
      const std::int64_t tag = tags[static_cast<std::size_t>(filled + i)];
      auto cctx = [&] { return ctx + ", node " + std::to_string(tag); };
      double x, y, z, u;
      AMESH_RETURN_IF_ERROR(get_real(cctx, x));
      AMESH_RETURN_IF_ERROR(get_real(cctx, y));
      AMESH_RETURN_IF_ERROR(get_real(cctx, z));
      if (z != 0.0) {
        return err(cctx() + ": z = " + fmt_double(z) + "; only planar meshes (z = 0) are read");
      }
      for (int k = 0; k < nparams; ++k) AMESH_RETURN_IF_ERROR(get_real(cctx, u));
      m.xy[static_cast<std::size_t>(filled + i)] = {x, y};
    }
    filled += n;
  }
  if (filled != nnodes) {
    return err("$Nodes: the header declares " + std::to_string(nnodes) +
               " nodes but the blocks hold " + std::to_string(filled));
  }
  // Number the vertices by increasing tag.
  if (!std::is_sorted(tags.begin(), tags.end())) {
    std::vector<Index> order(tags.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](Index a, Index b) { return tags[a] < tags[b]; });
    std::vector<Vec2> xy(m.xy.size());
    for (std::size_t r = 0; r < order.size(); ++r) {
      xy[r] = m.xy[order[r]];
      const std::int64_t tag = tags[order[r]];
      if (dense_) {
        dense_map_[static_cast<std::size_t>(tag - min_tag_)] = static_cast<Index>(r);
      } else {
        sparse_map_[tag] = static_cast<Index>(r);
      }
    }
    m.xy.swap(xy);
  }
  return expect_end("Nodes");
}

Status GmshParser::read_elements() {
  if (!have_nodes_) return err("$Elements before $Nodes");
  if (have_elements_) return err("second $Elements section");
  have_elements_ = true;
  std::int64_t nblocks, nelems, tmin, tmax;
  AMESH_RETURN_IF_ERROR(get_count("$Elements header", 8, nblocks));
  AMESH_RETURN_IF_ERROR(get_count("$Elements header", 4, nelems));
  AMESH_RETURN_IF_ERROR(get_int("$Elements header", tmin));
  AMESH_RETURN_IF_ERROR(get_int("$Elements header", tmax));
  Mesh& m = out_.mesh;
  std::vector<std::int32_t> corner_refs;
  std::int64_t total = 0;
  for (std::int64_t b = 0; b < nblocks; ++b) {
    const std::string ctx = "$Elements block " + std::to_string(b + 1);
    std::int64_t edim, etag, type, n;
    AMESH_RETURN_IF_ERROR(get_int(ctx, edim));
    AMESH_RETURN_IF_ERROR(get_int(ctx, etag));
    AMESH_RETURN_IF_ERROR(get_int(ctx, type));
    const int nn = type_nodes(type);
    if (nn == 0) {
      return err(ctx + ": element type " + type_description(type) +
                 " is not supported (15 point, 1 line, 2 triangle, 3 quadrangle)");
    }
    if (edim != type_dim(type)) {
      return err(ctx + ": element type " + std::to_string(type) + " in an entity of dimension " +
                 std::to_string(edim));
    }
    AMESH_RETURN_IF_ERROR(get_count(ctx, 2 * (nn + 1), n));
    if (n > nelems - total) {
      return err(ctx + ": " + std::to_string(n) + " more elements exceed the " +
                 std::to_string(nelems) + " the $Elements header declares");
    }
    std::int32_t ref = 0;
    if (have_entities_) {
      auto it = entity_ref_[edim].find(etag);
      if (it == entity_ref_[edim].end()) {
        return err(ctx + ": unknown " + std::string(kDimName[edim]) + " entity " +
                   std::to_string(etag));
      }
      ref = it->second;
    }
    for (std::int64_t i = 0; i < n; ++i) {
      std::int64_t etag2, tag;
      AMESH_RETURN_IF_ERROR(get_int(ctx, etag2));
      auto ectx = [&] { return ctx + ", element " + std::to_string(etag2); };
      Index v[4];
      for (int k = 0; k < nn; ++k) {
        AMESH_RETURN_IF_ERROR(get_int(ectx, tag));
        AMESH_RETURN_IF_ERROR(node_index(tag, ectx, v[k]));
      }
      switch (type) {
        case 15:
          m.corners.push_back(v[0]);
          corner_refs.push_back(ref);
          break;
        case 1:
          m.edge.push_back({v[0], v[1]});
          m.edge_ref.push_back(ref);
          break;
        case 2:
          m.tri.push_back({v[0], v[1], v[2]});
          m.tri_ref.push_back(ref);
          break;
        default:
          m.quad.push_back({v[0], v[1], v[2], v[3]});
          m.quad_ref.push_back(ref);
          break;
      }
    }
    total += n;
  }
  if (total != nelems) {
    return err("$Elements: the header declares " + std::to_string(nelems) +
               " elements but the blocks hold " + std::to_string(total));
  }
  if (std::any_of(corner_refs.begin(), corner_refs.end(), [](std::int32_t r) { return r != 0; })) {
    m.vertex_ref.assign(m.xy.size(), 0);
    for (std::size_t i = 0; i < m.corners.size(); ++i) m.vertex_ref[m.corners[i]] = corner_refs[i];
  }
  return expect_end("Elements");
}

Status GmshParser::read_node_data() {
  if (!have_nodes_) return err("$NodeData before $Nodes");
  Field f;
  std::int64_t ns, nr, ni;
  AMESH_RETURN_IF_ERROR(get_count("$NodeData string tags", 2, ns));
  for (std::int64_t i = 0; i < ns; ++i) {
    std::string s;
    auto res = c_.read_quoted(s);
    if (res == TextCursor::kEnd) return err("unexpected end of file in $NodeData");
    if (res == TextCursor::kBad)
      return err("$NodeData: unterminated string " + quote_token(c_.last_token()));
    if (i == 0) f.name = s;
  }
  AMESH_RETURN_IF_ERROR(get_count("$NodeData real tags", 2, nr));
  for (std::int64_t i = 0; i < nr; ++i) {
    double t;
    AMESH_RETURN_IF_ERROR(get_real("$NodeData real tags", t));
  }
  AMESH_RETURN_IF_ERROR(get_count("$NodeData integer tags", 2, ni));
  if (ni < 3) {
    return err("$NodeData '" + f.name + "': " + std::to_string(ni) +
               " integer tags (need time step, number of components, number of nodes)");
  }
  std::int64_t itags[3], t;
  for (std::int64_t i = 0; i < ni; ++i) {
    AMESH_RETURN_IF_ERROR(get_int("$NodeData integer tags", t));
    if (i < 3) itags[i] = t;
  }
  const std::int64_t ncomp = itags[1], n = itags[2];
  const std::string ctx = "$NodeData '" + f.name + "'";
  if (ncomp == 1) {
    f.type = FieldType::kScalar;
  } else if (ncomp == 3) {
    f.type = FieldType::kVector;
  } else if (ncomp == 9) {
    f.type = FieldType::kTensor;
  } else {
    return err(ctx + ": " + std::to_string(ncomp) +
               " components are not supported (1 scalar, 3 vector, 9 tensor)");
  }
  const Index nv = out_.mesh.num_vertices();
  if (n != nv) {
    return err(ctx + ": values for " + std::to_string(n) + " nodes, the mesh has " +
               std::to_string(nv) + " (partial node data is not read)");
  }
  if (n > static_cast<std::int64_t>(c_.remaining() / static_cast<std::size_t>(2 * (ncomp + 1)))) {
    return err(ctx + ": " + std::to_string(n) + " nodes cannot fit in the rest of the file");
  }
  const int nc = num_components(f.type);
  f.values.assign(static_cast<std::size_t>(nv) * nc, 0.0);
  std::vector<char> seen(static_cast<std::size_t>(nv), 0);
  double v[9];
  for (std::int64_t i = 0; i < n; ++i) {
    std::int64_t tag;
    Index idx = kNone;
    AMESH_RETURN_IF_ERROR(get_int(ctx, tag));
    AMESH_RETURN_IF_ERROR(node_index(tag, ctx, idx));
    if (seen[idx]) return err(ctx + ": second value for node " + std::to_string(tag));
    seen[idx] = 1;
    for (std::int64_t k = 0; k < ncomp; ++k) {
      AMESH_RETURN_IF_ERROR(get_real([&] { return ctx + ", node " + std::to_string(tag); }, v[k]));
    }
    double* o = f.values.data() + static_cast<std::size_t>(idx) * nc;
    if (ncomp == 1) {
      o[0] = v[0];
    } else if (ncomp == 3) {
      o[0] = v[0];
      o[1] = v[1];
    } else {
      o[0] = v[0];
      o[1] = 0.5 * (v[1] + v[3]);
      o[2] = v[4];
    }
  }
  out_.fields.push_back(std::move(f));
  return expect_end("NodeData");
}

Status GmshParser::skip_section(const std::string& name) {
  const std::string end = "$End" + name;
  const std::int64_t start = c_.line();
  for (;;) {
    std::string_view t = c_.token();
    if (t.empty()) {
      return line_error(path_, start, "section $" + name + " is not closed by " + end);
    }
    if (t == end) return {};
  }
}

Status GmshParser::run() {
  std::string_view first = c_.token();
  if (first != "$MeshFormat") {
    if (first.empty()) return err("empty file: expected $MeshFormat");
    return err("not a Gmsh MSH file: expected $MeshFormat, found " + quote_token(first));
  }
  AMESH_RETURN_IF_ERROR(read_format());
  for (;;) {
    std::string_view t = c_.token();
    if (t.empty()) break;
    if (t[0] != '$' || t.size() < 2) {
      return err("expected a section like $Nodes, found " + quote_token(t));
    }
    const std::string name(t.substr(1));
    if (name == "MeshFormat") {
      return err("second $MeshFormat");
    } else if (name == "PhysicalNames") {
      AMESH_RETURN_IF_ERROR(read_physical_names());
    } else if (name == "Entities") {
      AMESH_RETURN_IF_ERROR(read_entities());
    } else if (name == "Nodes") {
      AMESH_RETURN_IF_ERROR(read_nodes());
    } else if (name == "Elements") {
      AMESH_RETURN_IF_ERROR(read_elements());
    } else if (name == "NodeData") {
      AMESH_RETURN_IF_ERROR(read_node_data());
    } else if (name.rfind("End", 0) == 0) {
      return err("unexpected " + quote_token(t) + " (no matching section start)");
    } else {
      AMESH_RETURN_IF_ERROR(skip_section(name));
    }
  }
  return {};
}

}  // namespace

Expected<MeshWithFields> read_gmsh(std::string_view text, const std::string& path) {
  GmshParser p(text, path);
  AMESH_RETURN_IF_ERROR(p.run());
  return std::move(p.result());
}

}  // namespace amesh::io::detail
