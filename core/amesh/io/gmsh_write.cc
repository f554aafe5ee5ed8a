// File: amesh/io/gmsh_write.cc
//
// Writing Gmsh MSH 4.1 ASCII with a minimal, consistent model:
//   - one point entity per (distinct) corner vertex, holding that node and a type-15 element;
//     physical tag = the corner's vertex_ref when nonzero;
//   - one curve entity per distinct edge ref, one surface entity per distinct triangle/quad ref;
//     physical tag = the ref when nonzero (ref 0 = no physical tag, which reads back as 0);
//   - every other node lives in surface entity 1; node tags are vertex index + 1;
//   - $PhysicalNames names each physical group "ref<r>";
//   - per-vertex fields as $NodeData: scalars 1 component, vectors 3 (x y 0), tensors 9
//     (m11 m12 0 / m12 m22 0 / 0 0 1).
// Not representable and not written: vertex refs of non-corner vertices, required entities.
#include <algorithm>
#include <limits>
#include <map>

#include "amesh/io/io_internal.h"

namespace amesh::io::detail {
namespace {

struct Box {
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity()};
  void add(Vec2 p) {
    lo[0] = std::min(lo[0], p.x);
    lo[1] = std::min(lo[1], p.y);
    hi[0] = std::max(hi[0], p.x);
    hi[1] = std::max(hi[1], p.y);
  }
  void write(OutFile& out) const {
    const bool empty = lo[0] > hi[0];
    for (int k = 0; k < 2; ++k) out.put(' ').put_double(empty ? 0.0 : lo[k]);
    out.put(" 0");
    for (int k = 0; k < 2; ++k) out.put(' ').put_double(empty ? 0.0 : hi[k]);
    out.put(" 0");
  }
};

struct Entity {
  std::int32_t ref = 0;
  Box box;
};

void write_physicals(OutFile& out, std::int32_t ref) {
  if (ref == 0) {
    out.put(" 0");
  } else {
    out.put(" 1 ").put_int(ref);
  }
}

std::string clean_name(const std::string& s) {
  std::string r = s;
  for (char& c : r) {
    if (c == '"') c = '\'';
    if (c == '\n' || c == '\r') c = ' ';
  }
  return r;
}

}  // namespace

