// geometry_bench: the measurements of docs/geometry.md ("Curved walls: a geometry that survives
// every adaptation"), each section a table printed on stdout.
//
//   geometry_bench --hole [--mmg2d PATH] [--calls 20]   the hole loop: amesh's reconstruction
//                  and geometry beside mmg2d's -hausd loop on the same 400-gon start
//   geometry_bench --naca [--calls 20]                   NACA 0012 in a box, boundary-layer
//                  metric (first cell 1e-5, ratio 1.2): spline geometry vs reconstruction
//   geometry_bench --cylinder                            a curved layer (r = 0.5, first cell
//                  1e-5 and 1e-6) against the circle vs against a 4000-gon
//
// amesh runs in this process through amesh::adapt (the pipeline `amesh adapt --local` runs), with
// analytic metrics: the layer metric is a lambda of the exact distance to the wall. mmg2d runs
// as a child process on Medit files written here (.mesh + a .sol of one size per vertex);
// `--keep DIR` leaves them there.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "amesh/generate/adapt.h"
#include "amesh/generate/domain.h"
#include "amesh/geometry/curve.h"
#include "amesh/io/io.h"
#include "amesh/metric/metric_field.h"

namespace amesh {
namespace {

// A program name without a slash is looked up on PATH (as a shell would); "" when not found.
std::string on_path(const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "";
  for (std::size_t a = 0; a <= dirs.size();) {
    const std::size_t b = std::min(dirs.find(':', a), dirs.size());
    const std::filesystem::path candidate = std::filesystem::path(dirs.substr(a, b - a)) / name;
    if (b > a && std::filesystem::exists(candidate)) return candidate.string();
    a = b + 1;
  }
  return "";
}

constexpr double kPi = std::numbers::pi;
using geometry::Curve;

// ---------------------------------------------------------------------------------------------
// Metric fields.

class UniformField : public MetricField {
 public:
  explicit UniformField(double h) : h_(h) {}
  Metric2 at(Vec2, LocateHint&) const override { return Metric2::isotropic(h_); }
  std::string describe() const override { return "uniform h=" + std::to_string(h_); }

 private:
  double h_;
};

// The distance from p to a wall (>= 0 outside the body, < 0 inside) and the wall's unit normal
// at the nearest point, pointing out of the body.
using WallDistance = std::function<double(Vec2 p, Vec2& normal)>;

// A boundary layer: normal size h1 + (ratio - 1) d (cells growing geometrically by `ratio` from
// h1 at the wall), tangential size max(ht_wall, normal size), both at most `hmax`.
class LayerField : public MetricField {
 public:
  LayerField(WallDistance wall, double h1, double ratio, double ht_wall, double hmax)
      : wall_(std::move(wall)), h1_(h1), ratio_(ratio), ht_(ht_wall), hmax_(hmax) {}
  Metric2 at(Vec2 p, LocateHint&) const override {
    Vec2 n;
    const double d = std::max(0.0, wall_(p, n));
    const double hn = std::min(hmax_, h1_ + (ratio_ - 1) * d);
    const double ht = std::min(hmax_, std::max(ht_, hn));
    return Metric2::from_sizes(hn, ht, std::atan2(n.y, n.x));
  }
  std::string describe() const override { return "layer"; }

