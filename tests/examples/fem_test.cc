// The example's P1 Poisson solver: closed-form norms of the tanh layer (the quadrature), f = -Δu
// against finite differences, exactness for linear solutions, the textbook rates on a smooth
// problem, Dirichlet data, and the error paths.
#include "poisson/fem.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "amesh/client/loop.h"

namespace amesh::examples {
namespace {

using client::structured_rectangle;

class Linear final : public Problem {
 public:
  double u(double x, double y) const override { return 1.0 + 2.0 * x - 3.0 * y; }
  Vec grad(double, double) const override { return {2.0, -3.0}; }
  double f(double, double) const override { return 0.0; }
};

TEST(TanhLayer, RightHandSideIsMinusTheLaplacian) {
  const TanhLayer p;
  const double h = 1e-4;
  for (auto [x, y] : {std::pair{0.1, 0.62}, std::pair{0.3, 0.73}, std::pair{0.8, 0.27},
                      std::pair{0.5, 0.5}, std::pair{0.37, 0.9}}) {
    const double lap =
        (p.u(x + h, y) + p.u(x - h, y) + p.u(x, y + h) + p.u(x, y - h) - 4 * p.u(x, y)) / (h * h);
    EXPECT_NEAR(p.f(x, y), -lap, 1e-4 * (1 + std::abs(lap))) << x << " " << y;
    const Vec g = p.grad(x, y);
    const double d = 1e-6;  // central differences: error ~ d^2 k^3 / 6
    EXPECT_NEAR(g.x, (p.u(x + d, y) - p.u(x - d, y)) / (2 * d), 1e-5 * (1 + std::abs(g.x)));
    EXPECT_NEAR(g.y, (p.u(x, y + d) - p.u(x, y - d)) / (2 * d), 1e-5 * (1 + std::abs(g.y)));
  }
}

// With u_h = 0 the error norms are the norms of u. For u = tanh(k s), s = y - 1/2 - sin(2 pi x)/4
// and k = 100 (tanh(k/4) = 1 to 1e-21): ||u||^2 = 1 - 2/k, and
// |u|_H1^2 = (4k/3) * integral of (1 + s_x^2) dx = (4k/3)(1 + pi^2/8).
// Coarse triangles straddle the layer: the composite rule must still integrate it.
TEST(ErrorNorms, TanhLayerNormsInClosedForm) {
  const double k = 100.0, pi = std::numbers::pi;
  const TanhLayer p(k);
  for (int n : {4, 12, 60}) {
    const client::MeshData m = structured_rectangle(n, n);
    const ErrorNorms e = error_norms(m, std::vector<double>(m.num_vertices(), 0.0), p);
    EXPECT_NEAR(e.l2 * e.l2, 1.0 - 2.0 / k, 2e-4) << n;
    EXPECT_NEAR(e.h1 * e.h1, 4 * k / 3 * (1 + pi * pi / 8), 2e-3 * 4 * k / 3 * (1 + pi * pi / 8))
        << n;
  }
}

TEST(SolvePoisson, LinearSolutionIsExact) {
  const Linear p;
  // An irregular mesh: perturb the interior vertices of a grid.
  client::MeshData m = structured_rectangle(7, 5);
  const std::vector<bool> b = boundary_vertices(m);
  for (std::size_t v = 0; v < m.num_vertices(); ++v) {
    if (b[v]) continue;
    m.xy[2 * v] += 0.03 * std::sin(7.0 * static_cast<double>(v));
    m.xy[2 * v + 1] += 0.03 * std::cos(5.0 * static_cast<double>(v));
  }
  const PoissonSolution s = solve_poisson(m, p);
  ASSERT_TRUE(s.ok) << s.message;
  EXPECT_EQ(s.unknowns, 6u * 4u);
  for (std::size_t v = 0; v < m.num_vertices(); ++v)
    EXPECT_NEAR(s.u[v], p.u(m.xy[2 * v], m.xy[2 * v + 1]), 1e-12) << v;
  const ErrorNorms e = error_norms(m, s.u, p);
  EXPECT_LT(e.l2, 1e-12);
  EXPECT_LT(e.h1, 1e-11);
}

TEST(SolvePoisson, SmoothProblemConvergesAtTheTextbookRates) {
  const Quadratic p;
  std::vector<ErrorNorms> e;
  for (int n : {8, 16, 32}) {
    const client::MeshData m = structured_rectangle(n, n);
    const PoissonSolution s = solve_poisson(m, p);
    ASSERT_TRUE(s.ok) << s.message;
    // Dirichlet values are the exact ones.
    for (std::size_t v : {std::size_t{0}, static_cast<std::size_t>(n)})
      EXPECT_DOUBLE_EQ(s.u[v], p.u(m.xy[2 * v], m.xy[2 * v + 1]));
    e.push_back(error_norms(m, s.u, p));
  }
  for (std::size_t i = 1; i < e.size(); ++i) {
    EXPECT_NEAR(std::log2(e[i - 1].l2 / e[i].l2), 2.0, 0.1) << i;   // O(h^2)
    EXPECT_NEAR(std::log2(e[i - 1].h1 / e[i].h1), 1.0, 0.05) << i;  // O(h)
  }
}

TEST(SolvePoisson, TanhLayerErrorFallsOnUniformGrids) {
  const TanhLayer p;
  double prev = 1e300;
  for (int n : {10, 20, 40}) {
    const client::MeshData m = structured_rectangle(n, n);
    const PoissonSolution s = solve_poisson(m, p);
    ASSERT_TRUE(s.ok) << s.message;
    const ErrorNorms e = error_norms(m, s.u, p);
    EXPECT_LT(e.l2, prev) << n;
    prev = e.l2;
  }
  // h = 1/40 is still coarser than the layer (width ~1/100): far from the asymptotic O(h^2).
  EXPECT_GT(prev, 0.02);
  EXPECT_LT(prev, 0.2);
}

TEST(SolvePoisson, RejectsBadMeshes) {
  const Quadratic p;
  EXPECT_FALSE(solve_poisson(client::MeshData{}, p).ok);
  client::MeshData m = structured_rectangle(2, 2);
  std::swap(m.triangles[1], m.triangles[2]);  // clockwise
  const PoissonSolution cw = solve_poisson(m, p);
  EXPECT_FALSE(cw.ok);
  EXPECT_NE(cw.message.find("triangle 0"), std::string::npos) << cw.message;
  m = structured_rectangle(2, 2);
  m.triangles[4] = 99;
  const PoissonSolution oob = solve_poisson(m, p);
  EXPECT_FALSE(oob.ok);
  EXPECT_NE(oob.message.find("triangle 1"), std::string::npos) << oob.message;
  EXPECT_TRUE(std::isnan(error_norms(m, std::vector<double>(9, 0.0), p).l2));
  EXPECT_TRUE(std::isnan(error_norms(structured_rectangle(2, 2), {1.0}, p).l2));
}

}  // namespace
}  // namespace amesh::examples
