// P1 finite elements for -Δu = f with Dirichlet data (see fem.h).
#include "poisson/fem.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <unordered_map>
#include <utility>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

namespace amesh::examples {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr double kPi = std::numbers::pi;

// A quadrature point in barycentric coordinates (l1, l2; l0 = 1 - l1 - l2), weight summing to 1.
struct QPoint {
  double l0, l1, l2, w;
};

// Dunavant's 7-point rule, exact for degree 5.
const std::vector<QPoint>& dunavant7() {
  static const std::vector<QPoint> rule = [] {
    std::vector<QPoint> r;
    r.push_back({1.0 / 3, 1.0 / 3, 1.0 / 3, 0.225});
    const double a1 = 0.059715871789770, b1 = 0.470142064105115, w1 = 0.132394152788506;
    const double a2 = 0.797426985353087, b2 = 0.101286507323456, w2 = 0.125939180544827;
    for (auto [a, b, w] : {std::tuple{a1, b1, w1}, std::tuple{a2, b2, w2}}) {
      r.push_back({a, b, b, w});
      r.push_back({b, a, b, w});
      r.push_back({b, b, a, w});
    }
    return r;
  }();
  return rule;
}

// The 7-point rule on each of the n x n sub-triangles of the reference triangle.
const std::vector<QPoint>& composite(int n) {
  static std::map<int, std::vector<QPoint>> cache;  // built once per n; single-threaded example
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  std::vector<QPoint> r;
  const auto& base = dunavant7();
  const double inv = 1.0 / n, wsub = 1.0 / (static_cast<double>(n) * n);
  // Sub-triangle with barycentric (l1, l2) corners p0, p1, p2 (grid units).
  const auto add = [&](double p0a, double p0b, double p1a, double p1b, double p2a, double p2b) {
    for (const QPoint& q : base) {
      const double l1 = (q.l0 * p0a + q.l1 * p1a + q.l2 * p2a) * inv;
      const double l2 = (q.l0 * p0b + q.l1 * p1b + q.l2 * p2b) * inv;
      r.push_back({1.0 - l1 - l2, l1, l2, q.w * wsub});
    }
  };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; i + j < n; ++j) {
      add(i, j, i + 1, j, i, j + 1);
      if (i + j < n - 1) add(i + 1, j, i + 1, j + 1, i, j + 1);
    }
  }
  return cache.emplace(n, std::move(r)).first->second;
}

struct Tri {
  std::array<std::uint32_t, 3> v;
  std::array<Vec, 3> p;
  double area;                  // signed, > 0 for counter-clockwise
  std::array<Vec, 3> grad_phi;  // gradients of the three hat functions
};

Tri triangle(const client::MeshData& m, std::size_t t) {
  Tri k;
  for (int i = 0; i < 3; ++i) {
    k.v[i] = m.triangles[3 * t + i];
    k.p[i] = {m.xy[2 * k.v[i]], m.xy[2 * k.v[i] + 1]};
  }
  const Vec& a = k.p[0];
  const Vec& b = k.p[1];
  const Vec& c = k.p[2];
  const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
  k.area = 0.5 * det;
  // grad phi_i = perp(opposite edge) / (2 area).
  for (int i = 0; i < 3; ++i) {
    const Vec& p = k.p[(i + 1) % 3];
    const Vec& q = k.p[(i + 2) % 3];
    k.grad_phi[i] = {(p.y - q.y) / det, (q.x - p.x) / det};
  }
  return k;
}

bool mesh_indices_ok(const client::MeshData& m, std::string* why) {
  const std::size_t nv = m.num_vertices();
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    if (m.triangles[i] >= nv) {
      *why = "triangle " + std::to_string(i / 3) + ": vertex index out of range";
      return false;
    }
  }
  return true;
}

}  // namespace

double TanhLayer::level(double x, double y) const {
  return y - y0_ - a_ * std::sin(2 * kPi * x + phase_);
}