 private:
  WallDistance wall_;
  double h1_, ratio_, ht_, hmax_;
};

// ---------------------------------------------------------------------------------------------
// Helpers.

Domain box(Vec2 lo, Vec2 hi) { return Domain::rectangle(lo, hi); }

BoundaryLoop polygon_loop(const std::vector<Vec2>& pts, std::int32_t ref,
                          std::vector<bool> corner = {}) {
  BoundaryLoop l;
  l.points = pts;
  l.edge_refs.assign(pts.size(), ref);
  l.corner = std::move(corner);
  return l;
}

std::vector<Curve> box_curves(Vec2 lo, Vec2 hi) {
  return {Curve::segment(lo, {hi.x, lo.y}, 1), Curve::segment({hi.x, lo.y}, hi, 2),
          Curve::segment(hi, {lo.x, hi.y}, 3), Curve::segment({lo.x, hi.y}, lo, 4)};
}

// Boundary vertices of edges with ref `ref`.
std::vector<Index> wall_vertices(const Mesh& m, std::int32_t ref) {
  std::vector<char> on(m.xy.size(), 0);
  for (std::size_t e = 0; e < m.edge.size(); ++e) {
    if (m.edge_ref.size() == m.edge.size() && m.edge_ref[e] == ref)
      on[m.edge[e][0]] = on[m.edge[e][1]] = 1;
  }
  std::vector<Index> out;
  for (std::size_t v = 0; v < on.size(); ++v) {
    if (on[v]) out.push_back(static_cast<Index>(v));
  }
  return out;
}

Expected<Mesh> adapt_once(const Domain& d, std::shared_ptr<const MetricField> f, bool reconstruct,
                          double hausd, QualityReport* report = nullptr) {
  AdaptInput in{d, std::move(f)};
  AdaptOptions o;
  o.reconstruct = reconstruct;
  o.hausd = hausd;
  o.compute_report = report != nullptr;
  AMESH_ASSIGN_OR_RETURN(AdaptResult r, adapt(in, o));
  if (report) {
    if (!r.report.validity.ok)
      return internal_error("invalid mesh: " + r.report.validity.first_problem);
    *report = r.report;
  }
  return std::move(r.mesh);
}

int fail(const Status& st, const char* what) {
  std::fprintf(stderr, "geometry_bench: %s: %s\n", what, st.to_string().c_str());
  return 1;
}

// ---------------------------------------------------------------------------------------------
// The hole loop.

constexpr Vec2 kHoleCentre{0.5, 0.5};
constexpr double kHoleRadius = 0.3;
constexpr std::int32_t kHoleRef = 5;

Domain hole_polygon() {
  Domain d = box({0, 0}, {1, 1});
  std::vector<Vec2> pts;
  for (int i = 0; i < 400; ++i) {
    const double a = 2 * kPi * i / 400;
    pts.push_back(kHoleCentre + kHoleRadius * Vec2{std::cos(a), std::sin(a)});
  }
  d.loops.push_back(polygon_loop(pts, kHoleRef));
  return d;
}

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  int n = 0;
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    ++n;
  }
};

Range hole_radius(const Mesh& m) {
  Range r;
  for (Index v : wall_vertices(m, kHoleRef)) r.add(norm(m.xy[v] - kHoleCentre));
  return r;
}

// The mesh of the 400-gon start, as mmg2d reads it: vertices, edges, corners, no triangles
// (mmg2d meshes the boundary itself).
Mesh hole_pslg() {
  const Domain d = hole_polygon();
  Mesh m;
  for (const BoundaryLoop& l : d.loops) {
    const Index first = m.num_vertices();
    const Index n = static_cast<Index>(l.points.size());
    for (Index k = 0; k < n; ++k) {
      m.xy.push_back(l.points[k]);
      m.edge.push_back({first + k, first + (k + 1) % n});
      m.edge_ref.push_back(l.edge_refs[k]);
    }
  }
  m.vertex_ref.assign(m.xy.size(), 0);
  m.corners = {0, 1, 2, 3};
  return m;
}

