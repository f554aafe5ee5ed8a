// QualityReport computation: the figures of ../shared/eval/evaluate.py, in the same floating
// point order where it matters (angles at histogram bin edges, thresholds), so that the two
// agree to rounding. Unique edges come from a counting sort by lower vertex index (no map of
// pairs); metric evaluations, the expensive part, run on a few threads, each with its own hint.
#include "amesh/quality/quality_report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <sstream>
#include <thread>
#include <utility>

#include "amesh/quality/quality_internal.h"

namespace amesh {
namespace quality_internal {

// numpy.degrees multiplies by (180 / pi), rounded once.
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

double corner_angle_deg(Vec2 a, Vec2 b, Vec2 c) {
  const double ux = b.x - a.x, uy = b.y - a.y;
  const double vx = c.x - a.x, vy = c.y - a.y;
  const double cr = std::abs(ux * vy - uy * vx);
  const double dt = ux * vx + uy * vy;
  return std::atan2(cr, dt) * kRadToDeg;
}

double signed_area2(Vec2 p0, Vec2 p1, Vec2 p2) {
  return 0.5 * ((p1.x - p0.x) * (p2.y - p0.y) - (p1.y - p0.y) * (p2.x - p0.x));
}

double metric_length2(double a, double b, double c, double ux, double uy) {
  return a * (ux * ux) + 2.0 * b * ux * uy + c * (uy * uy);
}

double triangle_quality(const Metric2& m, Vec2 p0, Vec2 p1, Vec2 p2) {
  const double a = m.m11(), b = m.m12(), c = m.m22();
  const double det = std::max(a * c - b * b, 0.0);
  const double area_m = std::sqrt(det) * std::abs(signed_area2(p0, p1, p2));
  const double s = metric_length2(a, b, c, p1.x - p0.x, p1.y - p0.y) +
                   metric_length2(a, b, c, p2.x - p1.x, p2.y - p1.y) +
                   metric_length2(a, b, c, p0.x - p2.x, p0.y - p2.y);
  if (!(s > 0.0)) return 0.0;
  return 4.0 * std::sqrt(3.0) * area_m / s;
}

GaussNodes gauss_nodes(int n) {
  GaussNodes g;
  n = std::clamp(n, 1, 16);
  g.n = n;
  if (n == 8) {
    // numpy.polynomial.legendre.leggauss(8) mapped to [0, 1] as evaluate.py does (0.5 (x + 1),
    // 0.5 w), to the last bit: lengths at a threshold (1/sqrt2 on a lattice) then compare alike.
    g.t = {0.019855071751231912, 0.10166676129318664, 0.2372337950418355, 0.4082826787521751,
           0.5917173212478248,   0.7627662049581645,  0.8983332387068134, 0.9801449282487681};
    g.w = {0.050614268145188344, 0.11119051722668717, 0.15685332293894352, 0.18134189168918088,
           0.18134189168918088,  0.15685332293894352, 0.11119051722668717, 0.050614268145188344};
    return g;
  }
  // Newton on the Legendre polynomial P_n from the Chebyshev-like initial guesses.
  for (int i = 0; i < n; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    // The guesses decrease with i; store ascending as numpy's leggauss, mapped to [0, 1]:
    // weights 2 / ((1 - x^2) P_n'(x)^2), halved.
    const auto j = static_cast<std::size_t>(n - 1 - i);
    g.t[j] = 0.5 * (x + 1.0);
    g.w[j] = 0.5 * (2.0 / ((1.0 - x * x) * dp * dp));
  }
  // Symmetrise (leggauss returns exactly symmetric nodes up to rounding).
  const auto un = static_cast<std::size_t>(n);
  for (std::size_t i = 0; i < un / 2; ++i) {
    const double t = 0.5 * (g.t[i] + (1.0 - g.t[un - 1 - i]));
    g.t[i] = t;
    g.t[un - 1 - i] = 1.0 - t;
    const double w = 0.5 * (g.w[i] + g.w[un - 1 - i]);
    g.w[i] = g.w[un - 1 - i] = w;
  }
  return g;
}

int worker_count(std::size_t n, int requested, std::size_t min_chunk) {
  int hw = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
  hw = std::clamp(hw, 1, 64);
  const std::size_t by_size = std::max<std::size_t>(1, n / std::max<std::size_t>(1, min_chunk));
  return static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(hw), by_size));
}