Status write_gmsh(const Mesh& mesh, const std::vector<Field>& fields, const std::string& path) {
  AMESH_RETURN_IF_ERROR(check_mesh_for_write(mesh));
  const std::size_t nv = mesh.xy.size();
  for (const Field& f : fields) AMESH_RETURN_IF_ERROR(check_field_for_write(f, nv, "vertices"));

  // Corners (first occurrence of each vertex) -> point entities 1..np.
  std::vector<Index> point_of(nv, 0);  // point entity tag of a vertex, 0 = none
  std::vector<Index> corner_list;
  for (Index c : mesh.corners) {
    if (point_of[c] == 0) {
      corner_list.push_back(c);
      point_of[c] = static_cast<Index>(corner_list.size());
    }
  }
  auto vref = [&](Index v) { return mesh.vertex_ref.empty() ? 0 : mesh.vertex_ref[v]; };
  // Curves and surfaces by ref (in increasing ref order).
  std::map<std::int32_t, Entity> curves, surfaces;
  for (std::size_t i = 0; i < mesh.edge.size(); ++i) {
    Entity& e = curves[mesh.edge_ref.empty() ? 0 : mesh.edge_ref[i]];
    for (Index v : mesh.edge[i]) e.box.add(mesh.xy[v]);
  }
  for (std::size_t i = 0; i < mesh.tri.size(); ++i) {
    Entity& e = surfaces[mesh.tri_ref.empty() ? 0 : mesh.tri_ref[i]];
    for (Index v : mesh.tri[i]) e.box.add(mesh.xy[v]);
  }
  for (std::size_t i = 0; i < mesh.quad.size(); ++i) {
    Entity& e = surfaces[mesh.quad_ref.empty() ? 0 : mesh.quad_ref[i]];
    for (Index v : mesh.quad[i]) e.box.add(mesh.xy[v]);
  }
  const std::size_t host_nodes = nv - corner_list.size();
  // A surface to hold the non-corner nodes even without any cell.
  const bool extra_surface = surfaces.empty() && host_nodes > 0;
  std::map<std::int32_t, int> curve_tag, surface_tag;
  int next_tag = 0;
  for (auto& [ref, e] : curves) curve_tag[ref] = ++next_tag;
  next_tag = 0;
  for (auto& [ref, e] : surfaces) surface_tag[ref] = ++next_tag;

  OutFile out;
  AMESH_RETURN_IF_ERROR(out.open(path));
  out.put("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");

  // Physical names: one per (dimension, nonzero ref).
  std::vector<std::pair<int, std::int32_t>> physicals;
  for (Index c : corner_list) {
    if (vref(c) != 0) physicals.emplace_back(0, vref(c));
  }
  for (auto& [ref, e] : curves) {
    if (ref != 0) physicals.emplace_back(1, ref);
  }
  for (auto& [ref, e] : surfaces) {
    if (ref != 0) physicals.emplace_back(2, ref);
  }
  std::sort(physicals.begin(), physicals.end());
  physicals.erase(std::unique(physicals.begin(), physicals.end()), physicals.end());
  if (!physicals.empty()) {
    out.put("$PhysicalNames\n").put_int(static_cast<std::int64_t>(physicals.size())).put('\n');
    for (auto& [dim, ref] : physicals) {
      out.put_int(dim).put(' ').put_int(ref).put(" \"ref").put_int(ref).put("\"\n");
    }
    out.put("$EndPhysicalNames\n");
  }

  // Entities.
  out.put("$Entities\n").put_int(static_cast<std::int64_t>(corner_list.size())).put(' ');
  out.put_int(static_cast<std::int64_t>(curves.size())).put(' ');
  out.put_int(static_cast<std::int64_t>(surfaces.size() + (extra_surface ? 1 : 0))).put(" 0\n");
  for (std::size_t i = 0; i < corner_list.size(); ++i) {
    const Vec2 p = mesh.xy[corner_list[i]];
    out.put_int(static_cast<std::int64_t>(i + 1)).put(' ').put_double(p.x).put(' ');
    out.put_double(p.y).put(" 0");
    write_physicals(out, vref(corner_list[i]));
    out.put('\n');
  }
  for (auto& [ref, e] : curves) {
    out.put_int(curve_tag[ref]);
    e.box.write(out);
    write_physicals(out, ref);
    out.put(" 0\n");
  }
  Box all;
  for (const Vec2& p : mesh.xy) all.add(p);
  for (auto& [ref, e] : surfaces) {
    out.put_int(surface_tag[ref]);
    // Surface 1 hosts the nodes: give it the box of all of them.
    (surface_tag[ref] == 1 ? all : e.box).write(out);
    write_physicals(out, ref);
    out.put(" 0\n");
  }
  if (extra_surface) {
    out.put("1");
    all.write(out);
    out.put(" 0 0\n");
  }
  out.put("$EndEntities\n");

  // Nodes.
  const std::size_t nblocks = corner_list.size() + (host_nodes > 0 ? 1 : 0);
  out.put("$Nodes\n").put_int(static_cast<std::int64_t>(nblocks)).put(' ');
  out.put_int(static_cast<std::int64_t>(nv)).put(' ').put_int(nv > 0 ? 1 : 0).put(' ');
  out.put_int(static_cast<std::int64_t>(nv)).put('\n');
  for (std::size_t i = 0; i < corner_list.size(); ++i) {
    const Index v = corner_list[i];
    out.put("0 ").put_int(static_cast<std::int64_t>(i + 1)).put(" 0 1\n");
    out.put_int(v + 1).put('\n');
    out.put_double(mesh.xy[v].x).put(' ').put_double(mesh.xy[v].y).put(" 0\n");
  }
  if (host_nodes > 0) {
    out.put("2 1 0 ").put_int(static_cast<std::int64_t>(host_nodes)).put('\n');
    for (std::size_t v = 0; v < nv; ++v) {
      if (point_of[v] == 0) out.put_int(static_cast<std::int64_t>(v + 1)).put('\n');
    }
    for (std::size_t v = 0; v < nv; ++v) {
      if (point_of[v] == 0) {
        out.put_double(mesh.xy[v].x).put(' ').put_double(mesh.xy[v].y).put(" 0\n");
      }
    }
  }
  out.put("$EndNodes\n");

  // Elements: points, then runs of lines, triangles and quads with equal refs.
  std::int64_t nelem = static_cast<std::int64_t>(mesh.corners.size() + mesh.edge.size() +
                                                 mesh.tri.size() + mesh.quad.size());
  auto ref_of = [](const std::vector<std::int32_t>& refs, std::size_t i) {
    return refs.empty() ? 0 : refs[i];
  };
  // Each run of consecutive cells with the same ref is one block (keeps the cell order).
  auto runs = [&](const std::vector<std::int32_t>& refs, std::size_t n) {
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i) count += i == 0 || ref_of(refs, i) != ref_of(refs, i - 1);
    return count;
  };
  std::int64_t tag = 0;
  auto write_blocks = [&](const auto& cells, const std::vector<std::int32_t>& refs, int dim,
                          int type, std::map<std::int32_t, int>& tags) {
    for (std::size_t a = 0; a < cells.size();) {
      const std::int32_t ref = ref_of(refs, a);
      std::size_t b = a;
      while (b < cells.size() && ref_of(refs, b) == ref) ++b;
      out.put_int(dim).put(' ').put_int(tags[ref]).put(' ').put_int(type).put(' ');
      out.put_int(static_cast<std::int64_t>(b - a)).put('\n');
      for (std::size_t k = a; k < b; ++k) {
        out.put_int(++tag);
        for (Index v : cells[k]) out.put(' ').put_int(v + 1);
        out.put('\n');
      }
      a = b;
    }
  };
  const std::size_t nblk = mesh.corners.size() + runs(mesh.edge_ref, mesh.edge.size()) +
                           runs(mesh.tri_ref, mesh.tri.size()) +
                           runs(mesh.quad_ref, mesh.quad.size());
  out.put("$Elements\n").put_int(static_cast<std::int64_t>(nblk)).put(' ').put_int(nelem);
  out.put(' ').put_int(nelem > 0 ? 1 : 0).put(' ').put_int(nelem).put('\n');
  for (Index c : mesh.corners) {  // a repeated corner goes to its point entity again
    out.put("0 ").put_int(point_of[c]).put(" 15 1\n");
    out.put_int(++tag).put(' ').put_int(c + 1).put('\n');
  }
  write_blocks(mesh.edge, mesh.edge_ref, 1, 1, curve_tag);
  write_blocks(mesh.tri, mesh.tri_ref, 2, 2, surface_tag);
  write_blocks(mesh.quad, mesh.quad_ref, 2, 3, surface_tag);
  out.put("$EndElements\n");

  // Node data.
  for (const Field& f : fields) {
    const int nc = num_components(f.type);
    const int gmsh_nc = nc == 1 ? 1 : nc == 2 ? 3 : 9;
    out.put("$NodeData\n1\n\"").put(clean_name(f.name)).put("\"\n1\n0\n3\n0\n");
    out.put_int(gmsh_nc).put('\n').put_int(static_cast<std::int64_t>(nv)).put('\n');
    for (std::size_t v = 0; v < nv; ++v) {
      const double* x = f.values.data() + v * nc;
      out.put_int(static_cast<std::int64_t>(v + 1));
      if (nc == 1) {
        out.put(' ').put_double(x[0]);
      } else if (nc == 2) {
        out.put(' ').put_double(x[0]).put(' ').put_double(x[1]).put(" 0");
      } else {
        out.put(' ').put_double(x[0]).put(' ').put_double(x[1]).put(" 0 ");
        out.put_double(x[1]).put(' ').put_double(x[2]).put(" 0 0 0 1");
      }
      out.put('\n');
    }
    out.put("$EndNodeData\n");
  }
  return out.close();
}

}  // namespace amesh::io::detail
