// Tests of core/amesh/transfer: clipping and polygon integrals, P1 interpolation (linear fields,
// bitwise exactness at coincident vertices, points outside the source), the conservative L2
// projection (integral to 1e-12 on non-nested meshes with holes and quads), accuracy on an
// adaptation-loop pair of meshes against the analytic function, and the error paths.
#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "amesh/generate/adapt.h"
#include "amesh/generate/domain.h"
#include "amesh/metric/background_field.h"
#include "amesh/metric/hessian.h"
#include "amesh/transfer/transfer.h"
#include "amesh/transfer/transfer_internal.h"
#include "fixtures/fixtures.h"

namespace amesh {
namespace {

using transfer_internal::add_product_integrals;
using transfer_internal::clip_triangles;
using transfer_internal::kMaxClip;
using transfer_internal::polygon_area;

using Fn = std::function<double(Vec2)>;

std::vector<double> sample(const Mesh& m, const Fn& f) {
  std::vector<double> u(m.xy.size());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = f(m.xy[i]);
  return u;
}

// The smooth layer of the acceptance test.
double layer(Vec2 p) { return std::tanh(12.0 * (p.y - 0.5 - 0.2 * std::sin(3.0 * p.x))); }

// A mesh adapted to the Lp (p = 2) metric of f with complexity n, as one step of an adaptation
// loop: the metric comes from f sampled on `background` (Hessian recovery).
Mesh adapted(const Mesh& background, const Fn& f, double n, bool quads = false) {
  LpMetricOptions lp;
  lp.p = 2;
  lp.complexity = n;
  lp.hmin = 1e-3;
  lp.hmax = 0.3;
  auto metrics = lp_metric(background, sample(background, f), lp);
  EXPECT_TRUE(metrics) << metrics.status().to_string();
  Mesh bg;
  bg.xy = background.xy;
  bg.tri = background.tri;
  auto field = BackgroundField::create(bg, std::move(*metrics));
  EXPECT_TRUE(field) << field.status().to_string();
  auto domain = Domain::from_mesh_boundary(background);
  EXPECT_TRUE(domain) << domain.status().to_string();
  AdaptOptions opt;
  opt.quad_dominant = quads;
  auto r = adapt(AdaptInput{*domain, *field}, opt);
  EXPECT_TRUE(r) << r.status().to_string();
  return r ? r->mesh : Mesh{};
}

// The target's triangles (quads split v0-v2; the generator's quads are convex).
std::vector<std::array<Index, 3>> triangles_of(const Mesh& m) {
  std::vector<std::array<Index, 3>> t = m.tri;
  for (const auto& q : m.quad) {
    t.push_back({q[0], q[1], q[2]});
    t.push_back({q[0], q[2], q[3]});
  }
  return t;
}

// L2 norm over the mesh of (P1 field u) - f, by a degree-4 rule (Dunavant, 6 points).
double l2_error(const Mesh& m, const std::vector<double>& u, const Fn& f) {
  static const double kA[2] = {0.445948490915965, 0.091576213509771};
  static const double kW[2] = {0.223381589678011, 0.109951743655322};
  double s = 0.0;
  for (const auto& t : triangles_of(m)) {
    const Vec2 a = m.xy[t[0]], b = m.xy[t[1]], c = m.xy[t[2]];
    const double area = 0.5 * cross(b - a, c - a);
    for (int g = 0; g < 2; ++g) {
      const double l[3] = {kA[g], kA[g], 1.0 - 2.0 * kA[g]};
      for (int r = 0; r < 3; ++r) {
        const double l0 = l[r], l1 = l[(r + 1) % 3], l2 = l[(r + 2) % 3];
        const Vec2 p = l0 * a + l1 * b + l2 * c;
        const double e = l0 * u[t[0]] + l1 * u[t[1]] + l2 * u[t[2]] - f(p);
        s += kW[g] * area * e * e;
      }
    }
  }
  return std::sqrt(s);
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// ---- Geometry ---------------------------------------------------------------------------------

TEST(TransferClip, OverlappingTrianglesGiveTheirIntersection) {
  // K = (0,0) (2,0) (0,2); T = (0,0) (1,0) (1,1) ... the reflection of K: (2,2) (0,2) (2,0).
  const std::array<Vec2, 3> k{{{0, 0}, {2, 0}, {0, 2}}};
  const std::array<Vec2, 3> t{{{2, 2}, {0, 2}, {2, 0}}};
  Vec2 poly[kMaxClip];
  EXPECT_EQ(clip_triangles(k, t, poly), 0);  // they share only the edge (2,0)-(0,2)
  const std::array<Vec2, 3> t2{{{1, -1}, {1, 3}, {-1, 1}}};
  const int n = clip_triangles(k, t2, poly);
  ASSERT_GE(n, 3);
  // K ∩ T2 = K ∩ {x <= 1} ∩ {y >= x - 1}... by hand: the polygon (0,0) (1,0) (1,1) (0,2)
  // cut by the edge (1,3)-(-1,1) (y <= x + 2, inactive in K) -> area 1.5.
  EXPECT_NEAR(polygon_area(poly, n), 1.5, 1e-15);
  EXPECT_EQ(clip_triangles(k, k, poly), 3);
  EXPECT_DOUBLE_EQ(polygon_area(poly, 3), 2.0);
  const std::array<Vec2, 3> far{{{5, 5}, {6, 5}, {5, 6}}};
  EXPECT_EQ(clip_triangles(k, far, poly), 0);
}

TEST(TransferClip, ProductIntegralsOnATriangleAreTheMassMatrix) {
  const std::array<Vec2, 3> k{{{0.1, 0.2}, {1.3, 0.0}, {0.4, 0.9}}};
  std::array<std::array<double, 3>, 3> m{};
  const Vec2 p[3] = {k[0], k[1], k[2]};
  const double area = add_product_integrals(p, 3, k, k, m);
  EXPECT_NEAR(area, 0.5 * cross(k[1] - k[0], k[2] - k[0]), 1e-15);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(m[i][j], area / 12.0 * (i == j ? 2 : 1), 1e-15);
}

TEST(TransferClip, ProductIntegralOfTwoLinearFunctionsOnAPolygon) {
  // On the unit square as a polygon, with K = (0,0) (1,0) (0,1) and T = (1,1) (0,1) (1,0):
  // phi_1^K = x and phi_0^T = x + y - 1, integral over [0,1]^2 of x (x + y - 1) = 1/3 + 1/4 - 1/2.
  const std::array<Vec2, 3> k{{{0, 0}, {1, 0}, {0, 1}}};
  const std::array<Vec2, 3> t{{{1, 1}, {0, 1}, {1, 0}}};
  const Vec2 sq[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::array<std::array<double, 3>, 3> m{};
  EXPECT_NEAR(add_product_integrals(sq, 4, k, t, m), 1.0, 1e-15);
  EXPECT_NEAR(m[1][0], 1.0 / 3.0 + 0.25 - 0.5, 1e-15);
  double sum = 0;
  for (auto& row : m)
    for (double x : row) sum += x;
  EXPECT_NEAR(sum, 1.0, 1e-15);  // the basis functions sum to 1: the area
}

// ---- P1 interpolation ---------------------------------------------------------------------------

TEST(TransferP1, ReproducesLinearFields) {
  const Mesh from = fixtures::jittered_grid(9, 0.2, 3);
  const Mesh to = fixtures::jittered_grid(13, 0.2, 7);
  const Fn lin = [](Vec2 p) { return 2.0 * p.x - 3.0 * p.y + 0.5; };
  TransferStats st;
  auto t = FieldTransfer::build(from, to, TransferMode::kP1);
  ASSERT_TRUE(t) << t.status().to_string();
  auto u = t->apply(sample(from, lin), {}, &st);
  ASSERT_TRUE(u) << u.status().to_string();
  ASSERT_EQ(u->size(), to.xy.size());
  for (std::size_t i = 0; i < u->size(); ++i) EXPECT_NEAR((*u)[i], lin(to.xy[i]), 1e-14) << i;
  EXPECT_EQ(st.outside_vertices, 0);
  EXPECT_EQ(st.coincident_vertices, 4);  // only the square's corners coincide
}

TEST(TransferP1, BitwiseExactAtCoincidentVertices) {
  // Every vertex of the 6 x 6 grid is a vertex of the 12 x 12 grid; values are random.
  const Mesh from = fixtures::unit_square_grid(6);
  const Mesh to = fixtures::unit_square_grid(12);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(-1e3, 1e3);
  std::vector<double> u(from.xy.size());
  for (double& x : u) x = d(rng);
  u[3] = -0.0;
  TransferStats st;
  auto t = FieldTransfer::build(from, to, TransferMode::kP1);
  ASSERT_TRUE(t);
  auto v = t->apply(u, {}, &st);
  ASSERT_TRUE(v);
  EXPECT_EQ(st.coincident_vertices, 49);
  for (int j = 0; j <= 6; ++j)
    for (int i = 0; i <= 6; ++i) {
      const double a = u[static_cast<std::size_t>(j * 7 + i)];
      const double b = (*v)[static_cast<std::size_t>(2 * j * 13 + 2 * i)];
      EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << i << " " << j << ": " << a << " vs " << b;
    }
  // A midpoint of a cell edge: the mean of its two ends.
  EXPECT_NEAR((*v)[1], 0.5 * (u[0] + u[1]), 1e-12);
}

TEST(TransferP1, PointsOutsideTakeTheNearestBoundaryValue) {
  // Target [-0.25, 1.25] x [0, 1] over a source [0, 1]^2 carrying u = x + 2 y: a target vertex at
  // (-0.25, y) takes u(0, y) = 2 y.
  const Mesh from = fixtures::unit_square_grid(4);
  const Mesh to = fixtures::rectangle_grid({-0.25, 0.0}, {1.25, 1.0}, 6, 4);
  auto t = FieldTransfer::build(from, to, TransferMode::kP1);
  ASSERT_TRUE(t) << t.status().to_string();
  TransferStats st;
  auto v = t->apply(sample(from, [](Vec2 p) { return p.x + 2 * p.y; }), {}, &st);
  ASSERT_TRUE(v);
  EXPECT_EQ(st.outside_vertices, 2 * 5);
  for (std::size_t i = 0; i < to.xy.size(); ++i) {
    const Vec2 p = to.xy[i];
    EXPECT_NEAR((*v)[i], std::clamp(p.x, 0.0, 1.0) + 2 * p.y, 1e-14) << p.x << " " << p.y;
  }
}

TEST(TransferP1, AcrossAHoleAndFromQuads) {
  // Source with quads; target the square with a hole; the linear field is reproduced.
  const Mesh q = fixtures::quad_mesh(6);
  const Mesh to = fixtures::jittered_grid(11, 0.15, 2);
  const Fn lin = [](Vec2 p) { return 1.0 - p.x + 4.0 * p.y; };
  auto v = transfer_p1(q, sample(q, lin), to);
  ASSERT_TRUE(v) << v.status().to_string();
  for (std::size_t i = 0; i < v->size(); ++i) EXPECT_NEAR((*v)[i], lin(to.xy[i]), 1e-13);
  const Mesh hole = fixtures::square_with_hole(4);
  const Mesh hole2 = fixtures::square_with_hole(5);
  auto w = transfer_p1(hole, sample(hole, lin), hole2);
  ASSERT_TRUE(w) << w.status().to_string();
  for (std::size_t i = 0; i < w->size(); ++i) EXPECT_NEAR((*w)[i], lin(hole2.xy[i]), 1e-13);
}

// ---- Conservative projection --------------------------------------------------------------------

void expect_conservative(const Mesh& from, const Mesh& to, const Fn& f, const char* what) {
  SCOPED_TRACE(what);
  const std::vector<double> u = sample(from, f);
  auto t = FieldTransfer::build(from, to, TransferMode::kConservative);
  ASSERT_TRUE(t) << t.status().to_string();
  TransferStats st;
  auto v = t->apply(u, {}, &st);
  ASSERT_TRUE(v) << v.status().to_string();
  const double before = integrate_p1(from, u), after = integrate_p1(to, *v);
  EXPECT_LT(rel(after, before), 1e-12) << before << " -> " << after;
  EXPECT_NEAR(st.overlap_area, st.target_area, 1e-12 * st.target_area);
  EXPECT_NEAR(st.overlap_area, st.source_area, 1e-12 * st.target_area);
  EXPECT_GT(st.supermesh_polygons, to.num_triangles());
  EXPECT_LT(st.solver_residual, 1e-12);
}

TEST(TransferConservative, KeepsTheIntegralOnNonNestedMeshes) {
  const Fn f = [](Vec2 p) { return 1.5 + layer(p) + p.x * p.x; };
  expect_conservative(fixtures::jittered_grid(17, 0.2, 1), fixtures::jittered_grid(23, 0.2, 9), f,
                      "jittered grids");
  expect_conservative(fixtures::unit_square_grid(10), fixtures::quad_mesh(7), f, "into quads");
  expect_conservative(fixtures::quad_mesh(9, true), fixtures::jittered_grid(8, 0.2, 4), f,
                      "from quads");
  expect_conservative(fixtures::square_with_hole(4), fixtures::square_with_hole(7), f,
                      "with a hole");
  expect_conservative(fixtures::l_shape(5), fixtures::l_shape(3), f, "L-shape");
}

TEST(TransferConservative, KeepsTheIntegralOnGeneratedMeshes) {
  // Two different adapted meshes of the square with a hole (from different complexities), and an
  // adapted quad-dominant target.
  const Mesh bg = fixtures::square_with_hole(12);
  const Fn f = [](Vec2 p) { return std::tanh(4.0 * (p.y - 1.5 - 0.3 * p.x)) + 2.0; };
  const Mesh a = adapted(bg, f, 800);
  const Mesh b = adapted(bg, f, 1300);
  const Mesh c = adapted(bg, f, 900, true);
  ASSERT_GT(a.xy.size(), 200u);
  ASSERT_GT(c.quad.size(), 10u);
  expect_conservative(a, b, f, "adapted -> adapted");
  expect_conservative(b, c, f, "adapted -> quad-dominant");
  expect_conservative(c, a, f, "quad-dominant -> adapted");
}

TEST(TransferConservative, ReproducesLinearFieldsAndConstants) {
  const Mesh from = fixtures::jittered_grid(12, 0.2, 11);
  const Mesh to = fixtures::quad_mesh(9);
  const Fn lin = [](Vec2 p) { return 3.0 * p.x + p.y - 2.0; };
  auto v = transfer_conservative(from, sample(from, lin), to);
  ASSERT_TRUE(v) << v.status().to_string();
  for (std::size_t i = 0; i < v->size(); ++i) EXPECT_NEAR((*v)[i], lin(to.xy[i]), 1e-12);
  auto c = transfer_conservative(from, std::vector<double>(from.xy.size(), 7.0), to);
  ASSERT_TRUE(c);
  for (double x : *c) EXPECT_NEAR(x, 7.0, 1e-13);
  auto z = transfer_conservative(from, std::vector<double>(from.xy.size(), 0.0), to);
  ASSERT_TRUE(z);
  for (double x : *z) EXPECT_EQ(x, 0.0);
}

TEST(TransferConservative, IntegralOverTheOverlapWhenTheTargetIsLarger) {
  // Target [0, 1.5] x [0, 1] over a source [0, 1]^2 carrying 1: the integral of the result is
  // the overlap's area, 1 (Galerkin projection with nothing to project outside the source).
  const Mesh from = fixtures::jittered_grid(7, 0.2);
  const Mesh to = fixtures::rectangle_grid({0, 0}, {1.5, 1}, 9, 6);
  auto t = FieldTransfer::build(from, to, TransferMode::kConservative);
  ASSERT_TRUE(t);
  TransferStats st;
  auto v = t->apply(std::vector<double>(from.xy.size(), 1.0), {}, &st);
  ASSERT_TRUE(v);
  EXPECT_NEAR(st.overlap_area, 1.0, 1e-13);
  EXPECT_NEAR(st.target_area, 1.5, 1e-13);
  EXPECT_NEAR(integrate_p1(to, *v), 1.0, 1e-12);
}

TEST(TransferConservative, CurvedBoundaryResampledByChords) {
  // A disk as a 96-gon fan, and a generated mesh of it with fewer boundary points: the new
  // domain is inside the old one. P1: nothing outside. Conservative: the overlap is the new
  // domain, the slivers between the chords and the old boundary are reported, and the integral
  // kept is the one over the overlap.
  const Mesh disk = fixtures::fan(96);
  auto domain = Domain::from_mesh_boundary(disk);
  ASSERT_TRUE(domain) << domain.status().to_string();
  Mesh bg;
  bg.xy = disk.xy;
  bg.tri = disk.tri;
  auto field =
      BackgroundField::create(bg, std::vector<Metric2>(disk.xy.size(), Metric2::isotropic(0.15)));
  ASSERT_TRUE(field);
  auto r = adapt(AdaptInput{*domain, *field});
  ASSERT_TRUE(r) << r.status().to_string();
  const Mesh& to = r->mesh;
  const std::vector<double> one(disk.xy.size(), 1.0);
  auto p1 = FieldTransfer::build(disk, to, TransferMode::kP1);
  ASSERT_TRUE(p1);
  TransferStats sp;
  const Fn lin = [](Vec2 q) { return 0.5 + q.x - 2.0 * q.y; };
  auto lv = p1->apply(sample(disk, lin), {}, &sp);
  ASSERT_TRUE(lv);
  EXPECT_EQ(sp.outside_vertices, 0);  // boundary points on the 96-gon, up to rounding
  for (std::size_t i = 0; i < lv->size(); ++i) EXPECT_NEAR((*lv)[i], lin(to.xy[i]), 1e-13);
  auto c = FieldTransfer::build(disk, to, TransferMode::kConservative);
  ASSERT_TRUE(c);
  TransferStats sc;
  auto v = c->apply(one, {}, &sc);
  ASSERT_TRUE(v);
  EXPECT_NEAR(sc.overlap_area, sc.target_area, 1e-12);
  EXPECT_LT(sc.overlap_area, sc.source_area * (1 - 1e-6)) << "the chords cut the 96-gon";
  EXPECT_NEAR(integrate_p1(to, *v), sc.overlap_area, 1e-12);
  for (double x : *v) EXPECT_NEAR(x, 1.0, 1e-12);
}

// ---- Accuracy against the analytic function -----------------------------------------------------

// The adaptation loop: the solution u_old = I_old f lives on the previous mesh ("old", adapted
// to f with complexity n_old); the new mesh is adapted to the metric recovered from u_old with
// complexity n_new. The transferred field's L2 error against f on the new mesh (degree-4
// quadrature on the new mesh) is compared with the new mesh's own P1 interpolation error
// ||I_new f - f||. Measured (n_old -> n_new: P1 ratio, conservative ratio):
//   2000 -> 1000: 1.37, 0.63    4000 -> 1000: 1.18, 0.49    1000 -> 1000: 1.85, 1.01
// P1 interpolation of an interpolant adds the old mesh's error at the new vertices, so it meets
// the 1.5x bound once the old mesh has about twice the new one's vertices (the new mesh is
// coarsened, or the loop refines: the old mesh is finer where it matters); on comparable meshes
// it stays below 2x. The L2 projection meets 1.5x already on comparable meshes.
struct LoopCase {
  double n_old, n_new;
  double p1_bound, conservative_bound;
};

class TransferAccuracy : public ::testing::TestWithParam<LoopCase> {};

TEST_P(TransferAccuracy, ErrorAgainstTheAnalyticFunction) {
  const LoopCase c = GetParam();
  const Mesh bg = fixtures::unit_square_grid(60);
  const Mesh old_mesh = adapted(bg, layer, c.n_old);
  const std::vector<double> u_old = sample(old_mesh, layer);
  const Mesh new_mesh = adapted(old_mesh, layer, c.n_new);
  ASSERT_GT(new_mesh.xy.size(), 100u);
  const double e_interp = l2_error(new_mesh, sample(new_mesh, layer), layer);
  const double e_old = l2_error(old_mesh, u_old, layer);
  for (TransferMode mode : {TransferMode::kP1, TransferMode::kConservative}) {
    auto v = transfer_field(old_mesh, u_old, new_mesh, mode);
    ASSERT_TRUE(v) << v.status().to_string();
    const double e = l2_error(new_mesh, *v, layer);
    std::printf(
        "  n_old %.0f (%zu v, e %.3e) -> n_new %.0f (%zu v, e_interp %.3e): %s %.3e, "
        "ratio %.3f\n",
        c.n_old, old_mesh.xy.size(), e_old, c.n_new, new_mesh.xy.size(), e_interp,
        transfer_mode_name(mode), e, e / e_interp);
    const double bound = mode == TransferMode::kP1 ? c.p1_bound : c.conservative_bound;
    EXPECT_LE(e, bound * e_interp) << transfer_mode_name(mode);
    EXPECT_GE(e, 0.3 * e_interp) << "suspiciously small: is the error measured?";
  }
}

INSTANTIATE_TEST_SUITE_P(Loop, TransferAccuracy,
                         ::testing::Values(LoopCase{2000, 1000, 1.5, 1.5},
                                           LoopCase{4000, 1000, 1.5, 1.5},
                                           LoopCase{1000, 1000, 2.0, 1.5}));

// ---- Several fields, errors, cancellation -------------------------------------------------------

TEST(TransferFields, ApplyAllMatchesOneByOne) {
  const Mesh from = fixtures::jittered_grid(10, 0.2, 2);
  const Mesh to = fixtures::quad_mesh(8);
  const std::vector<double> a = sample(from, layer);
  const std::vector<double> b = sample(from, [](Vec2 p) { return p.x * p.y; });
  for (TransferMode mode : {TransferMode::kP1, TransferMode::kConservative}) {
    auto t = FieldTransfer::build(from, to, mode);
    ASSERT_TRUE(t);
    const std::span<const double> both[2] = {a, b};
    auto all = t->apply_all(both);
    ASSERT_TRUE(all);
    ASSERT_EQ(all->size(), 2u);
    EXPECT_EQ((*all)[0], *t->apply(a));
    EXPECT_EQ((*all)[1], *t->apply(b));
    EXPECT_EQ(t->source_vertices(), from.num_vertices());
    EXPECT_EQ(t->target_vertices(), to.num_vertices());
  }
}

TEST(TransferErrors, WrongLengthAndNonFiniteValues) {
  const Mesh from = fixtures::unit_square_grid(3);
  const Mesh to = fixtures::unit_square_grid(4);
  for (TransferMode mode : {TransferMode::kP1, TransferMode::kConservative}) {
    std::vector<double> u(from.xy.size(), 1.0);
    auto short_values = transfer_field(from, std::span(u).first(5), to, mode);
    ASSERT_FALSE(short_values);
    EXPECT_EQ(short_values.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(short_values.status().message().find("5 values for the 16 vertices"),
              std::string::npos)
        << short_values.status().message();
    u[7] = std::nan("");
    auto nan = transfer_field(from, u, to, mode);
    ASSERT_FALSE(nan);
    EXPECT_EQ(nan.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(nan.status().message().find("values[7] is NaN"), std::string::npos);
    u[7] = 1.0;
    u[2] = -INFINITY;
    auto inf = transfer_field(from, u, to, mode);
    ASSERT_FALSE(inf);
    EXPECT_NE(inf.status().message().find("values[2] is infinite"), std::string::npos);
    // apply_all names the field.
    auto t = FieldTransfer::build(from, to, mode);
    ASSERT_TRUE(t);
    const std::vector<double> ok(from.xy.size(), 1.0);
    const std::span<const double> two[2] = {ok, u};
    auto all = t->apply_all(two);
    ASSERT_FALSE(all);
    EXPECT_NE(all.status().message().find("fields[1][2] is infinite"), std::string::npos)
        << all.status().message();
  }
}

TEST(TransferErrors, BadMeshes) {
  const Mesh good = fixtures::unit_square_grid(3);
  Mesh empty_src;
  empty_src.xy = good.xy;
  auto e = FieldTransfer::build(empty_src, good, TransferMode::kP1);
  ASSERT_FALSE(e);
  EXPECT_EQ(e.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(e.status().message().find("source: the mesh has no triangles"), std::string::npos);

  Mesh bad_index = fixtures::unit_square_grid(3, false);
  bad_index.tri[4][1] = 99;
  auto b = FieldTransfer::build(bad_index, good, TransferMode::kP1);
  ASSERT_FALSE(b);
  EXPECT_NE(b.status().message().find("source: triangle 4: vertex index 99 out of range"),
            std::string::npos)
      << b.status().message();

  Mesh inverted = fixtures::unit_square_grid(3, false);
  std::swap(inverted.tri[2][0], inverted.tri[2][1]);
  auto i = FieldTransfer::build(good, inverted, TransferMode::kConservative);
  ASSERT_FALSE(i);
  EXPECT_NE(i.status().message().find("target: triangle 2 is not counter-clockwise"),
            std::string::npos)
      << i.status().message();

  Mesh nan_xy = fixtures::unit_square_grid(3, false);
  nan_xy.xy[5].x = std::nan("");
  auto n = FieldTransfer::build(good, nan_xy, TransferMode::kP1);
  ASSERT_FALSE(n);
  EXPECT_NE(n.status().message().find("target: vertex 5 has a non-finite coordinate"),
            std::string::npos);

  Mesh lonely = good;
  lonely.xy.push_back({0.5, 0.5});
  auto l = FieldTransfer::build(good, lonely, TransferMode::kConservative);
  ASSERT_FALSE(l);
  EXPECT_NE(l.status().message().find("target: vertex 16 is in no element"), std::string::npos);
  // P1 interpolates a vertex in no element all the same.
  auto p = transfer_p1(good, sample(good, [](Vec2 q) { return q.x; }), lonely);
  ASSERT_TRUE(p) << p.status().to_string();
  EXPECT_NEAR(p->back(), 0.5, 1e-15);
}

TEST(TransferErrors, Cancelled) {
  const Mesh from = fixtures::unit_square_grid(40);
  const Mesh to = fixtures::jittered_grid(70, 0.2);
  const auto stop = [] { return true; };
  for (TransferMode mode : {TransferMode::kP1, TransferMode::kConservative}) {
    auto r = transfer_field(from, sample(from, layer), to, mode, stop);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.status().code(), StatusCode::kCancelled);
  }
}

TEST(TransferIntegrate, P1Integral) {
  const Mesh q = fixtures::quad_mesh(4);
  EXPECT_NEAR(integrate_p1(q, sample(q, [](Vec2 p) { return p.x + p.y; })), 1.0, 1e-15);
  EXPECT_EQ(integrate_p1(q, std::vector<double>(3, 1.0)), 0.0);
}

}  // namespace
}  // namespace amesh