EdgeTable unique_edges(const Mesh& mesh) {
  EdgeTable out;
  const std::size_t nv = mesh.xy.size();
  const std::size_t nh = 3 * mesh.tri.size() + 4 * mesh.quad.size();
  // Bucket the half-edges by their smaller vertex (counting sort), then sort each small bucket
  // by (larger vertex, orientation): lexicographic order of the sorted pairs, as numpy.unique.
  std::vector<std::uint32_t> offsets(nv + 1, 0);
  auto each_half_edge = [&](auto&& f) {
    for (const auto& t : mesh.tri)
      for (int j = 0; j < 3; ++j) f(t[j], t[(j + 1) % 3]);
    for (const auto& q : mesh.quad)
      for (int j = 0; j < 4; ++j) f(q[j], q[(j + 1) % 4]);
  };
  each_half_edge(
      [&](Index a, Index b) { ++offsets[static_cast<std::size_t>(std::min(a, b)) + 1]; });
  for (std::size_t v = 0; v < nv; ++v) offsets[v + 1] += offsets[v];
  // key = 2 * hi + (a > b): the half-edge runs hi -> lo when the bit is set.
  std::vector<std::uint32_t> key(nh);
  {
    std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
    each_half_edge([&](Index a, Index b) {
      const auto lo = static_cast<std::uint32_t>(std::min(a, b));
      const auto hi = static_cast<std::uint32_t>(std::max(a, b));
      key[fill[lo]++] = 2u * hi + (a > b ? 1u : 0u);
    });
  }
  // Interior edges take two half-edges, boundary ones one: ~nh / 2 plus a boundary margin.
  const std::size_t guess = nh / 2 + nh / 32 + 64;
  out.edges.reserve(guess);
  out.count.reserve(guess);
  out.reversed.reserve(guess);
  for (std::size_t v = 0; v < nv; ++v) {
    auto* first = key.data() + offsets[v];
    auto* last = key.data() + offsets[v + 1];
    if (last - first > 1) {
      if (last - first <= 16) {
        for (auto* i = first + 1; i < last; ++i)  // insertion sort: buckets hold ~6 entries
          for (auto* k = i; k > first && *(k - 1) > *k; --k) std::swap(*(k - 1), *k);
      } else {
        std::sort(first, last);
      }
    }
    for (auto* i = first; i < last;) {
      const std::uint32_t hi = *i >> 1;
      auto* k = i;
      while (k < last && (*k >> 1) == hi) ++k;
      out.edges.push_back({static_cast<Index>(v), static_cast<Index>(hi)});
      out.count.push_back(static_cast<std::int32_t>(k - i));
      // A boundary edge (one element) remembers its orientation in that element.
      out.reversed.push_back(static_cast<std::uint8_t>(*i & 1u));
      i = k;
    }
  }
  return out;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t n = v.size(), mid = n / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double hi = v[mid];
  if (n % 2 == 1) return hi;
  const double lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return (lo + hi) / 2.0;  // numpy: the mean of the two middle values
}

}  // namespace quality_internal

