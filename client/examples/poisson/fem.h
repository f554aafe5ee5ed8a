// File: client/examples/poisson/fem.h
//
// A small P1 finite-element solver for the Poisson problem -Δu = f on a triangle mesh with
// Dirichlet data u = g on the whole boundary, for the amesh adaptation-loop example: Eigen sparse
// assembly, a SimplicialLDLT solve, and the L2 and H1-seminorm errors against the exact solution
// of a manufactured problem. Not part of the amesh libraries (it is what a user's solver does).
//
//   amesh::examples::TanhLayer problem;                       // u = tanh(100 (y - 0.5 - ...))
//   auto mesh = amesh::client::structured_rectangle(32, 32);
//   amesh::examples::PoissonSolution s = amesh::examples::solve_poisson(mesh, problem);
//   if (!s.ok) { std::cerr << s.message; return 1; }
//   amesh::examples::ErrorNorms e = amesh::examples::error_norms(mesh, s.u, problem);
//   std::cout << e.l2 << " " << e.h1 << "\n";
//
// Quadrature: the load and the errors use a 7-point degree-5 rule (Dunavant) on each triangle,
// composite on n x n sub-triangles where the exact solution varies sharply across the triangle
// (n from the problem's estimate of that variation, see Problem::subdivisions), so that a coarse
// triangle over the layer is integrated as accurately as a fine one.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "amesh/client/job.h"

namespace amesh::examples {

struct Vec {
  double x = 0.0, y = 0.0;
};

// A manufactured problem: the exact solution, its gradient and f = -Δu.
class Problem {
 public:
  virtual ~Problem() = default;
  virtual double u(double x, double y) const = 0;
  virtual Vec grad(double x, double y) const = 0;
  virtual double f(double x, double y) const = 0;
  // Sub-triangles per edge for the quadrature on the triangle (a, b, c); 1 = the plain rule.
  virtual int subdivisions(const std::array<Vec, 3>& /*tri*/) const { return 1; }
};

// u = tanh(k (y - y0 - a sin(2 pi x + phase))): a layer of width ~1/k along a sine curve. The
// defaults (k = 100, y0 = 0.5, a = 0.25, phase 0) are the test case; phase = pi/2 makes
// the layer meet the side walls at right angles (a cosine).
class TanhLayer final : public Problem {
 public:
  explicit TanhLayer(double k = 100.0, double y0 = 0.5, double a = 0.25, double phase = 0.0)
      : k_(k), y0_(y0), a_(a), phase_(phase) {}
  double u(double x, double y) const override;
  Vec grad(double x, double y) const override;
  double f(double x, double y) const override;
  // n = ceil(k * (range of the level function s over the triangle) / 0.3), at most 24, and 1 when
  // the triangle is farther than 6/k (in s) from the layer.
  int subdivisions(const std::array<Vec, 3>& tri) const override;
  double level(double x, double y) const;  // s = y - y0 - a sin(2 pi x + phase)

 private:
  double k_, y0_, a_, phase_;
};

// A smooth solution, u = x^2 + 2 y^2 - x y + x, f = -6 (for tests: the errors converge at the
// textbook rates, O(h^2) in L2 and O(h) in H1).
class Quadratic final : public Problem {
 public:
  double u(double x, double y) const override { return x * x + 2 * y * y - x * y + x; }
  Vec grad(double x, double y) const override { return {2 * x - y + 1, 4 * y - x}; }
  double f(double, double) const override { return -6.0; }
};

struct PoissonSolution {
  bool ok = false;
  std::string message;       // why not ok
  std::vector<double> u;     // one value per vertex
  std::size_t unknowns = 0;  // interior vertices
  double assemble_seconds = 0.0, solve_seconds = 0.0;
};

// Boundary vertices: those on the free edges of the triangles. Dirichlet u = problem.u there.
PoissonSolution solve_poisson(const client::MeshData& mesh, const Problem& problem);

struct ErrorNorms {
  double l2 = 0.0;  // ||u - u_h||_L2
  double h1 = 0.0;  // |u - u_h|_H1 (the seminorm)
  double seconds = 0.0;
};
ErrorNorms error_norms(const client::MeshData& mesh, const std::vector<double>& uh,
                       const Problem& problem);

// The vertices on the free edges of the triangles, flagged.
std::vector<bool> boundary_vertices(const client::MeshData& mesh);

}  // namespace amesh::examples
