// amesh_stress: random domains and metrics of the kinds a solver sends, through adapt() with
// its defaults, one line each and a summary. Not a benchmark of speed: a sweep for the cases the
// paper's four do not cover (the "other domains, holes, boundary layers, shocks").
//
//   amesh_stress                        # seeds 0..199, every kind, analytic metrics
//   amesh_stress --seeds 50 --first 200 # seeds 200..249
//   amesh_stress --kind cshock          # one kind of metric only
//   amesh_stress --background 200       # each metric sampled on a 200x200 background mesh
//   amesh_stress --quads --gradation 1.3
//   amesh_stress --shapes more          # the other domains (airfoils, wedges, stars, ...)
//   amesh_stress --out DIR              # write the meshes of the flagged cases (.mesh)
//   amesh_stress --warnings             # and print the generator's warnings for them
//
// Domains: the unit square; an L-shape with a random reentrant corner; a channel 1 x w
// (w in [0.02, 0.1]); the square with 1-3 round holes (radius 0.02-0.15, 24-95 sides). With
// --shapes more: a NACA 00xx profile (thickness 6-24%, angle of attack -15..15 degrees, 40-200
// points, every point a corner or a smooth curve) as a hole in [-1,2] x [-1,1]; a wedge with a
// corner of 2-20 degrees; a star of 5-16 spikes (inner radius 0.15-0.6 of the outer); a disk of
// 60-400 sides with 0-2 holes; the square with a round hole 1e-4..1e-2 from a wall; a comb of
// 3-10 teeth 0.004-0.03 wide (for these the boundary layer grows from every wall). Metrics
// (hmax in [0.02, 0.1]): a straight shock (normal size 1e-4..5e-3 in a Gaussian core of
// half-width 0.002-0.03), a circular shock (centre in [-0.5, 1.5]^2, radius 0.2-1), a boundary
// layer on the walls and holes (first size 1e-4..2e-3, growth 0.1-0.5 per unit distance), the
// |Hessian| metric of a wavy tanh front (as the paper's chi: c = 2/9, eps 0.002-0.01, slope
// 30-200, amplitude 0-0.3), two crossing straight shocks (the metrics intersected).
//
// A case is flagged (<<<) when its mesh is invalid, its longest edge is above 2 in the metric
// (the report's 8-point measure, as evaluate.py), or a quad is not strictly convex. Exit
// status 1 when a run fails or a mesh is invalid; flagged long edges alone do not fail it
// (a metric can ask for what no mesh gives: the report's warning says where), unless --strict.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iterator>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "amesh/generate/adapt.h"
#include "amesh/io/io.h"
#include "amesh/metric/analytic_field.h"
#include "amesh/metric/background_field.h"
#include "amesh/metric/gradation.h"
#include "amesh/metric/metric_field.h"
#include "gen_test_util.h"