namespace {

using namespace quality_internal;

bool index_ok(Index i, std::size_t nv) { return i >= 0 && static_cast<std::size_t>(i) < nv; }

// First element with an index out of range, as a message; counts them all.
std::int64_t check_indices(const Mesh& mesh, std::string& first) {
  const std::size_t nv = mesh.xy.size();
  std::int64_t bad = 0;
  for (std::size_t t = 0; t < mesh.tri.size(); ++t) {
    for (Index v : mesh.tri[t]) {
      if (!index_ok(v, nv)) {
        if (bad == 0)
          first = "triangle " + std::to_string(t) + ": vertex index " + std::to_string(v) +
                  " out of range [0, " + std::to_string(nv) + ")";
        ++bad;
        break;
      }
    }
  }
  for (std::size_t q = 0; q < mesh.quad.size(); ++q) {
    for (Index v : mesh.quad[q]) {
      if (!index_ok(v, nv)) {
        if (bad == 0)
          first = "quad " + std::to_string(q) + ": vertex index " + std::to_string(v) +
                  " out of range [0, " + std::to_string(nv) + ")";
        ++bad;
        break;
      }
    }
  }
  return bad;
}

// Runs f(begin, end, hint) over [0, n) on worker threads, each with its own LocateHint.
template <typename F>
void parallel_chunks(std::size_t n, int threads, F&& f) {
  const int w = worker_count(n, threads, 20000);
  if (w <= 1) {
    LocateHint hint;
    f(std::size_t{0}, n, hint);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(w));
  const std::size_t chunk = (n + static_cast<std::size_t>(w) - 1) / static_cast<std::size_t>(w);
  for (int i = 0; i < w; ++i) {
    const std::size_t b = std::min(n, static_cast<std::size_t>(i) * chunk);
    const std::size_t e = std::min(n, b + chunk);
    pool.emplace_back([&f, b, e] {
      LocateHint hint;
      f(b, e, hint);
    });
  }
  for (auto& t : pool) t.join();
}

void validity(const Mesh& mesh, const EdgeTable& et, QualityReport& r) {
  auto& v = r.validity;
  const auto& xy = mesh.xy;
  const std::size_t nt = mesh.tri.size(), nq = mesh.quad.size();
  std::int64_t first_neg = -1, first_zero = -1;
  double min_abs = std::numeric_limits<double>::infinity(), sum_abs = 0.0;
  // Same order as evaluate.py: triangles, then quads' (v0 v1 v2) halves, then (v0 v2 v3).
  auto visit = [&](double a, std::int64_t idx) {
    if (a > 0) {
      ++v.n_pos;
    } else if (a < 0) {
      ++v.n_neg;
      if (first_neg < 0) first_neg = idx;
    } else if (a == 0) {
      ++v.n_zero_area;
      if (first_zero < 0) first_zero = idx;
    }
    sum_abs += std::abs(a);
    min_abs = std::min(min_abs, std::abs(a));
  };
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& k = mesh.tri[t];
    visit(signed_area2(xy[k[0]], xy[k[1]], xy[k[2]]), static_cast<std::int64_t>(t));
  }
  for (std::size_t q = 0; q < nq; ++q) {
    const auto& k = mesh.quad[q];
    visit(signed_area2(xy[k[0]], xy[k[1]], xy[k[2]]), static_cast<std::int64_t>(nt + q));
  }
  for (std::size_t q = 0; q < nq; ++q) {
    const auto& k = mesh.quad[q];
    visit(signed_area2(xy[k[0]], xy[k[2]], xy[k[3]]), static_cast<std::int64_t>(nt + q));
  }
  v.area_sum = sum_abs;
  v.min_abs_area = (nt + nq) > 0 ? min_abs : 0.0;
  v.orientation_consistent = v.n_zero_area == 0 && (v.n_pos == 0 || v.n_neg == 0);

  // Duplicates as evaluate.py: vertices equal after rounding to a 1e-12 grid.
  std::vector<std::pair<std::int64_t, std::int64_t>> rounded(xy.size());
  auto to_grid = [](double c) -> std::int64_t {
    const double g = std::nearbyint(c / 1e-12);
    if (!(std::abs(g) < 9.2e18)) return std::numeric_limits<std::int64_t>::min();
    return static_cast<std::int64_t>(g);
  };
  for (std::size_t i = 0; i < xy.size(); ++i) rounded[i] = {to_grid(xy[i].x), to_grid(xy[i].y)};
  std::sort(rounded.begin(), rounded.end());
  v.duplicate_vertices =
      static_cast<std::int64_t>(rounded.end() - std::unique(rounded.begin(), rounded.end()));

  std::vector<std::uint8_t> used(xy.size(), 0);
  for (const auto& k : mesh.tri)
    for (Index i : k) used[i] = 1;
  for (const auto& k : mesh.quad)
    for (Index i : k) used[i] = 1;
  v.unused_vertices = static_cast<std::int64_t>(std::count(used.begin(), used.end(), 0));

  // Boundary loops: the edges of one element, oriented as in it; their shoelace sum is the
  // enclosed area (outer loops count positive, holes negative when elements are positive).
  double enclosed = 0.0;
  std::int64_t nbnd = 0, nonmanifold = 0;
  for (std::size_t e = 0; e < et.edges.size(); ++e) {
    if (et.count[e] > 2) ++nonmanifold;
    if (et.count[e] != 1) continue;
    ++nbnd;
    Vec2 p = xy[et.edges[e][0]], q = xy[et.edges[e][1]];
    if (et.reversed[e]) std::swap(p, q);
    enclosed += p.x * q.y - p.y * q.x;
  }
  v.nonmanifold_edges = nonmanifold;
  r.boundary_edges = nbnd;
  v.domain_area = std::abs(0.5 * enclosed);
  v.area_ok = std::abs(v.area_sum - v.domain_area) < 1e-9 * std::max(v.domain_area, 1e-300);
  v.ok = v.orientation_consistent && v.area_ok && v.duplicate_vertices == 0 &&
         v.nonmanifold_edges == 0;

