// File: amesh/transfer/transfer.cc
//
// FieldTransfer: P1 interpolation by point location, and the conservative L2 projection on the
// supermesh (transfer.h). Both walk the target's triangles breadth-first, so that each point
// location starts from the source triangle found for a neighbouring target triangle (a walk of
// a few steps); amesh::Locator answers when a walk leaves the source (holes, concave or
// mismatched boundaries).
#include "amesh/transfer/transfer.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "amesh/mesh/locator.h"
#include "amesh/transfer/transfer_internal.h"

namespace amesh {

using transfer_internal::add_product_integrals;
using transfer_internal::barycentric;
using transfer_internal::clip_triangles;
using transfer_internal::kMaxClip;

struct FieldTransfer::Impl {
  TransferMode mode = TransferMode::kP1;
  Index nsrc = 0, ntgt = 0;
  TransferStats stats;
  // kP1: per target vertex, source vertices and weights (zero weights are skipped).
  std::vector<std::array<Index, 3>> src;
  std::vector<std::array<double, 3>> w;
  // kConservative: both triangulations (with adjacency), a locator on the source, the
  // breadth-first order of the target triangles (and the parent of each), the lumped-mass
  // diagonal of the consistent mass matrix (its Jacobi preconditioner).
  Mesh source, target;
  Locator locator;
  std::vector<Index> order, parent;
  std::vector<double> diag;
  double target_area = 0.0;
};

namespace {

constexpr int kPoll = 4096;

bool stop(const TransferCancelFn& cancel, std::int64_t i) {
  return (i % kPoll) == 0 && cancel && cancel();
}

Status cancelled_status() { return cancelled("cancelled during field transfer"); }

std::array<Vec2, 3> corners_of(const Mesh& m, Index t) {
  const auto& v = m.tri[static_cast<std::size_t>(t)];
  return {m.xy[static_cast<std::size_t>(v[0])], m.xy[static_cast<std::size_t>(v[1])],
          m.xy[static_cast<std::size_t>(v[2])]};
}

double tri_area(const std::array<Vec2, 3>& p) { return 0.5 * cross(p[1] - p[0], p[2] - p[0]); }

// Breadth-first order of the triangles over the adjacency, component after component;
// parent[t] = the triangle it was reached from (kNone for the root of a component).
void bfs_order(const Mesh& m, std::vector<Index>& order, std::vector<Index>& parent) {
  const Index nt = m.num_triangles();
  order.clear();
  order.reserve(static_cast<std::size_t>(nt));
  parent.assign(static_cast<std::size_t>(nt), kNone);
  std::vector<char> seen(static_cast<std::size_t>(nt), 0);
  for (Index root = 0; root < nt; ++root) {
    if (seen[static_cast<std::size_t>(root)]) continue;
    seen[static_cast<std::size_t>(root)] = 1;
    std::size_t head = order.size();
    order.push_back(root);
    while (head < order.size()) {
      const Index t = order[head++];
      for (Index n : m.tri_nbr[static_cast<std::size_t>(t)]) {
        if (n == kNone || seen[static_cast<std::size_t>(n)]) continue;
        seen[static_cast<std::size_t>(n)] = 1;
        parent[static_cast<std::size_t>(n)] = t;
        order.push_back(n);
      }
    }
  }
}

// Source vertices and weights of the P1 interpolant at p; *outside when p is not in the source
// by more than `tol` (a point off by rounding is not counted, but gets the same treatment)
// (then the value at the nearest boundary point). `hint` is updated to the triangle used.
Status weights_at(const Mesh& s, const Locator& loc, Vec2 p, Index& hint, std::array<Index, 3>& v,
                  std::array<double, 3>& w, double tol, bool* outside, bool* coincident) {
  Location l = loc.locate(s, p, hint);
  Index t = l.triangle;
  *outside = false;
  if (!l.inside()) {
    t = l.nearest_triangle;
    if (t == kNone) return internal_error("field transfer: a target vertex could not be located");
    *outside = norm(p - l.nearest_point) > tol;
    std::array<double, 3> b = barycentric(corners_of(s, t), l.nearest_point);
    double sum = 0.0;
    for (double& x : b) {
      x = std::max(0.0, x);
      sum += x;
    }
    if (!(sum > 0.0)) b = {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0}, sum = 1.0;
    for (double& x : b) x /= sum;
    l.bary = b;
  }
  hint = t;
  v = s.tri[static_cast<std::size_t>(t)];
  w = l.bary;
  *coincident = false;
  // On a source vertex: copy its value (bitwise), whatever rounding the barycentrics had.
  for (int j = 0; j < 3; ++j) {
    if (s.xy[static_cast<std::size_t>(v[j])] == p) {
      v = {v[j], v[j], v[j]};
      w = {1.0, 0.0, 0.0};
      *coincident = true;
      break;
    }
  }
  return {};
}

Status check_values(std::span<const double> values, Index nsrc, const std::string& name) {
  if (values.size() != static_cast<std::size_t>(nsrc))
    return invalid_argument(name + ": " + std::to_string(values.size()) + " values for the " +
                            std::to_string(nsrc) + " vertices of the source mesh");
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      return invalid_argument(name + "[" + std::to_string(i) + "] is " +
                              (std::isnan(values[i]) ? "NaN" : "infinite"));
  return {};
}

// y = M x with the consistent P1 mass matrix of the target (matrix-free, element by element).
void mass_times(const Mesh& m, const std::vector<double>& x, std::vector<double>& y) {
  std::fill(y.begin(), y.end(), 0.0);
  for (std::size_t t = 0; t < m.tri.size(); ++t) {
    const auto& v = m.tri[t];
    const double a = tri_area(corners_of(m, static_cast<Index>(t))) / 12.0;
    const double s = x[v[0]] + x[v[1]] + x[v[2]];
    for (int j = 0; j < 3; ++j) y[v[j]] += a * (x[v[j]] + s);
  }
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

// Solves M x = b (Jacobi-preconditioned CG; the preconditioned P1 mass matrix has a condition
// number below 4 on any triangulation, so ~30 iterations reach 1e-15), then adds the constant
// that puts the residual's sum to zero: 1^T M x = 1^T b, the integral, to rounding.
Status solve_mass(const FieldTransfer::Impl& im, const std::vector<double>& b,
                  std::vector<double>& x, int* iterations, double* residual,
                  const TransferCancelFn& cancel) {
  const std::size_t n = b.size();
  const double bnorm = std::sqrt(dot(b, b));
  x.assign(n, 0.0);
  *iterations = 0;
  *residual = 0.0;
  if (bnorm == 0.0) return {};
  for (std::size_t i = 0; i < n; ++i) x[i] = b[i] / (2.0 * im.diag[i]);  // lumped mass guess
  std::vector<double> r(n), z(n), p(n), ap(n);
  mass_times(im.target, x, ap);
  for (std::size_t i = 0; i < n; ++i) r[i] = b[i] - ap[i];
  for (std::size_t i = 0; i < n; ++i) z[i] = r[i] / im.diag[i];
  p = z;
  double rz = dot(r, z);
  const double tol = 1e-15 * bnorm;
  double rnorm = std::sqrt(dot(r, r));
  int it = 0;
  for (; it < 500 && rnorm > tol; ++it) {
    if (cancel && cancel()) return cancelled_status();
    mass_times(im.target, p, ap);
    const double pap = dot(p, ap);
    if (!(pap > 0.0)) break;
    const double alpha = rz / pap;
    for (std::size_t i = 0; i < n; ++i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * ap[i];
    }
    const double rn = std::sqrt(dot(r, r));
    if (rn > 0.5 * rnorm && it > 60) {  // stagnation at the rounding floor
      rnorm = rn;
      ++it;
      break;
    }
    rnorm = rn;
    for (std::size_t i = 0; i < n; ++i) z[i] = r[i] / im.diag[i];
    const double rz_new = dot(r, z);
    const double beta = rz_new / rz;
    rz = rz_new;
    for (std::size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
  }
  // The true residual, and the constant correction c = 1^T r / 1^T M 1 (= target area).
  mass_times(im.target, x, ap);
  double rsum = 0.0, r2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ri = b[i] - ap[i];
    rsum += ri;
    r2 += ri * ri;
  }
  if (im.target_area > 0.0) {
    const double c = rsum / im.target_area;
    for (double& xi : x) xi += c;
  }
  *iterations = it;
  *residual = std::sqrt(r2) / bnorm;
  return {};
}

}  // namespace

const char* transfer_mode_name(TransferMode mode) {
  return mode == TransferMode::kConservative ? "conservative" : "p1";
}

Expected<FieldTransfer> FieldTransfer::build(const Mesh& from, const Mesh& to, TransferMode mode,
                                             const TransferCancelFn& cancel) {
  auto im = std::make_shared<Impl>();
  im->mode = mode;
  im->stats.mode = mode;
  AMESH_ASSIGN_OR_RETURN(im->source, transfer_internal::triangulated(from, "source", true));
  AMESH_ASSIGN_OR_RETURN(
      im->target, transfer_internal::triangulated(
                      to, "target", mode == TransferMode::kConservative && to.num_vertices() > 0));
  im->nsrc = from.num_vertices();
  im->ntgt = to.num_vertices();
  if (cancel && cancel()) return cancelled_status();
  im->locator = Locator::build(im->source);
  if (!im->target.tri.empty()) bfs_order(im->target, im->order, im->parent);
  const Mesh& s = im->source;
  const Mesh& t = im->target;

  if (mode == TransferMode::kP1) {
    const std::size_t nt = static_cast<std::size_t>(im->ntgt);
    im->src.assign(nt, {0, 0, 0});
    im->w.assign(nt, {0.0, 0.0, 0.0});
    std::vector<char> done(nt, 0);
    // Outside by more than rounding: 1e-10 of the source's extent.
    Vec2 lo = s.xy.empty() ? Vec2{} : s.xy[0], hi = lo;
    for (const Vec2& p : s.xy) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
    const double tol = 1e-10 * norm(hi - lo);
    std::vector<Index> tri_hint(t.tri.size(), kNone);
    Index hint = kNone;
    std::int64_t count = 0;
    auto one = [&](Index v, Index& h) -> Status {
      if (stop(cancel, ++count)) return cancelled_status();
      bool outside = false, coincident = false;
      AMESH_RETURN_IF_ERROR(weights_at(s, im->locator, t.xy[static_cast<std::size_t>(v)], h,
                                       im->src[static_cast<std::size_t>(v)],
                                       im->w[static_cast<std::size_t>(v)], tol, &outside,
                                       &coincident));
      done[static_cast<std::size_t>(v)] = 1;
      im->stats.outside_vertices += outside ? 1 : 0;
      im->stats.coincident_vertices += coincident ? 1 : 0;
      return {};
    };
    for (Index k : im->order) {
      const Index par = im->parent[static_cast<std::size_t>(k)];
      Index h = par == kNone ? hint : tri_hint[static_cast<std::size_t>(par)];
      for (Index v : t.tri[static_cast<std::size_t>(k)])
        if (!done[static_cast<std::size_t>(v)]) AMESH_RETURN_IF_ERROR(one(v, h));
      if (h == kNone) {  // every vertex was done already: locate the centroid for the children
        const auto c = corners_of(t, k);
        h = im->locator.locate(s, (c[0] + c[1] + c[2]) / 3.0, hint).nearest_triangle;
      }
      tri_hint[static_cast<std::size_t>(k)] = h;
      hint = h;
    }
    for (Index v = 0; v < im->ntgt; ++v)  // vertices in no target element
      if (!done[static_cast<std::size_t>(v)]) AMESH_RETURN_IF_ERROR(one(v, hint));
    return FieldTransfer(std::move(im));
  }

  // kConservative: every target vertex must carry mass (be in an element).
  std::vector<char> used(static_cast<std::size_t>(im->ntgt), 0);
  im->diag.assign(static_cast<std::size_t>(im->ntgt), 0.0);
  for (std::size_t k = 0; k < t.tri.size(); ++k) {
    const double a = tri_area(corners_of(t, static_cast<Index>(k)));
    im->target_area += a;
    for (Index v : t.tri[k]) {
      used[static_cast<std::size_t>(v)] = 1;
      im->diag[static_cast<std::size_t>(v)] += a / 6.0;
    }
  }
  for (Index v = 0; v < im->ntgt; ++v)
    if (!used[static_cast<std::size_t>(v)])
      return invalid_argument("target: vertex " + std::to_string(v) +
                              " is in no element (a conservative transfer needs every vertex "
                              "to carry mass)");
  im->stats.target_area = im->target_area;
  for (std::size_t k = 0; k < s.tri.size(); ++k)
    im->stats.source_area += tri_area(corners_of(s, static_cast<Index>(k)));
  return FieldTransfer(std::move(im));
}

Expected<std::vector<std::vector<double>>> FieldTransfer::apply_all(
    std::span<const std::span<const double>> fields, const TransferCancelFn& cancel,
    TransferStats* stats) const {
  const Impl& im = *impl_;
  for (std::size_t f = 0; f < fields.size(); ++f)
    AMESH_RETURN_IF_ERROR(check_values(
        fields[f], im.nsrc, fields.size() == 1 ? "values" : "fields[" + std::to_string(f) + "]"));
  TransferStats st = im.stats;
  std::vector<std::vector<double>> out(fields.size());
  const std::size_t nt = static_cast<std::size_t>(im.ntgt);

  if (im.mode == TransferMode::kP1) {
    for (std::size_t f = 0; f < fields.size(); ++f) {
      const auto& u = fields[f];
      auto& o = out[f];
      o.resize(nt);
      for (std::size_t v = 0; v < nt; ++v) {
        if (stop(cancel, static_cast<std::int64_t>(v) + 1)) return cancelled_status();
        const auto& sv = im.src[v];
        const auto& w = im.w[v];
        double s = w[0] * u[static_cast<std::size_t>(sv[0])];
        if (w[1] != 0.0) s += w[1] * u[static_cast<std::size_t>(sv[1])];
        if (w[2] != 0.0) s += w[2] * u[static_cast<std::size_t>(sv[2])];
        o[v] = s;
      }
    }
    if (stats) *stats = st;
    return out;
  }

  // kConservative: b_f = B u_f over the supermesh, walked once for every field.
  const Mesh& s = im.source;
  const Mesh& t = im.target;
  const std::size_t nf = fields.size();
  std::vector<std::vector<double>> b(nf, std::vector<double>(nt, 0.0));
  std::vector<Index> stamp(s.tri.size(), kNone);
  std::vector<Index> seed(t.tri.size(), kNone);
  std::vector<Index> stack;
  Vec2 poly[kMaxClip];
  Index hint = kNone;
  std::int64_t count = 0;
  for (Index k : im.order) {
    if (stop(cancel, ++count)) return cancelled_status();
    const auto kp = corners_of(t, k);
    const double ka = tri_area(kp);
    const Index par = im.parent[static_cast<std::size_t>(k)];
    const Index h = par == kNone ? hint : seed[static_cast<std::size_t>(par)];
    const Location l = im.locator.locate(s, (kp[0] + kp[1] + kp[2]) / 3.0, h);
    const Index t0 = l.inside() ? l.triangle : l.nearest_triangle;
    if (t0 == kNone) return internal_error("field transfer: a target triangle was not located");
    seed[static_cast<std::size_t>(k)] = t0;
    hint = t0;
    const auto& kv = t.tri[static_cast<std::size_t>(k)];
    stack.assign(1, t0);
    stamp[static_cast<std::size_t>(t0)] = k;
    double covered = 0.0;
    for (int round = 0; round < 2; ++round) {
      while (!stack.empty()) {
        const Index tt = stack.back();
        stack.pop_back();
        const auto tp = corners_of(s, tt);
        const int n = clip_triangles(kp, tp, poly);
        if (n == 0) continue;
        std::array<std::array<double, 3>, 3> m{};
        covered += add_product_integrals(poly, n, kp, tp, m);
        ++st.supermesh_polygons;
        const auto& tv = s.tri[static_cast<std::size_t>(tt)];
        for (std::size_t f = 0; f < nf; ++f) {
          const auto& u = fields[f];
          const double u0 = u[static_cast<std::size_t>(tv[0])];
          const double u1 = u[static_cast<std::size_t>(tv[1])];
          const double u2 = u[static_cast<std::size_t>(tv[2])];
          for (int i = 0; i < 3; ++i)
            b[f][static_cast<std::size_t>(kv[i])] += m[i][0] * u0 + m[i][1] * u1 + m[i][2] * u2;
        }
        for (Index nb : s.tri_nbr[static_cast<std::size_t>(tt)]) {
          if (nb == kNone || stamp[static_cast<std::size_t>(nb)] == k) continue;
          stamp[static_cast<std::size_t>(nb)] = k;
          stack.push_back(nb);
        }
      }
      // Not all of K covered: K reaches over a hole or a boundary of the source (or out of
      // it); the pieces beyond may not be connected to the first one. Seed from the corners.
      if (round == 1 || covered >= ka * (1.0 - 1e-9)) break;
      for (const Vec2 c : kp) {
        const Location lc =
            im.locator.locate(s, c * (1.0 - 1e-6) + (kp[0] + kp[1] + kp[2]) * (1e-6 / 3.0), t0);
        const Index tc = lc.inside() ? lc.triangle : lc.nearest_triangle;
        if (tc == kNone || stamp[static_cast<std::size_t>(tc)] == k) continue;
        stamp[static_cast<std::size_t>(tc)] = k;
        stack.push_back(tc);
      }
    }
    st.overlap_area += covered;
  }
  for (std::size_t f = 0; f < nf; ++f) {
    int it = 0;
    double res = 0.0;
    AMESH_RETURN_IF_ERROR(solve_mass(im, b[f], out[f], &it, &res, cancel));
    st.solver_iterations = std::max(st.solver_iterations, it);
    st.solver_residual = std::max(st.solver_residual, res);
  }
  if (stats) *stats = st;
  return out;
}

Expected<std::vector<double>> FieldTransfer::apply(std::span<const double> values,
                                                   const TransferCancelFn& cancel,
                                                   TransferStats* stats) const {
  const std::span<const double> one[1] = {values};
  AMESH_ASSIGN_OR_RETURN(auto all, apply_all(one, cancel, stats));
  return std::move(all[0]);
}

TransferMode FieldTransfer::mode() const { return impl_->mode; }
Index FieldTransfer::source_vertices() const { return impl_->nsrc; }
Index FieldTransfer::target_vertices() const { return impl_->ntgt; }

Expected<std::vector<double>> transfer_field(const Mesh& from, std::span<const double> values,
                                             const Mesh& to, TransferMode mode,
                                             const TransferCancelFn& cancel) {
  // Check the values first: a wrong length should not cost a point location.
  if (values.size() != static_cast<std::size_t>(from.num_vertices()))
    return check_values(values, from.num_vertices(), "values");
  AMESH_ASSIGN_OR_RETURN(FieldTransfer t, FieldTransfer::build(from, to, mode, cancel));
  return t.apply(values, cancel);
}

Expected<std::vector<double>> transfer_p1(const Mesh& from, std::span<const double> values,
                                          const Mesh& to, const TransferCancelFn& cancel) {
  return transfer_field(from, values, to, TransferMode::kP1, cancel);
}

Expected<std::vector<double>> transfer_conservative(const Mesh& from,
                                                    std::span<const double> values, const Mesh& to,
                                                    const TransferCancelFn& cancel) {
  return transfer_field(from, values, to, TransferMode::kConservative, cancel);
}

double integrate_p1(const Mesh& mesh, std::span<const double> values) {
  if (values.size() != static_cast<std::size_t>(mesh.num_vertices())) return 0.0;
  Mesh copy;  // only the elements are needed; reuse the checked split
  copy.xy = mesh.xy;
  copy.tri = mesh.tri;
  copy.quad = mesh.quad;
  Expected<Mesh> t = transfer_internal::triangulated(copy, "mesh", false);
  if (!t) return 0.0;
  double s = 0.0;
  for (std::size_t k = 0; k < t->tri.size(); ++k) {
    const auto& v = t->tri[k];
    s += tri_area(corners_of(*t, static_cast<Index>(k))) *
         (values[static_cast<std::size_t>(v[0])] + values[static_cast<std::size_t>(v[1])] +
          values[static_cast<std::size_t>(v[2])]) /
         3.0;
  }
  return s;
}

}  // namespace amesh