int run_hole(int calls, const std::string& mmg2d, const std::string& mmg_args,
             const std::string& dir) {
  const double hausd = 0.01 * std::sqrt(2.0);  // amesh's default on the unit square
  std::vector<Range> rec, geo, mmg;
  std::vector<int> nv_rec, nv_geo, nv_mmg;
  // amesh, reconstruction: call 1 from the 400-gon, then the previous output's boundary.
  Mesh prev;
  for (int k = 1; k <= calls; ++k) {
    const double h = k % 2 == 1 ? 0.1 : 0.2;
    Domain d = hole_polygon();
    if (k > 1) {
      auto dd = Domain::from_mesh_boundary(prev);
      if (!dd) return fail(dd.status(), "from_mesh_boundary");
      d = *dd;
    }
    auto m = adapt_once(d, std::make_shared<UniformField>(h), true, -1);
    if (!m) return fail(m.status(), "adapt (reconstruct)");
    rec.push_back(hole_radius(*m));
    nv_rec.push_back(m->num_vertices());
    prev = std::move(*m);
  }
  // amesh, geometry sent with every call.
  auto geom = Domain::from_curves(
      {box_curves({0, 0}, {1, 1}), {Curve::circle(kHoleCentre, kHoleRadius, kHoleRef)}});
  if (!geom) return fail(geom.status(), "from_curves");
  for (int k = 1; k <= calls; ++k) {
    const double h = k % 2 == 1 ? 0.1 : 0.2;
    auto m = adapt_once(*geom, std::make_shared<UniformField>(h), false, -1);
    if (!m) return fail(m.status(), "adapt (geometry)");
    geo.push_back(hole_radius(*m));
    nv_geo.push_back(m->num_vertices());
  }
  // mmg2d -hausd, each call on its previous output, a .sol of the call's size per vertex.
  const bool have_mmg = !mmg2d.empty() && std::filesystem::exists(mmg2d);
  if (have_mmg) {
    std::filesystem::create_directories(dir);
    std::string in = dir + "/hole_0.mesh";
    if (Status st = io::write_mesh(hole_pslg(), in); !st.ok()) return fail(st, "write");
    for (int k = 1; k <= calls; ++k) {
      const double h = k % 2 == 1 ? 0.1 : 0.2;
      auto cur = io::read_mesh(in);
      if (!cur) return fail(cur.status(), "read mmg2d mesh");
      io::Solution sol;
      sol.num_vertices = cur->num_vertices();
      sol.fields.push_back({"h", io::FieldType::kScalar,
                            std::vector<double>(static_cast<std::size_t>(sol.num_vertices), h)});
      const std::string base = in.substr(0, in.size() - 5);
      if (Status st = io::write_sol(sol, base + ".sol"); !st.ok()) return fail(st, "write sol");
      const std::string out = dir + "/hole_" + std::to_string(k) + ".mesh";
      const std::string cmd = mmg2d + " -in " + in + " -sol " + base + ".sol -out " + out +
                              " -hausd " + std::to_string(hausd) + " " + mmg_args + " -v -1 > " +
                              dir + "/mmg2d_" + std::to_string(k) + ".log 2>&1";
      if (std::system(cmd.c_str()) != 0) {
        std::fprintf(stderr, "geometry_bench: mmg2d failed: %s\n", cmd.c_str());
        return 1;
      }
      auto res = io::read_mesh(out);
      if (!res) return fail(res.status(), "read mmg2d output");
      mmg.push_back(hole_radius(*res));
      nv_mmg.push_back(res->num_vertices());
      in = out;
    }
  } else {
    std::printf("(mmg2d not found at '%s': its columns are empty)\n", mmg2d.c_str());
  }
  std::printf(
      "hole loop: unit square, hole r = 0.3 (400-gon start), uniform h alternating 0.1 / "
      "0.2, hausd %.5f; mmg2d -hausd %.5f %s\n",
      hausd, hausd, mmg_args.c_str());
  std::printf(
      "| call | h | amesh reconstruct: radius | nv | amesh geometry: radius | nv | mmg2d "
      "-hausd: radius | nv |\n|---|---|---|---|---|---|---|---|\n");
  for (int k = 0; k < calls; ++k) {
    std::printf("| %d | %.1f | %.5f-%.5f | %d | %.5f-%.5f | %d |", k + 1, k % 2 == 0 ? 0.1 : 0.2,
                rec[k].lo, rec[k].hi, nv_rec[k], geo[k].lo, geo[k].hi, nv_geo[k]);
    if (have_mmg) {
      std::printf(" %.5f-%.5f | %d |\n", mmg[k].lo, mmg[k].hi, nv_mmg[k]);
    } else {
      std::printf(" - | - |\n");
    }
  }
  const auto drift = [](const std::vector<Range>& r) {
    return std::max(kHoleRadius - r.back().lo, r.back().hi - kHoleRadius);
  };
  std::printf("radius drift after %d calls (max |r - 0.3|): reconstruct %.2e, geometry %.2e", calls,
              drift(rec), drift(geo));
  if (have_mmg) std::printf(", mmg2d %.2e", drift(mmg));
  std::printf(" (hausd %.2e)\n", hausd);
  return 0;
}

// ---------------------------------------------------------------------------------------------
// NACA 0012 (closed trailing edge), chord [0, 1], as a hole in the box [-1.5, 2.5] x [-1.5, 1.5].

constexpr std::int32_t kWallRef = 5;

// Half thickness at x = u^2 (u in [0, 1]: smooth through the leading edge) and its u-derivative.
double naca_half(double u, double* du = nullptr) {
  const double t = 0.12, x = u * u;
  const double y =
      5 * t *
      (0.2969 * u - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x - 0.1036 * x * x * x * x);
  if (du) {
    *du = 5 * t *
          (0.2969 - 0.1260 * 2 * u - 0.3516 * 4 * x * u + 0.2843 * 6 * x * x * u -
           0.1036 * 8 * x * x * x * u);
  }
  return y;
}