  auto element_name = [&](std::int64_t i) {
    return i < static_cast<std::int64_t>(nt)
               ? "triangle " + std::to_string(i)
               : "quad " + std::to_string(i - static_cast<std::int64_t>(nt));
  };
  std::ostringstream why;
  why.precision(17);
  if (v.n_zero_area > 0) {
    why << v.n_zero_area << " element(s) of zero area, the first " << element_name(first_zero);
  } else if (!v.orientation_consistent) {
    const bool neg_minor = v.n_neg <= v.n_pos;
    why << (neg_minor ? v.n_neg : v.n_pos) << " element(s) oriented against the other "
        << (neg_minor ? v.n_pos : v.n_neg);
    if (neg_minor) why << ", the first " << element_name(first_neg);
  } else if (!v.area_ok) {
    why << "element areas sum to " << v.area_sum << " but the boundary loops enclose "
        << v.domain_area << " (overlapping elements?)";
  } else if (v.duplicate_vertices > 0) {
    why << v.duplicate_vertices << " duplicate vertex(es) (equal to 1e-12)";
  } else if (v.nonmanifold_edges > 0) {
    why << v.nonmanifold_edges << " edge(s) shared by more than two elements";
  }
  v.first_problem = why.str();
}

void angle_stats(const Mesh& mesh, QualityReport& r) {
  auto& a = r.angles;
  const auto& xy = mesh.xy;
  std::int64_t gt120 = 0, gt150 = 0, gt160 = 0, in70_100 = 0;
  double mn = std::numeric_limits<double>::infinity(), mx = -mn;
  auto add = [&](double x) {
    // numpy.histogram on the edges 0, 10, ..., 180: [e_i, e_i+1), the last bin closed.
    if (x >= 0.0 && x <= 180.0) {
      int i = std::min(17, static_cast<int>(x / 10.0));
      while (i > 0 && x < 10.0 * i) --i;
      while (i < 17 && x >= 10.0 * (i + 1)) ++i;
      ++a.hist10[static_cast<std::size_t>(i)];
    }
    gt120 += x > 120;
    gt150 += x > 150;
    gt160 += x > 160;
    in70_100 += (x >= 70 && x <= 100);
    mn = std::min(mn, x);
    mx = std::max(mx, x);
  };
  for (const auto& t : mesh.tri) {
    const Vec2 p0 = xy[t[0]], p1 = xy[t[1]], p2 = xy[t[2]];
    add(corner_angle_deg(p0, p1, p2));
    add(corner_angle_deg(p1, p2, p0));
    add(corner_angle_deg(p2, p0, p1));
  }
  const double na = 3.0 * static_cast<double>(mesh.tri.size());
  if (na == 0) return;
  a.pct_gt120 = 100.0 * static_cast<double>(gt120) / na;
  a.pct_gt150 = 100.0 * static_cast<double>(gt150) / na;
  a.pct_gt160 = 100.0 * static_cast<double>(gt160) / na;
  a.pct_70_100 = 100.0 * static_cast<double>(in70_100) / na;
  a.min = mn;
  a.max = mx;
}

