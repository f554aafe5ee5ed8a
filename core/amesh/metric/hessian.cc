#include "amesh/metric/hessian.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "amesh/metric/sym2_spectral.h"

namespace amesh {
namespace {

constexpr int kMaxRings = 4;
// Accept a patch fit when cond(A^T A) <= 1e10 (cond(A) <= 1e5) in patch-scaled coordinates.
constexpr double kMinEigenRatio = 1e-10;
// Relative floor of |lambda| before the Lp normalisation.
constexpr double kLambdaFloor = 1e-12;

std::string vertex_str(Index v) { return "vertex " + std::to_string(v); }

// Element e: triangles first, then quads. Fills `out` and returns the vertex count.
int element_vertices(const Mesh& mesh, Index e, std::array<Index, 4>& out) {
  if (e < mesh.num_triangles()) {
    const auto& t = mesh.tri[e];
    out = {t[0], t[1], t[2], kNone};
    return 3;
  }
  out = mesh.quad[e - mesh.num_triangles()];
  return 4;
}

Status check_mesh(const Mesh& mesh, const char* who) {
  const Index nv = mesh.num_vertices();
  for (Index v = 0; v < nv; ++v) {
    if (!is_finite(mesh.xy[v])) {
      return invalid_argument(std::string(who) + ": " + vertex_str(v) +
                              " has a non-finite coordinate");
    }
  }
  auto bad = [&](const char* kind, Index e, Index v) {
    return invalid_argument(std::string(who) + ": " + kind + " " + std::to_string(e) +
                            ": vertex index " + std::to_string(v) + " out of range [0, " +
                            std::to_string(nv) + ")");
  };
  for (Index t = 0; t < mesh.num_triangles(); ++t) {
    for (Index v : mesh.tri[t]) {
      if (v < 0 || v >= nv) return bad("triangle", t, v);
    }
  }
  for (Index q = 0; q < mesh.num_quads(); ++q) {
    for (Index v : mesh.quad[q]) {
      if (v < 0 || v >= nv) return bad("quad", q, v);
    }
  }
  return {};
}

// Vertex -> element CSR (indices checked by check_mesh first).
struct VertexElements {
  std::vector<Index> offsets, elems;
};
VertexElements vertex_elements(const Mesh& mesh) {
  const Index nv = mesh.num_vertices();
  const Index ne = mesh.num_triangles() + mesh.num_quads();
  VertexElements r;
  r.offsets.assign(nv + 1, 0);
  std::array<Index, 4> ev;
  for (Index e = 0; e < ne; ++e) {
    const int k = element_vertices(mesh, e, ev);
    for (int i = 0; i < k; ++i) ++r.offsets[ev[i] + 1];
  }
  for (Index v = 0; v < nv; ++v) r.offsets[v + 1] += r.offsets[v];
  r.elems.resize(r.offsets[nv]);
  std::vector<Index> fill(r.offsets.begin(), r.offsets.end() - 1);
  for (Index e = 0; e < ne; ++e) {
    const int k = element_vertices(mesh, e, ev);
    for (int i = 0; i < k; ++i) r.elems[fill[ev[i]]++] = e;
  }
  return r;
}

// Vertex weights of the P1 (lumped) quadrature: sum over elements around v of |K| / 3
// (a quad counts as its two triangles v0v1v2, v0v2v3).
std::vector<double> vertex_weights(const Mesh& mesh) {
  std::vector<double> w(mesh.xy.size(), 0.0);
  auto add_tri = [&](Index a, Index b, Index c) {
    const double area = 0.5 * std::abs(cross(mesh.xy[b] - mesh.xy[a], mesh.xy[c] - mesh.xy[a]));
    w[a] += area / 3;
    w[b] += area / 3;
    w[c] += area / 3;
  };
  for (const auto& t : mesh.tri) add_tri(t[0], t[1], t[2]);
  for (const auto& q : mesh.quad) {
    add_tri(q[0], q[1], q[2]);
    add_tri(q[0], q[2], q[3]);
  }
  return w;
}

// Fit f(x) ~ c0 + c1 X + c2 Y + c3 X^2/2 + c4 XY + c5 Y^2/2 (+ the four cubic monomials when
// K = 10) on `patch`, in the patch's own frame: (X, Y) = the offsets from x_v along the
// principal axes of the patch, each divided by the patch's extent along it. A layer's patch is
// 100 times thinner across than along; scaled alike in both directions its Y^2 column fell
// below the conditioning test and the fit lost the layer's own second derivative. Returns false
// when ill-conditioned; `h` gets the (minimum-norm when `force`) Hessian at v.
template <int K>
bool fit_patch(const Mesh& mesh, std::span<const double> values, Index v,
               const std::vector<Index>& patch, bool force, Sym2& h) {
  using Mat = Eigen::Matrix<double, K, K>;
  using Vec = Eigen::Matrix<double, K, 1>;
  const Vec2 c = mesh.xy[v];
  Sym2 moments;
  for (Index w : patch) {
    const Vec2 d = mesh.xy[w] - c;
    moments += Sym2{d.x * d.x, d.x * d.y, d.y * d.y};
  }
  const SymEigen axes = sym_eigenvectors(moments);
  double s1 = 0.0, s2 = 0.0;
  for (Index w : patch) {
    const Vec2 d = mesh.xy[w] - c;
    s1 = std::max(s1, std::abs(dot(d, axes.v1)));
    s2 = std::max(s2, std::abs(dot(d, axes.v2)));
  }
  // A patch on one line has no extent across it: scale that axis like the other.
  const double s = std::max(s1, s2);
  if (!(s > 0.0)) {
    h = {};
    return force;
  }
  s1 = std::max(s1, 1e-3 * s);
  s2 = std::max(s2, 1e-3 * s);
  const double fv = values[v];
  const auto row_of = [&](Index w) {
    const Vec2 o = mesh.xy[w] - c;
    const Vec2 d{dot(o, axes.v1) / s1, dot(o, axes.v2) / s2};
    Vec row;
    row(0) = 1.0;
    row(1) = d.x;
    row(2) = d.y;
    row(3) = 0.5 * d.x * d.x;
    row(4) = d.x * d.y;
    row(5) = 0.5 * d.y * d.y;
    if constexpr (K == 10) {
      row(6) = d.x * d.x * d.x;
      row(7) = d.x * d.x * d.y;
      row(8) = d.x * d.y * d.y;
      row(9) = d.y * d.y * d.y;
    }
    return row;
  };
  Vec coef;
  bool ok = false;
  if constexpr (K == 10) {
    // The cubic (boundary vertices only) by SVD of the design matrix itself: the normal
    // equations square its condition number, and lost quadratics' exactness to ~3e-9.
    // Dynamic in both dimensions: Eigen's thin SVD needs a dynamic number of columns.
    Eigen::MatrixXd a(static_cast<Eigen::Index>(patch.size()), K);
    Eigen::VectorXd rhs(static_cast<Eigen::Index>(patch.size()));
    for (std::size_t i = 0; i < patch.size(); ++i) {
      a.row(static_cast<Eigen::Index>(i)) = row_of(patch[i]).transpose();
      rhs(static_cast<Eigen::Index>(i)) = values[patch[i]] - fv;
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const auto& sv = svd.singularValues();  // descending
    if (!(sv(0) > 0.0)) {
      h = {};
      return force;
    }
    const double floor = std::sqrt(kMinEigenRatio);
    ok = sv(K - 1) > floor * sv(0);
    if (!ok && !force) return false;
    svd.setThreshold(floor);
    coef = svd.solve(rhs);
  } else {
    Mat ata = Mat::Zero();
    Vec atb = Vec::Zero();
    for (Index w : patch) {
      const Vec row = row_of(w);
      ata.template selfadjointView<Eigen::Lower>().rankUpdate(row);
      atb += row * (values[w] - fv);
    }
    ata = ata.template selfadjointView<Eigen::Lower>();
    const Eigen::SelfAdjointEigenSolver<Mat> es(ata);
    const Vec& ev = es.eigenvalues();  // ascending
    const double emax = ev(K - 1);
    if (!(emax > 0.0)) {
      h = {};
      return force;
    }
    ok = ev(0) > kMinEigenRatio * emax;
    if (!ok && !force) return false;
    // c = V diag(1/ev) V^T atb, dropping the (near) null space.
    Vec proj = es.eigenvectors().transpose() * atb;
    for (int i = 0; i < K; ++i) proj(i) = ev(i) > kMinEigenRatio * emax ? proj(i) / ev(i) : 0.0;
    coef = es.eigenvectors() * proj;
  }
  // Back to x, y: H = R D H_X D R^T, D = diag(1 / s1, 1 / s2), R = (v1 v2).
  const double q11 = coef(3) / (s1 * s1), q12 = coef(4) / (s1 * s2), q22 = coef(5) / (s2 * s2);
  const Vec2 a = axes.v1, b = axes.v2;
  h = {q11 * a.x * a.x + 2 * q12 * a.x * b.x + q22 * b.x * b.x,
       q11 * a.x * a.y + q12 * (a.x * b.y + a.y * b.x) + q22 * b.x * b.y,
       q11 * a.y * a.y + 2 * q12 * a.y * b.y + q22 * b.y * b.y};
  return ok;
}

// Vertices on an edge that only one element has (the mesh's boundary, whatever its Edges
// say): around each vertex, an edge to a neighbour that only one of its elements holds.
std::vector<char> boundary_vertices(const Mesh& mesh, const VertexElements& ve) {
  std::vector<char> on(mesh.xy.size(), 0);
  std::vector<Index> mates;
  std::array<Index, 4> ev;
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    mates.clear();
    for (Index k = ve.offsets[v]; k < ve.offsets[v + 1]; ++k) {
      const int n = element_vertices(mesh, ve.elems[k], ev);
      for (int i = 0; i < n; ++i) {
        if (ev[i] != v) continue;
        mates.push_back(ev[(i + 1) % n]);
        mates.push_back(ev[(i + n - 1) % n]);
      }
    }
    std::sort(mates.begin(), mates.end());
    for (std::size_t i = 0; i < mates.size() && !on[v];) {
      std::size_t j = i + 1;
      while (j < mates.size() && mates[j] == mates[i]) ++j;
      if (j == i + 1) on[v] = 1;
      i = j;
    }
  }
  return on;
}

Status check_options(const LpMetricOptions& opt) {
  std::ostringstream os;
  if (std::isnan(opt.p) || opt.p < 0) {
    os << "lp_metric: p = " << opt.p << " must be > 0 (0 or inf for L-infinity)";
  } else if (!std::isfinite(opt.complexity) || !(opt.complexity > 0)) {
    os << "lp_metric: complexity = " << opt.complexity << " must be finite and > 0";
  } else if (std::isnan(opt.hmin) || !(opt.hmin > 0) || std::isinf(opt.hmin)) {
    os << "lp_metric: hmin = " << opt.hmin << " must be finite and > 0";
  } else if (std::isnan(opt.hmax) || !(opt.hmax >= opt.hmin)) {
    os << "lp_metric: hmax = " << opt.hmax << " must be >= hmin = " << opt.hmin;
  } else if (std::isnan(opt.max_anisotropy) || !(opt.max_anisotropy >= 1.0)) {
    os << "lp_metric: max_anisotropy = " << opt.max_anisotropy << " must be >= 1";
  } else {
    return {};
  }
  return invalid_argument(os.str());
}

}  // namespace

Expected<std::vector<Sym2>> recover_hessian(const Mesh& mesh, std::span<const double> values) {
  const Index nv = mesh.num_vertices();
  if (values.size() != mesh.xy.size()) {
    return invalid_argument("recover_hessian: " + std::to_string(values.size()) + " values for " +
                            std::to_string(nv) + " vertices");
  }
  for (Index v = 0; v < nv; ++v) {
    if (!std::isfinite(values[v])) {
      std::ostringstream os;
      os << "recover_hessian: value at " << vertex_str(v) << " is not finite (" << values[v] << ")";
      return invalid_argument(os.str());
    }
  }
  AMESH_RETURN_IF_ERROR(check_mesh(mesh, "recover_hessian"));
  const VertexElements ve = vertex_elements(mesh);
  const std::vector<char> boundary = boundary_vertices(mesh, ve);
  std::vector<Sym2> hess(mesh.xy.size());
  std::vector<Index> mark(mesh.xy.size(), kNone);
  std::vector<Index> patch;
  std::array<Index, 4> evs;
  for (Index v = 0; v < nv; ++v) {
    patch.clear();
    patch.push_back(v);
    mark[v] = v;
    std::size_t frontier = 0;
    bool done = false;
    // A quadratic fit on a one-sided patch takes the cubic terms it cannot see into the Hessian
    // (its error grows with the patch's offset from v): boundary vertices fit a cubic.
    const bool cubic = boundary[v];
    const std::size_t need = cubic ? 10 : 6;
    for (int ring = 1; ring <= kMaxRings + (cubic ? 1 : 0) && !done; ++ring) {
      const std::size_t end = patch.size();
      for (std::size_t i = frontier; i < end; ++i) {
        const Index u = patch[i];
        for (Index k = ve.offsets[u]; k < ve.offsets[u + 1]; ++k) {
          const int n = element_vertices(mesh, ve.elems[k], evs);
          for (int j = 0; j < n; ++j) {
            if (mark[evs[j]] != v) {
              mark[evs[j]] = v;
              patch.push_back(evs[j]);
            }
          }
        }
      }
      frontier = end;
      const bool grew = patch.size() > end;
      if (grew && patch.size() >= need && (!cubic || ring >= 2)) {
        done = cubic ? fit_patch<10>(mesh, values, v, patch, false, hess[v])
                     : fit_patch<6>(mesh, values, v, patch, false, hess[v]);
      }
      if (!grew) break;
    }
    if (!done &&
        !(cubic && patch.size() >= 10 && fit_patch<10>(mesh, values, v, patch, false, hess[v])))
      fit_patch<6>(mesh, values, v, patch, true, hess[v]);
  }
  return hess;
}

double metric_complexity(const Mesh& mesh, std::span<const Metric2> metrics) {
  if (metrics.size() != mesh.xy.size() || !check_mesh(mesh, "").ok()) return 0.0;
  const std::vector<double> w = vertex_weights(mesh);
  double c = 0.0;
  for (std::size_t v = 0; v < w.size(); ++v) c += w[v] * metrics[v].sqrt_det();
  return c;
}

Expected<std::vector<Metric2>> lp_metric_from_hessians(const Mesh& mesh,
                                                       std::span<const Sym2> hessians,
                                                       const LpMetricOptions& opt) {
  AMESH_RETURN_IF_ERROR(check_options(opt));
  const Index nv = mesh.num_vertices();
  if (hessians.size() != mesh.xy.size()) {
    return invalid_argument("lp_metric: " + std::to_string(hessians.size()) + " Hessians for " +
                            std::to_string(nv) + " vertices");
  }
  AMESH_RETURN_IF_ERROR(check_mesh(mesh, "lp_metric"));
  std::vector<SymSpectral> spec(hessians.size());
  double gmax = 0.0;
  for (Index v = 0; v < nv; ++v) {
    const Sym2& h = hessians[v];
    if (!std::isfinite(h.a) || !std::isfinite(h.b) || !std::isfinite(h.c)) {
      return invalid_argument("lp_metric: Hessian at " + vertex_str(v) + " is not finite");
    }
    spec[v] = sym_spectral(h);
    gmax = std::max({gmax, std::abs(spec[v].l1), std::abs(spec[v].l2)});
  }
  // Normalised |lambda| (the Lp metric is invariant under H -> s H), floored.
  std::vector<std::array<double, 2>> lam(hessians.size());
  for (Index v = 0; v < nv; ++v) {
    if (!(gmax > 0.0) || !std::isfinite(gmax)) {
      lam[v] = {1.0, 1.0};
    } else {
      lam[v] = {std::max(std::abs(spec[v].l1) / gmax, kLambdaFloor),
                std::max(std::abs(spec[v].l2) / gmax, kLambdaFloor)};
    }
  }
  const bool linf = opt.p == 0.0 || std::isinf(opt.p);
  const double e_int = linf ? 0.5 : opt.p / (2.0 * opt.p + 2.0);
  const double e_loc = linf ? 0.0 : -1.0 / (2.0 * opt.p + 2.0);
  const std::vector<double> w = vertex_weights(mesh);
  double integral = 0.0;
  for (Index v = 0; v < nv; ++v) integral += w[v] * std::pow(lam[v][0] * lam[v][1], e_int);
  if (!(integral > 0.0) || !std::isfinite(integral)) {
    return invalid_argument("lp_metric: the mesh has zero area (no element with area)");
  }
  const double dn = opt.complexity / integral;
  std::vector<Metric2> out(hessians.size());
  for (Index v = 0; v < nv; ++v) {
    const double f = dn * (linf ? 1.0 : std::pow(lam[v][0] * lam[v][1], e_loc));
    const Metric2 m = Metric2::from_sym(spectral_apply(spec[v], f * lam[v][0], f * lam[v][1]));
    out[v] = m.clipped(opt.hmin, opt.hmax, opt.max_anisotropy);
  }
  return out;
}

Expected<std::vector<Metric2>> lp_metric(const Mesh& mesh, std::span<const double> values,
                                         const LpMetricOptions& opt) {
  AMESH_RETURN_IF_ERROR(check_options(opt));
  AMESH_ASSIGN_OR_RETURN(std::vector<Sym2> hess, recover_hessian(mesh, values));
  return lp_metric_from_hessians(mesh, hess, opt);
}

Expected<std::vector<Metric2>> intersect_metrics(std::span<const std::vector<Metric2>> fields) {
  if (fields.empty()) return invalid_argument("intersect_metrics: no metric field given");
  const std::size_t n = fields[0].size();
  for (std::size_t i = 1; i < fields.size(); ++i) {
    if (fields[i].size() != n) {
      return invalid_argument("intersect_metrics: field " + std::to_string(i) + " has " +
                              std::to_string(fields[i].size()) + " metrics, field 0 has " +
                              std::to_string(n));
    }
  }
  std::vector<Metric2> out = fields[0];
  for (std::size_t i = 1; i < fields.size(); ++i) {
    for (std::size_t v = 0; v < n; ++v) out[v] = intersect(out[v], fields[i][v]);
  }
  return out;
}

}  // namespace amesh