namespace {

using namespace amesh;
constexpr double kPi = std::numbers::pi;

// Size hn along the unit normal n, ht across it.
Metric2 aniso(Vec2 n, double hn, double ht) {
  const Vec2 t{-n.y, n.x};
  const double a = 1 / (hn * hn), b = 1 / (ht * ht);
  return Metric2::from_sym(Sym2{a * n.x * n.x + b * t.x * t.x, a * n.x * n.y + b * t.x * t.y,
                                a * n.y * n.y + b * t.y * t.y});
}

BoundaryLoop circle(Vec2 c, double r, int n) {
  BoundaryLoop h;
  for (int i = 0; i < n; ++i) {
    const double a = -2 * kPi * i / n;
    h.points.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
  return h;
}

const char* const kKinds[] = {"shock", "cshock", "blayer", "tanh", "xshock", "rings"};
// "rings" only when asked for: the seeds of the others stay as they were.
constexpr int kRandomKinds = 5;

struct Case {
  Domain domain;
  std::string domain_name, metric_name;
  std::shared_ptr<const MetricField> field;
};

BoundaryLoop naca(double thick, double aoa, int n) {
  BoundaryLoop l;
  const double ca = std::cos(aoa), sa = std::sin(aoa);
  for (int i = 0; i < n; ++i) {  // upper surface from the trailing edge, then the lower one
    const double th = 2 * kPi * i / n;
    const double x = 0.5 * (1 + std::cos(th));
    const double yt = 5 * thick *
                      (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x -
                       0.1036 * x * x * x * x);
    const double y = i == 0 ? 0.0 : (th < kPi ? yt : -yt);
    l.points.push_back({ca * x + sa * y, -sa * x + ca * y});
  }
  return l;
}

// One of the --shapes more domains; `walls` gets the loops a boundary layer grows from.
void more_domain(std::mt19937& rng, Case& c, std::vector<std::vector<Vec2>>& walls) {
  std::uniform_real_distribution<double> unit(0, 1);
  const auto u = [&](double a, double b) { return a + (b - a) * unit(rng); };
  char buf[160];
  switch (rng() % 6) {
    case 0: {
      const double t = u(0.06, 0.24), aoa = u(-15, 15);
      const int n = 40 + static_cast<int>(rng() % 161);
      const bool flagged = rng() % 2 == 0;
      c.domain = Domain::rectangle({-1, -1}, {2, 1});
      c.domain.loops.push_back(naca(t, aoa * kPi / 180, n));
      if (flagged) c.domain.loops.back().corner.assign(static_cast<std::size_t>(n), true);
      std::snprintf(buf, sizeof buf, "naca%02d %+.0f %d%s", static_cast<int>(100 * t + 0.5), aoa, n,
                    flagged ? "c" : "");
      break;
    }
    case 1: {
      const double a = u(2, 20);
      BoundaryLoop l;
      l.points = {{0, 0}, {1, 0}, {std::cos(a * kPi / 180), std::sin(a * kPi / 180)}};
      c.domain.loops = {l};
      std::snprintf(buf, sizeof buf, "wedge %.1f", a);
      break;
    }
    case 2: {
      const int k = 5 + static_cast<int>(rng() % 12);
      const double ri = u(0.15, 0.6);
      BoundaryLoop l;
      for (int i = 0; i < 2 * k; ++i) {
        const double a = kPi * i / k, r = i % 2 ? 0.5 * ri : 0.5;
        l.points.push_back({0.5 + r * std::cos(a), 0.5 + r * std::sin(a)});
      }
      c.domain.loops = {l};
      std::snprintf(buf, sizeof buf, "star %d %.2f", k, ri);
      break;
    }
    case 3: {
      const int n = 60 + static_cast<int>(rng() % 341), nh = static_cast<int>(rng() % 3);
      BoundaryLoop l = circle({0.5, 0.5}, 0.5, n);
      std::reverse(l.points.begin(), l.points.end());
      c.domain.loops = {l};
      for (int i = 0; i < nh; ++i) {  // on either side of the centre, apart
        const double r = u(0.03, 0.15), x = i == 0 ? u(0.25, 0.38) : u(0.62, 0.75);
        c.domain.loops.push_back(circle({x, u(0.4, 0.6)}, r, 24 + static_cast<int>(rng() % 72)));
      }
      std::snprintf(buf, sizeof buf, "disk %d +%d", n, nh);
      break;
    }
    case 4: {
      const double gap = std::exp(u(std::log(1e-4), std::log(1e-2))), r = u(0.1, 0.3);
      c.domain = Domain::unit_square();
      c.domain.loops.push_back(circle({1 - gap - r, u(r + 0.05, 0.95 - r)}, r, 48));
      std::snprintf(buf, sizeof buf, "gap %.1e", gap);
      break;
    }
    default: {
      const int k = 3 + static_cast<int>(rng() % 8);
      const double w = u(0.004, 0.03), pitch = 1.0 / k;
      BoundaryLoop l;
      l.points = {{0, 0}, {1, 0}};
      for (int i = k - 1; i >= 0; --i) {  // tooth i: [x0, x0 + w] x [0.5, 1], then its slot
        const double x0 = i * pitch + 0.5 * (pitch - w);
        if (i == k - 1) l.points.push_back({1, 0.5});
        l.points.push_back({x0 + w, 0.5});
        l.points.push_back({x0 + w, 1});
        l.points.push_back({x0, 1});
        l.points.push_back({x0, 0.5});
      }
      l.points.push_back({0, 0.5});
      c.domain.loops = {l};
      std::snprintf(buf, sizeof buf, "comb %d %.3f", k, w);
    }
  }
  c.domain_name = buf;
  for (const BoundaryLoop& l : c.domain.loops) walls.push_back(l.points);
}

Case make_case(int seed, int kind_override, bool more) {
  std::mt19937 rng(static_cast<std::uint32_t>(seed));
  std::uniform_real_distribution<double> unit(0, 1);
  const auto u = [&](double a, double b) { return a + (b - a) * unit(rng); };
  const auto log_u = [&](double a, double b) { return std::exp(u(std::log(a), std::log(b))); };
  Case c;
  std::vector<std::pair<Vec2, double>> holes;
  char buf[160];
  std::vector<std::vector<Vec2>> walls;  // --shapes more: a boundary layer grows from these
  // (The classic domains draw first, so that a seed gives the same case as before.)
  std::mt19937 more_rng(static_cast<std::uint32_t>(seed) ^ 0x5eedu);
  constexpr unsigned kMore = 100;
  switch (more ? kMore : rng() % 5) {
    case kMore:
      more_domain(more_rng, c, walls);
      break;
    case 0:
      c.domain = Domain::unit_square();
      c.domain_name = "square";
      break;
    case 1: {
      const double cx = u(0.3, 0.7), cy = u(0.3, 0.7);
      BoundaryLoop l;
      l.points = {{0, 0}, {1, 0}, {1, cy}, {cx, cy}, {cx, 1}, {0, 1}};
      c.domain.loops = {l};
      std::snprintf(buf, sizeof buf, "L(%.2f,%.2f)", cx, cy);
      c.domain_name = buf;
      break;
    }
    case 2: {
      const double w = u(0.02, 0.1);
      c.domain = Domain::rectangle({0, 0}, {1, w});
      std::snprintf(buf, sizeof buf, "channel %.3f", w);
      c.domain_name = buf;
      break;
    }
    default: {  // 3, 4
      c.domain = Domain::unit_square();
      const int want = 1 + static_cast<int>(rng() % 3);
      for (int tries = 0; static_cast<int>(holes.size()) < want && tries < 100; ++tries) {
        const double r = u(0.02, 0.15);
        const Vec2 ctr{u(r + 0.03, 1 - r - 0.03), u(r + 0.03, 1 - r - 0.03)};
        bool ok = true;
        for (const auto& h : holes) ok = ok && norm(ctr - h.first) >= r + h.second + 0.03;
        if (ok) holes.push_back({ctr, r});
      }
      for (const auto& h : holes)
        c.domain.loops.push_back(circle(h.first, h.second, 24 + static_cast<int>(rng() % 72)));
      c.domain_name = std::to_string(holes.size()) + " holes";
    }
  }
  Vec2 lo, hi;
  c.domain.bounds(lo, hi);
  int kind = static_cast<int>(rng() % kRandomKinds);
  if (kind_override >= 0) kind = kind_override;
  const double hmax = u(0.02, 0.1);
  std::function<Metric2(Vec2)> f;
  if (kind == 0) {
    const double ang = u(0, kPi), hn = log_u(1e-4, 5e-3), w = u(0.002, 0.03);
    const Vec2 n{std::cos(ang), std::sin(ang)}, o{u(lo.x, hi.x), u(lo.y, hi.y)};
    f = [=](Vec2 p) {
      const double d = dot(p - o, n) / w;
      return aniso(n, hn + (hmax - hn) * (1 - std::exp(-d * d)), hmax);
    };
    std::snprintf(buf, sizeof buf, "shock hn %.1e w %.3f", hn, w);
  } else if (kind == 1) {
    const Vec2 o{u(-0.5, 1.5), u(-0.5, 1.5)};
    const double R = u(0.2, 1.0), hn = log_u(1e-4, 5e-3), w = u(0.002, 0.03);
    f = [=](Vec2 p) {
      const Vec2 q = p - o;
      const double r = std::max(1e-12, norm(q)), d = (r - R) / w;
      return aniso(q * (1 / r), hn + (hmax - hn) * (1 - std::exp(-d * d)), hmax);
    };
    std::snprintf(buf, sizeof buf, "cshock hn %.1e w %.3f R %.2f", hn, w, R);
  } else if (kind == 2) {
    const double h0 = log_u(1e-4, 2e-3), g = u(0.1, 0.5);
    const bool on_walls = holes.empty() || c.domain_name.rfind("channel", 0) == 0;
    f = [=](Vec2 p) {
      double best = INFINITY;
      Vec2 n{0, 1};
      if (!walls.empty()) best = test::nearest_wall(walls, p, &n);
      for (const auto& h : holes) {
        const Vec2 q = p - h.first;
        const double r = std::max(norm(q), 1e-12), d = std::max(0.0, r - h.second);
        if (d < best) {
          best = d;
          n = q * (1 / r);
        }
      }
      const double dy = std::min(p.y - lo.y, hi.y - p.y);
      if (walls.empty() && on_walls && dy < best) {
        best = std::max(dy, 0.0);
        n = {0, 1};
      }
      const double hn = std::min(hmax, h0 + g * best);
      return aniso(n, hn, std::min(hmax, std::max(hn, 0.01 + g * best)));
    };
    std::snprintf(buf, sizeof buf, "blayer h0 %.1e g %.2f", h0, g);
  } else if (kind == 3) {
    const double k = u(30, 200), A = u(0, 0.3), om = u(1, 8), y0 = u(0.3, 0.7),
                 eps = u(0.002, 0.01);
    f = [=](Vec2 p) {
      const double s = A * std::sin(om * p.x), ds = A * om * std::cos(om * p.x);
      const double v = k * (p.y - lo.y - y0 * (hi.y - lo.y) - s);
      const double t = std::tanh(v), d1 = 1 - t * t, d2 = -2 * t * d1;
      // f = tanh(v), v_x = -k s', v_y = k, v_xx = -k s''
      const double vx = -k * ds, vy = k;
      const Sym2 hess{d2 * vx * vx + d1 * k * A * om * om * std::sin(om * p.x), d2 * vx * vy,
                      d2 * vy * vy};
      const SymEigen e = eigen_sym(hess);
      const auto clip = [&](double l) {
        return std::clamp((2.0 / 9.0) / eps * std::abs(l), 1 / (hmax * hmax), 1e8);
      };
      return Metric2::from_sym(from_eigen_sym(clip(e.lambda1), clip(e.lambda2), e.phi));
    };
    std::snprintf(buf, sizeof buf, "tanh k %.0f A %.2f om %.1f eps %.4f", k, A, om, eps);
  } else if (kind == 5) {
    // The circle case's metric with other sizes: radial size h1 at radius R from a centre near
    // the domain's corner (x5 per 0.1 away from R), tangential h2 (x2 per 0.1), both up to 0.1.
    const double h1 = log_u(1e-4, 1e-3), h2 = u(0.02, 0.1), R = u(0.3, 0.9);
    const Vec2 o{lo.x + u(-0.1, 0.1), lo.y + u(-0.1, 0.1)};
    f = [=](Vec2 p) {
      const Vec2 q = p - o;
      const double r = std::max(1e-12, norm(q)), a = 10 * std::abs(R - r);
      return aniso(q * (1 / r), std::min(h1 * std::pow(5.0, a), 0.1),
                   std::min(h2 * std::pow(2.0, a), 0.1));
    };
    std::snprintf(buf, sizeof buf, "rings h1 %.1e h2 %.3f R %.2f", h1, h2, R);
  } else {
    const double a1 = u(0, kPi), a2 = a1 + u(0.3, kPi - 0.3), hn = log_u(3e-4, 5e-3),
                 w = u(0.003, 0.02);
    const Vec2 n1{std::cos(a1), std::sin(a1)}, n2{std::cos(a2), std::sin(a2)},
        o{u(lo.x, hi.x), u(lo.y, hi.y)};
    f = [=](Vec2 p) {
      const double d1 = dot(p - o, n1) / w, d2 = dot(p - o, n2) / w;
      return intersect(aniso(n1, hn + (hmax - hn) * (1 - std::exp(-d1 * d1)), hmax),
                       aniso(n2, hn + (hmax - hn) * (1 - std::exp(-d2 * d2)), hmax));
    };
    std::snprintf(buf, sizeof buf, "xshock hn %.1e w %.3f", hn, w);
  }
  c.metric_name = buf;
  c.field = std::make_shared<test::FnField>(std::move(f), "stress");
  return c;
}

// The field sampled on an n x n grid mesh of the domain's box.
std::shared_ptr<const MetricField> on_background(const Case& c, int n, MetricInterpolation mode,
                                                 double sample_gradation) {
  Vec2 lo, hi;
  c.domain.bounds(lo, hi);
  Mesh g = unit_square_grid(n);
  for (Vec2& p : g.xy) p = {lo.x + (hi.x - lo.x) * p.x, lo.y + (hi.y - lo.y) * p.y};
  std::vector<Metric2> ms;
  ms.reserve(g.xy.size());
  LocateHint h;
  for (const Vec2& p : g.xy) ms.push_back(c.field->at(p, h));
  if (sample_gradation > 1 && !apply_gradation(g, ms, sample_gradation).ok()) return nullptr;
  auto bg = BackgroundField::create(std::move(g), std::move(ms), mode);
  if (!bg) return nullptr;
  return *bg;
}

int strictly_convex_violations(const Mesh& m) {
  int bad = 0;
  for (const auto& q : m.quad) {
    for (int k = 0; k < 4; ++k) {
      const Vec2 a = m.xy[q[k]], b = m.xy[q[(k + 1) % 4]], c = m.xy[q[(k + 2) % 4]];
      if (!(cross(b - a, c - b) > 0)) {
        ++bad;
        break;
      }
    }
  }
  return bad;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"amesh stress sweep: random domains and metrics through adapt()"};
  int seeds = 200, first = 0, background = 0;
  std::string interpolation = "log-euclidean";
  double sample_gradation = 0;
  double equilateral_below = AdaptOptions{}.equilateral_below;
  std::string kind = "all", out, shapes = "classic";
  bool quads = false, warnings = false, strict = false, out_all = false, bend_limit = true;
  double gradation = 0, max_mean_gt160 = -1;
  app.add_option("--seeds", seeds, "number of cases")->check(CLI::Range(1, 1000000));
  app.add_option("--first", first, "first seed")->check(CLI::NonNegativeNumber);
  app.add_option("--kind", kind,
                 "all | shock | cshock | blayer | tanh | xshock | rings (circular layers, only "
                 "when asked for)");
  app.add_option("--shapes", shapes,
                 "classic (squares, L-shapes, channels, round holes) | more (airfoils, wedges, "
                 "stars, disks, narrow gaps, combs)")
      ->check(CLI::IsMember({"classic", "more"}));
  app.add_option("--background", background,
                 "sample each metric on an n x n background mesh (0: analytic)")
      ->check(CLI::Range(0, 2000));
  app.add_option("--interpolation", interpolation,
                 "interpolation of the --background samples (the paper's log-euclidean by "
                 "default, so the sweep compares with its history; linear-size, linear-metric)")
      ->check(CLI::IsMember({"linear-size", "log-euclidean", "linear-metric"}));
  app.add_option("--sample-gradation", sample_gradation,
                 "grade the --background samples on their grid first, as the server does "
                 "(MetricSource.sample_gradation; 0: off, the default here)");
  app.add_flag("--quads", quads, "quad-dominant output");
  app.add_option("--bend-limit", bend_limit,
                 "AdaptOptions::bend_limit (1: on, the default; 0: off)");
  app.add_option("--gradation", gradation, "AdaptOptions::gradation (0: off)");
  app.add_option("--equilateral-below", equilateral_below,
                 "AdaptOptions::equilateral_below (0: off)");
  app.add_option("--out", out, "write the flagged cases' meshes here");
  app.add_flag("--out-all", out_all, "with --out: write every case's mesh, not only the flagged");
  app.add_flag("--warnings", warnings, "print the generator's warnings for the flagged cases");
  app.add_flag("--strict", strict, "exit status 1 when a case is flagged too");
  app.add_option("--max-mean-gt160", max_mean_gt160,
                 "exit status 1 when the mean % of angles above 160 degrees is above this");
  CLI11_PARSE(app, argc, argv);
  const MetricInterpolation mode = *parse_metric_interpolation(interpolation);
  int kind_override = -1;
  if (kind != "all") {
    for (int k = 0; k < static_cast<int>(std::size(kKinds)); ++k)
      if (kind == kKinds[k]) kind_override = k;
    if (kind_override < 0) {
      std::fprintf(stderr, "unknown --kind %s\n", kind.c_str());
      return 2;
    }
  }
  if (!out.empty()) std::filesystem::create_directories(out);
  int failed = 0, invalid = 0, flagged = 0, runs = 0;
  double sum120 = 0, sum160 = 0, sum_al = 0;
  long long vertices = 0;
  for (int seed = first; seed < first + seeds; ++seed) {
    Case c = make_case(seed, kind_override, shapes == "more");
    std::shared_ptr<const MetricField> field =
        background > 0 ? on_background(c, background, mode, sample_gradation) : c.field;
    if (!field) {
      std::printf("seed %4d  background field refused\n", seed);
      ++failed;
      continue;
    }
    AdaptOptions opt;
    opt.quad_dominant = quads;
    opt.bend_limit = bend_limit;
    opt.gradation = gradation;
    opt.equilateral_below = equilateral_below;
    opt.max_vertices = 2'000'000;
    const auto t0 = std::chrono::steady_clock::now();
    auto r = adapt({c.domain, field}, opt);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!r) {
      std::printf("seed %4d %-14s %-34s ERROR %s\n", seed, c.domain_name.c_str(),
                  c.metric_name.c_str(), r.status().to_string().c_str());
      ++failed;
      continue;
    }
    const QualityReport& q = r->report;
    const int nonconvex = strictly_convex_violations(r->mesh);
    const bool bad = !q.validity.ok || q.edge_length.max > 2.0 || nonconvex > 0;
    ++runs;
    invalid += q.validity.ok ? 0 : 1;
    flagged += bad ? 1 : 0;
    sum120 += q.angles.pct_gt120;
    sum160 += q.angles.pct_gt160;
    sum_al += q.alignment.pct_within_10deg;
    vertices += q.vertices;
    std::printf(
        "seed %4d %-14s %-34s nv %7lld valid %d >120 %5.2f >160 %5.2f max l_M %.2f aligned "
        "%5.1f",
        seed, c.domain_name.c_str(), c.metric_name.c_str(), static_cast<long long>(q.vertices),
        q.validity.ok ? 1 : 0, q.angles.pct_gt120, q.angles.pct_gt160, q.edge_length.max,
        q.alignment.pct_within_10deg);
    if (quads) std::printf(" quads %zu non-convex %d", r->mesh.quad.size(), nonconvex);
    std::printf(" %.3f s%s\n", s, bad ? "  <<<" : "");
    if (bad && warnings)
      for (const std::string& w : r->warnings) std::printf("    %s\n", w.c_str());
    if ((bad || out_all) && !out.empty()) {
      const std::string path =
          (std::filesystem::path(out) / ("seed" + std::to_string(seed) + ".mesh")).string();
      if (Status w = io::write_mesh(r->mesh, path); !w.ok())
        std::printf("  not written: %s\n", w.to_string().c_str());
    }
  }
  std::printf(
      "\n%d runs, %d failed, %d invalid, %d flagged (invalid, an edge above 2, or a non-convex "
      "quad); mean %% of angles > 120: %.2f, > 160: %.2f; mean %% aligned: %.1f; %lld vertices\n",
      runs, failed, invalid, flagged, runs ? sum120 / runs : 0.0, runs ? sum160 / runs : 0.0,
      runs ? sum_al / runs : 0.0, vertices);
  const bool angles_bad = max_mean_gt160 >= 0 && runs > 0 && sum160 / runs > max_mean_gt160;
  if (angles_bad)
    std::printf("mean %% of angles above 160 degrees %.2f > %.2f (--max-mean-gt160)\n",
                sum160 / runs, max_mean_gt160);
  return failed > 0 || invalid > 0 || (strict && flagged > 0) || angles_bad ? 1 : 0;
}