void edge_stats(const Mesh& mesh, const MetricField& field, const EdgeTable& et,
                const QualityOptions& opt, QualityReport& r) {
  const std::size_t ne = et.edges.size();
  const auto& xy = mesh.xy;
  const GaussNodes g = gauss_nodes(opt.gauss_points);
  std::vector<double> len(ne);
  std::vector<double> dev(ne, -1.0);  // alignment deviation, -1 when not anisotropic
  const double thr = opt.aniso_threshold;
  parallel_chunks(ne, opt.threads, [&](std::size_t b, std::size_t e, LocateHint& hint) {
    for (std::size_t i = b; i < e; ++i) {
      const Vec2 p = xy[et.edges[i][0]], q = xy[et.edges[i][1]];
      const double dx = q.x - p.x, dy = q.y - p.y;
      double acc = 0.0;
      for (int k = 0; k < g.n; ++k) {
        const double t = g.t[static_cast<std::size_t>(k)];
        const Metric2 m = field.at({p.x + t * dx, p.y + t * dy}, hint);
        acc += g.w[static_cast<std::size_t>(k)] *
               std::sqrt(std::max(metric_length2(m.m11(), m.m12(), m.m22(), dx, dy), 0.0));
      }
      len[i] = acc;
      // Alignment at the midpoint: eigenvalues and eigenvector angle as cases.eig_sym.
      const Metric2 m = field.at({0.5 * (p.x + q.x), 0.5 * (p.y + q.y)}, hint);
      const double ma = m.m11(), mb = m.m12(), md = m.m22();
      const double mean = 0.5 * (ma + md);
      const double h = 0.5 * (ma - md);
      const double rad = std::sqrt(h * h + mb * mb);
      const double phi = 0.5 * std::atan2(2.0 * mb, ma - md);
      const double l1 = mean + rad, l2 = mean - rad;
      const double ratio = std::sqrt(std::max(l1, 1e-300) / std::max(l2, 1e-300));
      if (ratio >= thr) {
        const double ang = std::atan2(dy, dx);
        const double dth = std::fmod(std::abs(ang - phi) * kRadToDeg, 90.0);
        dev[i] = std::min(dth, 90.0 - dth);
      }
    }
  });

  auto& s = r.edge_length;
  s.n = static_cast<std::int64_t>(ne);
  if (ne > 0) {
    const double n = static_cast<double>(ne);
    double sum = 0.0, mn = std::numeric_limits<double>::infinity(), mx = -mn;
    std::int64_t unit = 0, lt = 0, gt = 0;
    const double sq2 = std::sqrt(2.0), isq2 = 1.0 / sq2;
    constexpr std::size_t kMaxListed = 10000;
    for (std::size_t i = 0; i < ne; ++i) {
      const double l = len[i];
      sum += l;
      mn = std::min(mn, l);
      mx = std::max(mx, l);
      unit += (l >= isq2 && l <= sq2);
      lt += l < 0.5;
      gt += l > 2.0;
      if (l > 2.0 && s.longer_than_2.size() < kMaxListed) {
        const Index a = et.edges[i][0], b = et.edges[i][1];
        s.longer_than_2.push_back({std::min(a, b), std::max(a, b)});
      }
    }
    s.mean = sum / n;
    double var = 0.0;
    for (double l : len) var += (l - s.mean) * (l - s.mean);
    s.std = std::sqrt(var / n);
    s.min = mn;
    s.max = mx;
    s.pct_unit = 100.0 * static_cast<double>(unit) / n;
    s.pct_lt_half = 100.0 * static_cast<double>(lt) / n;
    s.pct_gt_2 = 100.0 * static_cast<double>(gt) / n;
    s.median = median_of(std::move(len));
  }

  auto& al = r.alignment;
  std::vector<double> sel;
  sel.reserve(ne / 2);
  for (double d : dev)
    if (d >= 0.0) sel.push_back(d);
  al.n_aniso_edges = static_cast<std::int64_t>(sel.size());
  al.pct_aniso_edges = ne ? 100.0 * static_cast<double>(sel.size()) / static_cast<double>(ne) : 0;
  if (!sel.empty()) {
    double sum = 0.0;
    std::int64_t within = 0;
    for (double d : sel) {
      sum += d;
      within += d <= 10.0;
    }
    const double n = static_cast<double>(sel.size());
    al.mean_dev_deg = sum / n;
    al.pct_within_10deg = 100.0 * static_cast<double>(within) / n;
    al.median_dev_deg = median_of(std::move(sel));
  }
}

std::vector<double> triangle_qualities(const Mesh& mesh, const MetricField& field, int threads) {
  const auto& xy = mesh.xy;
  std::vector<double> q(mesh.tri.size());
  parallel_chunks(q.size(), threads, [&](std::size_t b, std::size_t e, LocateHint& hint) {
    for (std::size_t i = b; i < e; ++i) {
      const auto& t = mesh.tri[i];
      const Vec2 p0 = xy[t[0]], p1 = xy[t[1]], p2 = xy[t[2]];
      const Vec2 c{(p0.x + p1.x + p2.x) / 3.0, (p0.y + p1.y + p2.y) / 3.0};
      q[i] = triangle_quality(field.at(c, hint), p0, p1, p2);
    }
  });
  return q;
}