// The airfoil's points: n per side, cosine-spaced in x, from the trailing edge over the upper
// side to the leading edge and back along the lower side (the trailing edge once).
std::vector<Vec2> naca_points(int per_side) {
  std::vector<Vec2> pts;
  for (int i = 0; i < per_side; ++i) {  // upper, x from 1 down to 0 (exclusive)
    const double x = 0.5 * (1 + std::cos(kPi * i / per_side));
    pts.push_back({x, naca_half(std::sqrt(x))});
  }
  for (int i = per_side; i > 0; --i) {  // leading edge, then lower, x from 0 up to 1 (exclusive)
    const double x = 0.5 * (1 + std::cos(kPi * i / per_side));
    pts.push_back({x, -naca_half(std::sqrt(x))});
  }
  pts.front() = {1, 0};  // the formula's trailing edge is 0 only to rounding
  return pts;
}

// Exact distance to the airfoil (a dense sampling in u, then Newton on the nearest sample).
class NacaWall {
 public:
  NacaWall() {
    for (int i = 0; i <= kSamples; ++i) u_.push_back(static_cast<double>(i) / kSamples);
  }
  double operator()(Vec2 p, Vec2& normal) const {
    const double sy = p.y >= 0 ? 1.0 : -1.0;  // the side: symmetric airfoil
    const Vec2 q{p.x, std::abs(p.y)};
    double best = INFINITY, bu = 0;
    for (double u : u_) {
      const double d2 = sq(u * u - q.x) + sq(naca_half(u) - q.y);
      if (d2 < best) best = d2, bu = u;
    }
    for (int it = 0; it < 8; ++it) {  // minimise |C(u) - q|^2, C(u) = (u^2, y(u))
      double dy, dy2;
      const double y = naca_half(bu, &dy);
      const double e = 1e-6;
      double dyp;
      naca_half(std::min(1.0, bu + e), &dyp);
      dy2 = (dyp - dy) / e;
      const Vec2 c{bu * bu, y}, c1{2 * bu, dy}, c2{2, dy2};
      const double g = dot(c - q, c1), hs = dot(c1, c1) + dot(c - q, c2);
      if (!(hs > 0)) break;
      bu = std::clamp(bu - g / hs, 0.0, 1.0);
    }
    double dy;
    const Vec2 c{bu * bu, naca_half(bu, &dy)};
    const Vec2 tangent = normalized(Vec2{2 * bu, dy});
    Vec2 n{tangent.y, -tangent.x};  // outward on the upper side (x grows with u)
    if (bu == 0) n = {-1, 0};
    const double dist = norm(q - c);
    const bool inside = q.x > 0 && q.x < 1 && q.y < naca_half(std::sqrt(q.x));
    normal = {n.x, sy * n.y};
    return inside ? -dist : dist;
  }

 private:
  static double sq(double v) { return v * v; }
  static constexpr int kSamples = 256;
  std::vector<double> u_;
};

