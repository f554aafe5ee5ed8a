#include "amesh/metric/background_field.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "amesh/mesh/strict_filter.h"
#include "amesh/metric/sym2_spectral.h"

namespace amesh {
namespace {

// Barycentric coordinates of p in triangle (a, b, c), clamped to the triangle (for points that
// are on or a rounding error away from it: the nearest-boundary answer of locate()).
std::array<double, 3> clamped_bary(Vec2 a, Vec2 b, Vec2 c, Vec2 p) {
  const double area = cross(b - a, c - a);
  std::array<double, 3> w{1.0 / 3, 1.0 / 3, 1.0 / 3};
  if (!(area > 0.0)) return w;
  w[0] = std::max(0.0, cross(b - p, c - p) / area);
  w[1] = std::max(0.0, cross(c - p, a - p) / area);
  w[2] = std::max(0.0, cross(a - p, b - p) / area);
  const double s = w[0] + w[1] + w[2];
  if (!(s > 0.0)) return {1.0 / 3, 1.0 / 3, 1.0 / 3};
  for (double& x : w) x /= s;
  return w;
}

// Most queries fall strictly inside the hint's triangle (the previous query's, a step away along
// a walk) or a few triangles from it: a short walk first, each step across the first edge p is
// surely beyond, each triangle tested inline by the locator's own filter (strict_filter.h), the
// barycentrics its sub-areas over their sum as the locator gives them. A triangle that holds p
// strictly inside is the only one, so the answer is the locator's to the bit, without its calls
// (chi from the 200x200 grid: adapt() 314M -> 295M instructions with the hint and the triangle
// across, 280M with 4 steps, 273M with 16; 23% of the queries went past the first two). The same
// walk inside Locator::locate, each step a call, gave 318M: the cell lists find those points in
// about one test. False for points on an edge or a vertex, or outside, and walks that do not
// arrive: the locator answers those.
bool walk_from_hint(const Mesh& mesh, Vec2 p, Index hint, Index* t_out,
                    std::array<double, 3>* bary) {
  constexpr int kSteps = 16;
  if (hint < 0 || hint >= mesh.num_triangles()) return false;
  Index t = hint;
  for (int step = 0; step < kSteps; ++step) {
    const auto& v = mesh.tri[t];
    const StrictFilter f = strict_filter(mesh.xy[v[0]], mesh.xy[v[1]], mesh.xy[v[2]], p);
    if (f.beyond < 0) {
      const double s = f.w[0] + f.w[1] + f.w[2];
      if (!f.sure || !(s > 0.0) || !std::isfinite(s)) return false;
      *t_out = t;
      *bary = {f.w[0] / s, f.w[1] / s, f.w[2] / s};
      return true;
    }
    if (step == kSteps - 1) return false;
    t = mesh.tri_nbr[t][f.beyond];
    if (t == kNone) return false;
  }
  return false;
}

}  // namespace

Expected<std::shared_ptr<const BackgroundField>> BackgroundField::create(
    Mesh mesh, std::vector<Metric2> metrics, MetricInterpolation interpolation) {
  const Index nv = mesh.num_vertices();
  if (metrics.size() != mesh.xy.size()) {
    return invalid_argument("background field: " + std::to_string(metrics.size()) +
                            " metrics for " + std::to_string(nv) + " vertices");
  }
  for (Index v = 0; v < nv; ++v) {
    if (!is_finite(mesh.xy[v])) {
      return invalid_argument("background field: vertex " + std::to_string(v) +
                              " has a non-finite coordinate");
    }
  }
  // Quads are split along v0-v2 into two triangles.
  for (Index q = 0; q < mesh.num_quads(); ++q) {
    const auto& v = mesh.quad[q];
    for (int k = 0; k < 4; ++k) {
      if (v[k] < 0 || v[k] >= nv) {
        return invalid_argument("background field: quad " + std::to_string(q) + ": vertex index " +
                                std::to_string(v[k]) + " out of range [0, " + std::to_string(nv) +
                                ")");
      }
    }
    mesh.tri.push_back({v[0], v[1], v[2]});
    mesh.tri.push_back({v[0], v[2], v[3]});
    if (!mesh.tri_ref.empty() || !mesh.quad_ref.empty()) {
      mesh.tri_ref.resize(mesh.tri.size() - 2, 0);
      const std::int32_t ref = q < static_cast<Index>(mesh.quad_ref.size()) ? mesh.quad_ref[q] : 0;
      mesh.tri_ref.push_back(ref);
      mesh.tri_ref.push_back(ref);
    }
  }
  mesh.quad.clear();
  mesh.quad_ref.clear();
  if (mesh.tri.empty()) return invalid_argument("background field: the mesh has no triangle");
  for (Index t = 0; t < mesh.num_triangles(); ++t) {
    const auto& v = mesh.tri[t];
    for (int k = 0; k < 3; ++k) {
      if (v[k] < 0 || v[k] >= nv) {
        return invalid_argument("background field: triangle " + std::to_string(t) +
                                ": vertex index " + std::to_string(v[k]) + " out of range [0, " +
                                std::to_string(nv) + ")");
      }
    }
    const double area2 = cross(mesh.xy[v[1]] - mesh.xy[v[0]], mesh.xy[v[2]] - mesh.xy[v[0]]);
    if (!(area2 > 0.0)) {
      std::ostringstream os;
      os << "background field: triangle " << t << " (" << v[0] << ", " << v[1] << ", " << v[2]
         << ") is not positively oriented (signed area " << 0.5 * area2 << ")";
      return invalid_argument(os.str());
    }
  }
  std::vector<Sym2> stored(metrics.size());
  for (Index v = 0; v < nv; ++v) {
    if (!metrics[v].is_spd()) {  // validate()'s test; its message names the vertex
      AMESH_RETURN_IF_ERROR(
          metrics[v].validate("background field: metric at vertex " + std::to_string(v)));
    }
    stored[v] = to_interpolated(interpolation, metrics[v]);
  }
  AMESH_RETURN_IF_ERROR(build_adjacency(mesh).with_context("background field"));
  return std::shared_ptr<const BackgroundField>(
      new BackgroundField(std::move(mesh), std::move(metrics), std::move(stored), interpolation));
}

Metric2 BackgroundField::at(Vec2 p, LocateHint& hint) const {
  const Index nt = mesh_.num_triangles();
  Index t = kNone;
  std::array<double, 3> w{};
  if (!walk_from_hint(mesh_, p, hint.triangle, &t, &w)) {
    Index start = hint.triangle;
    if (start < 0 || start >= nt) start = kNone;
    const Location loc = locator_.locate(mesh_, p, start);
    t = loc.triangle;
    w = loc.bary;
    if (t < 0 || t >= nt) {
      t = loc.nearest_triangle;
      if (t < 0 || t >= nt) t = start >= 0 ? start : 0;  // locate() promises an answer; be safe
      const auto& v = mesh_.tri[t];
      w = clamped_bary(mesh_.xy[v[0]], mesh_.xy[v[1]], mesh_.xy[v[2]],
                       is_finite(loc.nearest_point) ? loc.nearest_point : mesh_.xy[v[0]]);
    }
  }
  hint.triangle = t;
  const auto& v = mesh_.tri[t];
  const Sym2 s = stored_[v[0]] * w[0] + stored_[v[1]] * w[1] + stored_[v[2]] * w[2];
  return from_interpolated(mode_, s);
}

std::string BackgroundField::describe() const {
  return "background: " + std::to_string(mesh_.num_vertices()) + " vertices, " +
         std::to_string(mesh_.num_triangles()) + " triangles, " + to_string(mode_) +
         " interpolation";
}

}  // namespace amesh