double TanhLayer::u(double x, double y) const { return std::tanh(k_ * level(x, y)); }

Vec TanhLayer::grad(double x, double y) const {
  const double t = std::tanh(k_ * level(x, y));
  const double g = k_ * (1.0 - t * t);
  const double sx = -2 * kPi * a_ * std::cos(2 * kPi * x + phase_);
  return {g * sx, g};
}

double TanhLayer::f(double x, double y) const {
  // u = tanh(k s): u_ss = -2 k^2 t (1 - t^2), Δu = u_ss |∇s|^2 + u_s Δs, Δs = s_xx.
  const double t = std::tanh(k_ * level(x, y));
  const double sech2 = 1.0 - t * t;
  const double sx = -2 * kPi * a_ * std::cos(2 * kPi * x + phase_);
  const double sxx = 4 * kPi * kPi * a_ * std::sin(2 * kPi * x + phase_);
  const double lap = -2 * k_ * k_ * t * sech2 * (1.0 + sx * sx) + k_ * sech2 * sxx;
  return -lap;
}

int TanhLayer::subdivisions(const std::array<Vec, 3>& tri) const {
  double smin = 1e300, smax = -1e300, lmax = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double s = level(tri[i].x, tri[i].y);
    smin = std::min(smin, s);
    smax = std::max(smax, s);
    const Vec& p = tri[i];
    const Vec& q = tri[(i + 1) % 3];
    lmax = std::max(lmax, std::hypot(q.x - p.x, q.y - p.y));
  }
  // s is linear in y and has |s_xx| <= 4 pi^2 a: between the vertices it leaves their range by at
  // most l^2 |s_xx| / 8.
  const double bulge = lmax * lmax * 4 * kPi * kPi * std::abs(a_) / 8;
  smin -= bulge;
  smax += bulge;
  if (smin > 6.0 / k_ || smax < -6.0 / k_) return 1;  // tanh is flat there (1 - t^2 < 3e-5)
  const double n = std::ceil(k_ * (smax - smin) / 0.3);
  return static_cast<int>(std::clamp(n, 1.0, 24.0));
}

std::vector<bool> boundary_vertices(const client::MeshData& m) {
  std::unordered_map<std::uint64_t, int> count;
  count.reserve(3 * m.num_triangles());
  const auto key = [](std::uint32_t a, std::uint32_t b) {
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(a) << 32) | b;
  };
  for (std::size_t t = 0; t < m.num_triangles(); ++t)
    for (int i = 0; i < 3; ++i)
      ++count[key(m.triangles[3 * t + i], m.triangles[3 * t + (i + 1) % 3])];
  std::vector<bool> on(m.num_vertices(), false);
  for (const auto& [k, c] : count) {
    if (c != 1) continue;
    const auto a = static_cast<std::uint32_t>(k >> 32), b = static_cast<std::uint32_t>(k);
    if (a < on.size()) on[a] = true;
    if (b < on.size()) on[b] = true;
  }
  return on;
}