int run_naca(int calls, int per_side) {
  const Vec2 lo{-1.5, -1.5}, hi{2.5, 1.5};
  const std::vector<Vec2> pts = naca_points(per_side);
  auto wall = std::make_shared<NacaWall>();
  auto field = std::make_shared<LayerField>([wall](Vec2 p, Vec2& n) { return (*wall)(p, n); }, 1e-5,
                                            1.2, 0.01, 0.1);
  // The geometry: two splines through the points, the upper side from the trailing edge to the
  // leading edge and the lower side back (a loop's only curve must be closed, which would
  // round the trailing edge off).
  const std::size_t le = static_cast<std::size_t>(per_side);
  std::vector<Vec2> upper(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(le) + 1);
  std::vector<Vec2> lower(pts.begin() + static_cast<std::ptrdiff_t>(le), pts.end());
  lower.push_back(pts.front());
  auto su = Curve::spline(upper, false, geometry::SplineParam::kCentripetal, kWallRef);
  auto sl = Curve::spline(lower, false, geometry::SplineParam::kCentripetal, kWallRef);
  if (!su) return fail(su.status(), "airfoil spline");
  if (!sl) return fail(sl.status(), "airfoil spline");
  const auto to_spline = [&](Vec2 p) {
    return std::min(su->project(p).distance, sl->project(p).distance);
  };
  auto geom = Domain::from_curves({box_curves(lo, hi), {*su, *sl}});
  if (!geom) return fail(geom.status(), "from_curves");
  if (Status st = geom->validate(); !st.ok()) return fail(st, "geometry");
  const double hausd = 1e-4;

  std::printf(
      "NACA 0012 (closed trailing edge, %zu points) in [-1.5, 2.5] x [-1.5, 1.5]; layer "
      "metric: normal size 1e-5 + 0.2 d, tangential max(0.01, normal), both <= 0.1; "
      "hausd %.0e\n",
      pts.size(), hausd);
  std::printf(
      "| call | geometry: nv | max dist to its splines | to the true airfoil | TE kept | "
      "reconstruct: nv | max dist to the true airfoil | to the geometry's splines | TE kept "
      "|\n|---|---|---|---|---|---|---|---|---|\n");
  Mesh prev;
  int worst = 0;
  for (int k = 1; k <= calls; ++k) {
    auto g = adapt_once(*geom, field, false, hausd);
    if (!g) return fail(g.status(), "adapt (geometry)");
    double dspline = 0, dgtrue = 0;
    bool te_g = false;
    for (Index v : wall_vertices(*g, kWallRef)) {
      Vec2 n;
      dspline = std::max(dspline, to_spline(g->xy[v]));
      dgtrue = std::max(dgtrue, std::abs((*wall)(g->xy[v], n)));
      te_g = te_g || g->xy[v] == Vec2{1, 0};
    }
    Domain d;
    if (k == 1) {
      d = box(lo, hi);
      d.loops.push_back(polygon_loop(pts, kWallRef));
    } else {
      auto dd = Domain::from_mesh_boundary(prev);
      if (!dd) return fail(dd.status(), "from_mesh_boundary");
      d = *dd;
    }
    auto r = adapt_once(d, field, true, hausd);
    if (!r) return fail(r.status(), "adapt (reconstruct)");
    double dtrue = 0, dsp = 0;
    bool te_r = false;
    for (Index v : wall_vertices(*r, kWallRef)) {
      Vec2 n;
      dtrue = std::max(dtrue, std::abs((*wall)(r->xy[v], n)));
      dsp = std::max(dsp, to_spline(r->xy[v]));
      te_r = te_r || r->xy[v] == Vec2{1, 0};
    }
    if (dspline > 1e-12 || !te_g || !te_r) worst = 1;
    std::printf("| %d | %d | %.1e | %.2e | %s | %d | %.2e | %.2e | %s |\n", k, g->num_vertices(),
                dspline, dgtrue, te_g ? "yes" : "NO", r->num_vertices(), dtrue, dsp,
                te_r ? "yes" : "NO");
    std::fflush(stdout);
    prev = std::move(*r);
  }
  return worst;
}

// ---------------------------------------------------------------------------------------------
// The cylinder layer: r = 0.5 at the origin in [-2, 2]^2.

constexpr double kCylR = 0.5;

struct LayerFigures {
  int nv = 0;
  double gt120 = 0, gt160 = 0, lmax = 0, lmean = 0, unit = 0;
  double sag_max = 0;  // largest distance of a wall edge's midpoint inside
  double row_min = 0, row_med = 0, row_max = 0;  // first row's distance to the circle / h1
  int row_inside = 0, row_n = 0;                 // first-row vertices inside the cylinder
};

LayerFigures layer_figures(const Mesh& m, const QualityReport& q, double h1) {
  LayerFigures f;
  f.nv = m.num_vertices();
  f.gt120 = q.angles.pct_gt120;
  f.gt160 = q.angles.pct_gt160;
  f.lmax = q.edge_length.max;
  f.lmean = q.edge_length.mean;
  f.unit = q.edge_length.pct_unit;
  std::vector<char> wall(m.xy.size(), 0);
  for (std::size_t e = 0; e < m.edge.size(); ++e) {
    if (m.edge_ref[e] != kWallRef) continue;
    wall[m.edge[e][0]] = wall[m.edge[e][1]] = 1;
    const Vec2 mid = 0.5 * (m.xy[m.edge[e][0]] + m.xy[m.edge[e][1]]);
    f.sag_max = std::max(f.sag_max, kCylR - norm(mid));
  }
  // The first row: interior vertices of triangles that have a wall vertex.
  std::vector<char> row(m.xy.size(), 0);
  for (const auto& t : m.tri) {
    bool touches = false;
    for (Index v : t) touches = touches || wall[v];
    if (!touches) continue;
    for (Index v : t) {
      if (!wall[v]) row[v] = 1;
    }
  }
  std::vector<double> d;
  for (std::size_t v = 0; v < m.xy.size(); ++v) {
    if (!row[v]) continue;
    const double dist = norm(m.xy[v]) - kCylR;
    d.push_back(dist / h1);
    if (dist < 0) ++f.row_inside;
  }
  std::sort(d.begin(), d.end());
  f.row_n = static_cast<int>(d.size());
  if (!d.empty()) {
    f.row_min = d.front();
    f.row_max = d.back();
    f.row_med = d[d.size() / 2];
  }
  return f;
}

