// What a mesh file says must be kept (Medit Corners, RequiredVertices, Ridges) through
// Domain::from_mesh_boundary and the generator: required vertices and the ends of ridge edges
// are kept where they are, with and without the reconstruction, and the reconstruction does not
// smooth across them (a ridge edge stays a straight segment).
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "amesh/generate/adapt.h"
#include "amesh/generate/domain.h"
#include "amesh/generate/reconstruct.h"
#include "gen_test_util.h"

namespace amesh {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr Vec2 kCentre{0.5, 0.5};

// The unit square with a 40-gon hole of radius 0.3 (ref 5), meshed at h = 0.1.
Mesh holed_mesh() {
  Domain d = Domain::unit_square();
  BoundaryLoop h;
  for (int i = 0; i < 40; ++i) {
    const double a = 2 * kPi * i / 40;
    h.points.push_back({kCentre.x + 0.3 * std::cos(a), kCentre.y + 0.3 * std::sin(a)});
  }
  h.edge_refs.assign(40, 5);
  d.loops.push_back(h);
  AdaptInput in{d, test::constant_field(Metric2::isotropic(0.1))};
  auto r = adapt(in, {});
  EXPECT_TRUE(r.has_value()) << r.status().to_string();
  return r ? r->mesh : Mesh{};
}

// The hole's boundary edges (ref 5), by index in mesh.edge.
std::vector<Index> hole_edges(const Mesh& m) {
  std::vector<Index> out;
  for (Index e = 0; e < m.num_edges(); ++e) {
    if (m.edge_ref[e] == 5) out.push_back(e);
  }
  return out;
}

bool has_vertex_at(const Mesh& m, Vec2 p) {
  for (Vec2 q : m.xy) {
    if (q == p) return true;
  }
  return false;
}

bool is_corner_at(const Mesh& m, Vec2 p) {
  for (Index c : m.corners) {
    if (m.xy[c] == p) return true;
  }
  return false;
}

TEST(KeptEntities, FromMeshBoundaryMarksRequiredVerticesAndRidgeEnds) {
  Mesh m = holed_mesh();
  ASSERT_GT(m.num_edges(), 0);
  const std::vector<Index> hole = hole_edges(m);
  ASSERT_GE(hole.size(), 10u);
  const Index req = m.edge[hole[0]][0];
  const Index ridge = hole[hole.size() / 2];
  m.required_vertices = {req};
  m.ridges = {ridge};
  auto d = Domain::from_mesh_boundary(m);
  ASSERT_TRUE(d.has_value()) << d.status().to_string();
  ASSERT_TRUE(d->validate().ok());
  ASSERT_EQ(d->loops.size(), 2u);
  const BoundaryLoop& l = d->loops[1];
  ASSERT_EQ(l.required.size(), l.points.size());
  int required = 0;
  for (std::size_t k = 0; k < l.points.size(); ++k) {
    if (!l.required[k]) continue;
    ++required;
    const Vec2 p = l.points[k];
    EXPECT_TRUE(p == m.xy[req] || p == m.xy[m.edge[ridge][0]] || p == m.xy[m.edge[ridge][1]]);
  }
  EXPECT_EQ(required, 3);
  // The outer loop has corners, no required points.
  for (bool r : d->loops[0].required) EXPECT_FALSE(r);
  // A required flag array of the wrong size is refused, naming the loop.
  Domain bad = *d;
  bad.loops[1].required.pop_back();
  EXPECT_NE(bad.validate().message().find("loop 1 has"), std::string::npos)
      << bad.validate().to_string();
}

TEST(KeptEntities, RequiredVerticesAndRidgesSurviveAdaptationAndReconstruction) {
  Mesh m = holed_mesh();
  const std::vector<Index> hole = hole_edges(m);
  ASSERT_GE(hole.size(), 10u);
  const Vec2 req = m.xy[m.edge[hole[0]][0]];
  const Index ridge = hole[hole.size() / 2];
  const Vec2 ra = m.xy[m.edge[ridge][0]], rb = m.xy[m.edge[ridge][1]];
  m.required_vertices = {m.edge[hole[0]][0]};
  m.ridges = {ridge};
  auto d = Domain::from_mesh_boundary(m);
  ASSERT_TRUE(d.has_value()) << d.status().to_string();

  // The reconstruction's ridges include them: the ridge edge is a curve of its own, a segment.
  const Domain rec = gen::reconstruct_geometry(*d, 45.0);
  ASSERT_TRUE(rec.has_curves());
  bool straight_ridge = false;
  for (const geometry::Curve& c : rec.loops[1].curves) {
    const Vec2 a = c.point(0), b = c.point(1);
    if ((a == ra && b == rb) || (a == rb && b == ra)) {
      straight_ridge = c.kind() == geometry::Curve::Kind::kSegment;
    }
  }
  EXPECT_TRUE(straight_ridge);

  for (bool reconstruct : {false, true}) {
    SCOPED_TRACE(reconstruct ? "reconstruct" : "polyline");
    AdaptInput in{*d, test::constant_field(Metric2::isotropic(0.02))};
    AdaptOptions o;
    o.reconstruct = reconstruct;
    auto r = adapt(in, o);
    ASSERT_TRUE(r.has_value()) << r.status().to_string();
    ASSERT_TRUE(r->report.validity.ok) << r->report.validity.first_problem;
    for (Vec2 p : {req, ra, rb}) {
      EXPECT_TRUE(has_vertex_at(r->mesh, p)) << p.x << " " << p.y;
      EXPECT_TRUE(is_corner_at(r->mesh, p)) << p.x << " " << p.y;
    }
    // The ridge edge is refined along its chord: its new vertices lie on it.
    const Vec2 e = rb - ra;
    int on_chord = 0;
    for (Vec2 p : r->mesh.xy) {
      const double t = dot(p - ra, e) / dot(e, e);
      if (t > 1e-9 && t < 1 - 1e-9 && std::abs(cross(e, p - ra)) < 1e-12 * dot(e, e)) ++on_chord;
    }
    EXPECT_GE(on_chord, 1);
  }
}

TEST(KeptEntities, OneRequiredVertexStillGetsAReconstruction) {
  // One break in a loop would make its only curve an open one, which a loop cannot have: the
  // reconstruction adds a second break opposite.
  Mesh m = holed_mesh();
  const std::vector<Index> hole = hole_edges(m);
  ASSERT_FALSE(hole.empty());
  m.required_vertices = {m.edge[hole[0]][0]};
  auto d = Domain::from_mesh_boundary(m);
  ASSERT_TRUE(d.has_value()) << d.status().to_string();
  const Domain rec = gen::reconstruct_geometry(*d, 45.0);
  ASSERT_TRUE(rec.has_curves());
  ASSERT_EQ(rec.loops[1].curves.size(), 2u);
  const Vec2 req = m.xy[m.edge[hole[0]][0]];
  EXPECT_TRUE(rec.loops[1].curves[0].point(0) == req || rec.loops[1].curves[1].point(0) == req);
}

}  // namespace
}  // namespace amesh