PoissonSolution solve_poisson(const client::MeshData& mesh, const Problem& problem) {
  PoissonSolution s;
  if (mesh.num_triangles() == 0) {
    s.message = "no triangles";
    return s;
  }
  if (!mesh_indices_ok(mesh, &s.message)) return s;
  const auto t0 = Clock::now();
  const std::size_t nv = mesh.num_vertices();
  const std::vector<bool> on_boundary = boundary_vertices(mesh);
  std::vector<int> dof(nv, -1);
  int n = 0;
  for (std::size_t v = 0; v < nv; ++v)
    if (!on_boundary[v]) dof[v] = n++;
  s.unknowns = static_cast<std::size_t>(n);
  s.u.assign(nv, 0.0);
  for (std::size_t v = 0; v < nv; ++v)
    if (on_boundary[v]) s.u[v] = problem.u(mesh.xy[2 * v], mesh.xy[2 * v + 1]);

  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(9 * mesh.num_triangles());
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const Tri k = triangle(mesh, t);
    if (!(k.area > 0.0)) {
      s.message = "triangle " + std::to_string(t) + " is not counter-clockwise (area " +
                  std::to_string(k.area) + ")";
      return s;
    }
    // Load: composite 7-point rule.
    std::array<double, 3> load{0, 0, 0};
    for (const QPoint& q : composite(problem.subdivisions(k.p))) {
      const double x = q.l0 * k.p[0].x + q.l1 * k.p[1].x + q.l2 * k.p[2].x;
      const double y = q.l0 * k.p[0].y + q.l1 * k.p[1].y + q.l2 * k.p[2].y;
      const double fw = problem.f(x, y) * q.w * k.area;
      load[0] += fw * q.l0;
      load[1] += fw * q.l1;
      load[2] += fw * q.l2;
    }
    for (int i = 0; i < 3; ++i) {
      const int di = dof[k.v[i]];
      if (di < 0) continue;
      rhs[di] += load[i];
      for (int j = 0; j < 3; ++j) {
        const double a =
            k.area * (k.grad_phi[i].x * k.grad_phi[j].x + k.grad_phi[i].y * k.grad_phi[j].y);
        const int dj = dof[k.v[j]];
        if (dj >= 0)
          triplets.emplace_back(di, dj, a);
        else
          rhs[di] -= a * s.u[k.v[j]];  // Dirichlet value moved to the right-hand side
      }
    }
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(triplets.begin(), triplets.end());
  s.assemble_seconds = since(t0);

  const auto t1 = Clock::now();
  if (n > 0) {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(a);
    if (ldlt.info() != Eigen::Success) {
      s.message = "the stiffness matrix could not be factorised";
      return s;
    }
    const Eigen::VectorXd x = ldlt.solve(rhs);
    if (ldlt.info() != Eigen::Success) {
      s.message = "the linear solve failed";
      return s;
    }
    for (std::size_t v = 0; v < nv; ++v)
      if (dof[v] >= 0) s.u[v] = x[dof[v]];
  }
  s.solve_seconds = since(t1);
  s.ok = true;
  return s;
}

ErrorNorms error_norms(const client::MeshData& mesh, const std::vector<double>& uh,
                       const Problem& problem) {
  ErrorNorms e;
  std::string why;
  if (uh.size() != mesh.num_vertices() || !mesh_indices_ok(mesh, &why)) {
    e.l2 = e.h1 = std::nan("");
    return e;
  }
  const auto t0 = Clock::now();
  double l2 = 0.0, h1 = 0.0;
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const Tri k = triangle(mesh, t);
    const double u0 = uh[k.v[0]], u1 = uh[k.v[1]], u2 = uh[k.v[2]];
    const Vec gh{u0 * k.grad_phi[0].x + u1 * k.grad_phi[1].x + u2 * k.grad_phi[2].x,
                 u0 * k.grad_phi[0].y + u1 * k.grad_phi[1].y + u2 * k.grad_phi[2].y};
    // A finer rule than the load's: the error is concentrated where u is sharpest.
    const int nsub = std::min(32, 2 * problem.subdivisions(k.p));
    const double area = std::abs(k.area);
    for (const QPoint& q : composite(nsub)) {
      const double x = q.l0 * k.p[0].x + q.l1 * k.p[1].x + q.l2 * k.p[2].x;
      const double y = q.l0 * k.p[0].y + q.l1 * k.p[1].y + q.l2 * k.p[2].y;
      const double d = problem.u(x, y) - (q.l0 * u0 + q.l1 * u1 + q.l2 * u2);
      const Vec g = problem.grad(x, y);
      l2 += q.w * area * d * d;
      h1 += q.w * area * ((g.x - gh.x) * (g.x - gh.x) + (g.y - gh.y) * (g.y - gh.y));
    }
  }
  e.l2 = std::sqrt(l2);
  e.h1 = std::sqrt(h1);
  e.seconds = since(t0);
  return e;
}

}  // namespace amesh::examples