int run_cylinder(int ngon) {
  const Vec2 lo{-2, -2}, hi{2, 2};
  auto geom = Domain::from_curves({box_curves(lo, hi), {Curve::circle({0, 0}, kCylR, kWallRef)}});
  if (!geom) return fail(geom.status(), "from_curves");
  Domain poly = box(lo, hi);
  std::vector<Vec2> pts;
  for (int i = 0; i < ngon; ++i) {
    const double a = 2 * kPi * i / ngon;
    pts.push_back(kCylR * Vec2{std::cos(a), std::sin(a)});
  }
  poly.loops.push_back(polygon_loop(pts, kWallRef));
  WallDistance circle = [](Vec2 p, Vec2& n) {
    const double r = norm(p);
    n = r > 0 ? p / r : Vec2{1, 0};
    return r - kCylR;
  };
  std::printf(
      "cylinder r = 0.5 in [-2, 2]^2; layer metric: normal size h1 + 0.2 d, tangential "
      "max(0.02, normal), both <= 0.1; default hausd. first row: interior vertices of "
      "the triangles touching the wall, distance to the true circle / h1\n");
  std::printf(
      "| h1 | wall | nv | %% > 120 | %% > 160 | max l_M | mean l_M | %% l_M in "
      "[1/sqrt2, sqrt2] | max chord sag | first row d/h1 min / median / max | first "
      "row inside the circle |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (double h1 : {1e-5, 1e-6}) {
    auto field = std::make_shared<LayerField>(circle, h1, 1.2, 0.02, 0.1);
    for (int which = 0; which < 2; ++which) {
      QualityReport q;
      auto m = adapt_once(which == 0 ? *geom : poly, field, false, -1, &q);
      if (!m) return fail(m.status(), "adapt (cylinder)");
      const LayerFigures f = layer_figures(*m, q, h1);
      std::printf(
          "| %.0e | %s | %d | %.2f | %.2f | %.2f | %.3f | %.1f | %.2e | %.2f / %.2f / "
          "%.2f | %d of %d |\n",
          h1, which == 0 ? "circle" : (std::to_string(ngon) + "-gon").c_str(), f.nv, f.gt120,
          f.gt160, f.lmax, f.lmean, f.unit, f.sag_max, f.row_min, f.row_med, f.row_max,
          f.row_inside, f.row_n);
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace
}  // namespace amesh

int main(int argc, char** argv) {
  CLI::App app{"geometry_bench: the curved-wall measurements of docs/geometry.md"};
  bool hole = false, naca = false, cylinder = false;
  int calls = 20, per_side = 150, ngon = 4000;
  std::string mmg2d = "mmg2d_O3", keep, mmg_args = "-hgrad -1";
  app.add_flag("--hole", hole, "the hole loop (amesh reconstruct / geometry, mmg2d -hausd)");
  app.add_flag("--naca", naca, "NACA 0012 with a boundary-layer metric");
  app.add_flag("--cylinder", cylinder, "the cylinder layer, circle vs polygon");
  app.add_option("--calls", calls, "calls of the loops")->capture_default_str();
  app.add_option("--naca-points", per_side, "airfoil points per side")->capture_default_str();
  app.add_option("--ngon", ngon, "the cylinder's polygon")->capture_default_str();
  app.add_option("--mmg2d", mmg2d, "mmg2d executable ('' = none)")->capture_default_str();
  app.add_option("--mmg2d-args", mmg_args, "mmg2d's options besides -hausd")->capture_default_str();
  app.add_option("--keep", keep, "directory for mmg2d's files (default: a temporary one)");
  CLI11_PARSE(app, argc, argv);
  mmg2d = amesh::on_path(mmg2d);
  if (!hole && !naca && !cylinder) hole = naca = cylinder = true;
  const std::string dir =
      keep.empty() ? (std::filesystem::temp_directory_path() / "geometry_bench").string() : keep;
  int rc = 0;
  if (hole) rc |= amesh::run_hole(calls, mmg2d, mmg_args, dir);
  if (naca) rc |= amesh::run_naca(calls, per_side);
  if (cylinder) rc |= amesh::run_cylinder(ngon);
  return rc;
}