void quality_stats(const Mesh& mesh, const MetricField& field, const QualityOptions& opt,
                   QualityReport& r) {
  std::vector<double> q = triangle_qualities(mesh, field, opt.threads);
  if (q.empty()) return;
  auto& s = r.quality;
  double sum = 0.0, mn = std::numeric_limits<double>::infinity();
  std::int64_t lt5 = 0, lt8 = 0;
  for (double x : q) {
    sum += x;
    mn = std::min(mn, x);
    lt5 += x < 0.5;
    lt8 += x < 0.8;
  }
  const double n = static_cast<double>(q.size());
  s.mean = sum / n;
  s.min = mn;
  s.pct_lt_half = 100.0 * static_cast<double>(lt5) / n;
  s.pct_lt_08 = 100.0 * static_cast<double>(lt8) / n;
  s.median = median_of(std::move(q));
}

}  // namespace

QualityReport compute_quality(const Mesh& mesh, const MetricField& field,
                              const QualityOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  QualityReport r;
  r.vertices = static_cast<std::int64_t>(mesh.xy.size());
  r.triangles = static_cast<std::int64_t>(mesh.tri.size());
  r.quads = static_cast<std::int64_t>(mesh.quad.size());
  r.metric = field.describe();
  std::string first;
  r.validity.bad_indices = check_indices(mesh, first);
  if (r.validity.bad_indices > 0 ||
      mesh.xy.size() > static_cast<std::size_t>(std::numeric_limits<Index>::max())) {
    r.validity.ok = false;
    r.validity.first_problem = first.empty() ? "too many vertices" : first;
    return r;
  }
  const EdgeTable et = unique_edges(mesh);
  r.edges = static_cast<std::int64_t>(et.edges.size());
  validity(mesh, et, r);
  angle_stats(mesh, r);
  edge_stats(mesh, field, et, options, r);
  quality_stats(mesh, field, options, r);
  r.compute_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::vector<double> element_max_angle(const Mesh& mesh) {
  const auto& xy = mesh.xy;
  const std::size_t nv = xy.size();
  std::vector<double> out;
  out.reserve(mesh.tri.size() + mesh.quad.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& t : mesh.tri) {
    if (!index_ok(t[0], nv) || !index_ok(t[1], nv) || !index_ok(t[2], nv)) {
      out.push_back(nan);
      continue;
    }
    const Vec2 p0 = xy[t[0]], p1 = xy[t[1]], p2 = xy[t[2]];
    out.push_back(std::max({corner_angle_deg(p0, p1, p2), corner_angle_deg(p1, p2, p0),
                            corner_angle_deg(p2, p0, p1)}));
  }
  for (const auto& q : mesh.quad) {
    bool ok = true;
    for (Index v : q) ok = ok && index_ok(v, nv);
    if (!ok) {
      out.push_back(nan);
      continue;
    }
    double mx = 0.0;
    for (int j = 0; j < 4; ++j)
      mx = std::max(mx, corner_angle_deg(xy[q[j]], xy[q[(j + 1) % 4]], xy[q[(j + 3) % 4]]));
    out.push_back(mx);
  }
  return out;
}

std::vector<double> element_metric_quality(const Mesh& mesh, const MetricField& field) {
  const auto& xy = mesh.xy;
  const std::size_t nv = xy.size();
  std::vector<double> out;
  out.reserve(mesh.tri.size() + mesh.quad.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  LocateHint hint;
  auto tri_q = [&](Vec2 p0, Vec2 p1, Vec2 p2) {
    const Vec2 c{(p0.x + p1.x + p2.x) / 3.0, (p0.y + p1.y + p2.y) / 3.0};
    return triangle_quality(field.at(c, hint), p0, p1, p2);
  };
  for (const auto& t : mesh.tri) {
    if (!index_ok(t[0], nv) || !index_ok(t[1], nv) || !index_ok(t[2], nv)) {
      out.push_back(nan);
      continue;
    }
    out.push_back(tri_q(xy[t[0]], xy[t[1]], xy[t[2]]));
  }
  for (const auto& q : mesh.quad) {
    bool ok = true;
    for (Index v : q) ok = ok && index_ok(v, nv);
    if (!ok) {
      out.push_back(nan);
      continue;
    }
    out.push_back(
        std::min(tri_q(xy[q[0]], xy[q[1]], xy[q[2]]), tri_q(xy[q[0]], xy[q[2]], xy[q[3]])));
  }
  return out;
}

}  // namespace amesh
