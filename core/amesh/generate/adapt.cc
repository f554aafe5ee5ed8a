#include "amesh/generate/adapt.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <new>
#include <optional>
#include <stdexcept>

#include "amesh/generate/boundary.h"
#include "amesh/generate/complexity.h"
#include "amesh/generate/context.h"
#include "amesh/generate/edge_measure.h"
#include "amesh/generate/fill.h"
#include "amesh/generate/flips.h"
#include "amesh/generate/front.h"
#include "amesh/generate/initial.h"
#include "amesh/generate/keyset.h"
#include "amesh/generate/quads.h"
#include "amesh/generate/reconnect.h"
#include "amesh/generate/reconstruct.h"
#include "amesh/generate/repair.h"
#include "amesh/generate/scaffold.h"
#include "amesh/generate/smooth.h"
#include "amesh/metric/background_field.h"
#include "amesh/metric/bend_limit.h"
#include "amesh/metric/gradation.h"

namespace amesh {
namespace {

class StageClock {
 public:
  explicit StageClock(std::vector<StageTiming>& out) : out_(out) {}
  void lap(const char* stage) {
    const auto now = std::chrono::steady_clock::now();
    out_.push_back({stage, std::chrono::duration<double>(now - last_).count()});
    last_ = now;
  }

 private:
  std::vector<StageTiming>& out_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

Mesh to_mesh(const gen::Tri& tri) {
  Mesh m;
  m.xy = tri.xy;
  m.tri.reserve(tri.v.size());
  for (Index t = 0; t < tri.num_tri_slots(); ++t) {
    if (!tri.alive[t]) continue;
    m.tri.push_back(tri.v[t]);
    for (int j = 0; j < 3; ++j) {
      if (tri.constrained(t, j) && tri.nbr[t][j] == kNone) {
        m.edge.push_back({tri.v[t][gen::next3(j)], tri.v[t][gen::prev3(j)]});
        m.edge_ref.push_back(tri.ref[t][j]);
      }
    }
  }
  for (Index i = 0; i < tri.num_vertices(); ++i) {
    if (tri.vflag[i] & gen::kVCorner) m.corners.push_back(i);
  }
  return m;
}

Status validate_options(const AdaptOptions& o) {
  if (!(o.gradation == 0.0 || o.gradation > 1.0) || !std::isfinite(o.gradation)) {
    return invalid_argument("gradation must be 0 (off) or a ratio > 1, got " +
                            std::to_string(o.gradation));
  }
  if (!(o.hmin >= 0) || !(o.hmax >= 0) || (o.hmax > 0 && o.hmin > o.hmax)) {
    return invalid_argument("hmin/hmax must be >= 0 with hmin <= hmax");
  }
  if (o.max_vertices < 3) return invalid_argument("max_vertices must be at least 3");
  if (!(o.corner_angle_deg >= 0 && o.corner_angle_deg <= 180)) {
    return invalid_argument("corner_angle_deg must be within [0, 180]");
  }
  if (std::isnan(o.hausd) || std::isinf(o.hausd)) {
    return invalid_argument("hausd must be finite (< 0: automatic, 0: off), got " +
                            std::to_string(o.hausd));
  }
  if (!(o.ridge_angle_deg >= 0 && o.ridge_angle_deg <= 180)) {
    return invalid_argument("ridge_angle_deg must be within [0, 180]");
  }
  if (!(o.equilateral_below >= 0) || !std::isfinite(o.equilateral_below)) {
    return invalid_argument("equilateral_below must be 0 (off) or an anisotropy ratio, got " +
                            std::to_string(o.equilateral_below));
  }
  return {};
}

// Where the mesh falls short of the metric: the edges longer than 2 (as the report measures
// them), how many, the longest and where, so the caller can grade the metric or look there.
void warn_long_edges(AdaptResult& result, const MetricField& field) {
  const Mesh& m = result.mesh;
  std::int64_t n = 0;
  double worst = 0;
  Vec2 at{0, 0};
  LocateHint h;
  gen::KeySet seen;
  const auto edge = [&](Index a, Index b) {
    const Index lo = std::min(a, b), hi = std::max(a, b);
    if (!seen.insert(gen::edge_key(lo, hi))) return;
    const double l = edge_length(field, m.xy[a], m.xy[b], h, 8);
    if (l <= 2.0) return;
    ++n;
    if (l > worst) {
      worst = l;
      at = (m.xy[a] + m.xy[b]) * 0.5;
    }
  };
  for (const auto& t : m.tri)
    for (int k = 0; k < 3; ++k) edge(t[k], t[(k + 1) % 3]);
  for (const auto& q : m.quad)
    for (int k = 0; k < 4; ++k) edge(q[k], q[(k + 1) % 4]);
  if (n == 0) return;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%lld edges are longer than 2 in the metric (longest %.3g, near (%.6g, %.6g)): "
                "the metric changes faster there than elements can follow; a gradation (e.g. "
                "1.5) smooths it",
                static_cast<long long>(n), worst, at.x, at.y);
  result.warnings.emplace_back(buf);
}

// A metric that asks for far more than max_vertices is refused before the front starts, which
// would take long to get there (a uniform size of 1e-4 on the unit square, max_vertices 1M:
// 37 s; its first generation is the whole boundary, inserted into triangles that span the
// domain). The estimate (metric_complexity) is refused only when two independent ones both
// exceed twice max_vertices and agree within a factor 2: sampling a fine zone thinner than the
// samples' spacing over- or underestimates it at random, and the two then disagree. A cheap
// first estimate skips the second for any metric well below the limit.
Status refuse_far_too_fine(const gen::Tri& tri, gen::Context& ctx, double* estimate) {
  const double limit = 2.0 * static_cast<double>(ctx.options().max_vertices);
  const double c1 = gen::metric_complexity(tri, ctx, 256, 0);
  *estimate = c1;
  if (!(c1 > limit / 8)) return {};  // (NaN from a bad tensor: metric() reports it)
  return gen::refuse_estimates(
      c1, [&] { return gen::metric_complexity(tri, ctx, 2048, 1); }, ctx.options().max_vertices,
      "the metric", "vertices (its integral over the domain)");
}

// Before any boundary point is made, a metric whose integral over the domain is far above
// max_vertices is refused by that estimate on a grid of the domain's box (refuse_far_too_fine()
// says it again, better, from the initial triangulation, but reaching that can take minutes: a
// uniform size of 1e-7 on the unit square made 4e7 boundary points, 174 s and 11 GB, and then
// failed to triangulate them). Refused only when two grids agree within a factor 2, as there.
Status refuse_domain_far_too_fine(const Domain& domain, gen::Context& ctx) {
  const double limit = 2.0 * static_cast<double>(ctx.options().max_vertices);
  LocateHint hint;
  const double c1 = gen::domain_complexity(domain, ctx, hint, 32);
  if (!(c1 > limit)) return {};
  return gen::refuse_estimates(
      c1, [&] { return gen::domain_complexity(domain, ctx, hint, 128); },
      ctx.options().max_vertices, "the metric", "vertices (its integral over the domain)");
}

// The graded background, never coarser than the input metric: the intersection of the two at
// each point. Gradation only refines at the vertices it grades, but between them the background
// interpolates, and where the input metric varies faster than its mesh (a boundary layer's first
// rows, a shock narrower than the coarse size, a layer discontinuous across a corner's
// bisector) the interpolated field is coarser than the input: the mesh followed it there and
// the report, which measures the input metric, found edges of 2-4 that its repair could not all
// split (a comb of thin teeth with boundary layers on every wall: 72 edges above 2).
class GradedField final : public MetricField {
 public:
  GradedField(std::shared_ptr<const MetricField> graded, const MetricField& input)
      : graded_(std::move(graded)), input_(input) {}
  Metric2 at(Vec2 p, LocateHint& hint) const override {
    LocateHint inner{hint.inner, -1};
    const Metric2 m = input_.at(p, inner);
    hint.inner = inner.triangle;
    return intersect(graded_->at(p, hint), m);
  }
  std::string describe() const override {
    return "graded: " + graded_->describe() + ", at least " + input_.describe();
  }

 private:
  std::shared_ptr<const MetricField> graded_;
  const MetricField& input_;
};

// The metric scaled by s (sizes times s^-1/2). (The coarse run scales hmin and hmax alike.)
class ScaledField final : public MetricField {
 public:
  ScaledField(const MetricField& base, double s) : base_(base), s_(s) {}
  Metric2 at(Vec2 p, LocateHint& hint) const override {
    const Sym2 m = base_.at(p, hint).sym();
    return Metric2::from_sym(m * s_);
  }
  std::string describe() const override { return "scaled: " + base_.describe(); }

 private:
  const MetricField& base_;
  double s_;
};

// Meshes of more vertices than this (by the metric's integral) get a scaffold
// (gen::insert_scaffold()): the interior vertices of a mesh of the metric with sizes
// kScaffoldScale times larger, 1/64 of the vertices. Instructions of adapt() on chi with eps
// divided (callgrind): at 5.4k vertices +2% with a scaffold (scale 8), at 20k -13%, at 78k
// -21% (scale 4: -15%, 6: -19%, 10 and 12: -20%), at 303k -33% (scale 6).
constexpr double kScaffoldFrom = 10000;
constexpr double kScaffoldScale = 8;

Status build_scaffold(const AdaptInput& input, const AdaptOptions& options, gen::Context& ctx,
                      gen::Tri& tri, gen::AdvanceStats& stats) {
  const ScaledField coarse_field(ctx.field(), 1.0 / (kScaffoldScale * kScaffoldScale));
  AdaptInput coarse;
  coarse.domain = input.domain;
  // Non-owning (an empty owner): coarse_field outlives the call below.
  coarse.metric = std::shared_ptr<const MetricField>(std::shared_ptr<void>(), &coarse_field);
  AdaptOptions o = options;
  o.gradation = 0.0;
  o.compute_report = false;
  o.quad_dominant = false;
  o.smoothing = false;
  o.bend_limit = false;  // its vertices only guide the front's walks, and are removed
  o.hmin = options.hmin * kScaffoldScale;
  o.hmax = options.hmax * kScaffoldScale;
  const CancelFn cancel = [&ctx] { return ctx.cancelled(1); };
  Expected<AdaptResult> r = adapt(coarse, o, nullptr, cancel);
  if (!r.has_value()) {
    if (ctx.was_cancelled()) return cancelled("cancelled while building the scaffold");
    return {};  // no scaffold: the front works without, only slower
  }
  if (!build_adjacency(r->mesh).ok()) return {};
  return gen::insert_scaffold(tri, ctx, stats, r->mesh);
}

// Everything after the metric field is settled: boundary to report, into `result`.
// `report_ctx`: a context on the input metric, which the report measures; it is `ctx` unless
// the generator follows a graded field (the input sampled at a first mesh's vertices, graded
// and interpolated between them: coarser than the input where that mesh did not resolve it).
Status generate(const AdaptInput& input, const AdaptOptions& options, gen::Context& ctx,
                gen::Context& report_ctx, AdaptResult& result, StageClock& clock) {
  ctx.progress("boundary", 0.0, 0);
  AMESH_RETURN_IF_ERROR(refuse_domain_far_too_fine(input.domain, ctx));
  if (ctx.cancelled(1)) return cancelled("cancelled before the boundary");
  gen::BoundaryPoints bp;
  {  // The boundary in the bend-capped metric at every point it measures (a boundary layer on a
     // curved wall: the wall's spacing is the layer's long size).
    const gen::Context::BendScope bend(ctx,
                                       options.bend_limit ? gen::Context::kBendEverywhere : 0.0);
    AMESH_ASSIGN_OR_RETURN(bp, gen::discretize_boundary(input.domain, ctx));
  }
  clock.lap("boundary");
  ctx.progress("triangulate", 0.0, static_cast<std::int64_t>(bp.xy.size()));
  AMESH_ASSIGN_OR_RETURN(gen::Tri tri, gen::initial_triangulation(bp, ctx));
  if (options.bend_limit) {  // the boundary vertices' turn rates, for the steps from them
    for (Index x = 0; x < tri.num_vertices(); ++x) {
      if (tri.vflag[x] & gen::kVBox) continue;
      LocateHint h = tri.hint[x];
      float rate = 0;
      (void)ctx.vertex_metric(tri.xy[x], ctx.raw_metric(tri.xy[x], h), h, &rate);
      tri.set_bend(x, rate);
    }
  }
  double complexity = 0;
  AMESH_RETURN_IF_ERROR(refuse_far_too_fine(tri, ctx, &complexity));
  clock.lap("triangulate");

  // Room for the mesh the metric asks for (the paper's cases come out at 1.06-1.31 times the
  // estimate), so that its arrays are not copied as they grow: each doubling of a 1M-vertex
  // mesh's arrays faulted in fresh pages. Capped, as the estimate may be far off.
  if (complexity > 0) {
    const double nv = std::min({1.4 * complexity, 4e6, static_cast<double>(options.max_vertices)});
    const auto n = static_cast<std::size_t>(nv) + static_cast<std::size_t>(tri.num_vertices());
    tri.reserve(n, 2 * n);
  }
  gen::AdvanceStats stats;
  if (complexity > kScaffoldFrom) {
    ctx.progress("scaffold", 0.0, tri.num_vertices());
    AMESH_RETURN_IF_ERROR(build_scaffold(input, options, ctx, tri, stats));
    clock.lap("scaffold");
  }
  // Edges measured along the field already (the placements' walks, the fill's quadratures):
  // about 3 per vertex, room reserved at once (its doublings faulted in 64 MB at 1M vertices).
  gen::KeySet measured;
  measured.reserve(3 * tri.xy.capacity());
  {  // the front's scratch and the fill's checked triangles: freed before the reconnection
    gen::AdvanceScratch scratch;
    AMESH_RETURN_IF_ERROR(gen::advance_front(tri, ctx, stats, nullptr, &measured, &scratch));
    // The scaffold's vertices keep their slots (isolated, flagged kVBox) until the mesh is made.
    if (stats.scaffold_inserted > 0) gen::remove_scaffold(tri, ctx, stats);
    clock.lap("insert");
    // Where fronts met, or a fine zone lies inside coarse triangles, split the long edges and
    // advance again from the new points (a few rounds).
    std::vector<Index> seeds;
    Index scanned = 0;  // vertices below this were there when the previous round scanned
    std::vector<std::uint64_t> centres;  // the triangles whose centroid the fill checked
    for (int round = 0; round < 4; ++round) {
      seeds.clear();
      const Index nv = tri.num_vertices();
      AMESH_RETURN_IF_ERROR(
          gen::fill_long_edges(tri, ctx, stats, &seeds, round < 2, &measured, scanned, &centres));
      scanned = nv;
      if (seeds.empty() || round == 3) break;
      AMESH_RETURN_IF_ERROR(gen::advance_front(tri, ctx, stats, &seeds, &measured, &scratch));
    }
  }
  clock.lap("fill");
  ctx.progress("reconnect", 0.0, tri.num_vertices());
  const auto poll = [&ctx] { return ctx.cancelled(1); };
  stats.flips += gen::reconnect_all(tri, 8, poll);
  // The vertices stay where they are until the smoothing: edge lengths are measured once.
  gen::EdgeLengthMemo lengths;
  stats.flips += gen::flip_long_edges(tri, ctx, 4, &lengths);
  // Flat triangles first, so that the edges their flips make long are split by the repair;
  // again last, since a flat triangle is worse than a long edge.
  stats.flips += gen::flip_flat_triangles(tri, 4);
  if (gen::repair_long_edges(tri, ctx, stats, &measured, 4) > 0) {
    stats.flips += gen::flip_long_edges(tri, ctx, 4, &lengths);
    stats.flips += gen::flip_flat_triangles(tri, 4);
  }
  if (ctx.was_cancelled()) return cancelled("cancelled while reconnecting");
  clock.lap("reconnect");
  if (options.smoothing) {
    ctx.progress("smooth", 0.0, tri.num_vertices());
    AMESH_RETURN_IF_ERROR(gen::smooth(tri, ctx));
    gen::reconnect_all(tri, 8, poll);
    clock.lap("smooth");
  } else if (options.equilateral_below > 1.0) {
    // The equilateral zones follow no direction: smoothing them costs no alignment.
    ctx.progress("smooth", 0.0, tri.num_vertices());
    AMESH_RETURN_IF_ERROR(gen::smooth(tri, ctx, 2, options.equilateral_below));
    gen::reconnect_all(tri, 8, poll);
    clock.lap("smooth");
  }
  if (ctx.cancelled(1)) return cancelled("cancelled");
  if (stats.scaffold_inserted > 0) tri.compact();
  const auto make_mesh = [&] {
    result.mesh = to_mesh(tri);
    if (options.quad_dominant) gen::merge_quads(tri, result.mesh);
  };
  if (options.quad_dominant) ctx.progress("quads", 0.0, tri.num_vertices());
  make_mesh();
  if (options.quad_dominant) clock.lap("quads");
  if (options.compute_report) {
    ctx.progress("report", 0.0, result.mesh.num_vertices());
    result.report = compute_quality(result.mesh, *input.metric);
    // The report measures every edge (8-point quadrature, as evaluate.py does). An edge it
    // finds longer than 2 crosses a fine zone that lies between the points of the cheaper
    // measures above (a shock narrower than the coarse size): those edges are split, the
    // edges around the new points measured that way too, and the mesh reported again (within
    // the report's stage). The edges are measured and split in the metric the report measures:
    // with a gradation, where the graded field (interpolated between the vertices of the mesh
    // it was graded on) is coarser than the input metric, an edge long in the input metric is
    // short in the field the generator followed (the solver loop of docs/solver.md: 1-2 edges
    // of 2.0-2.4 in every mesh from 17k vertices on). Up to 12 rounds of splits per pass
    // (after the first, only around the points just inserted): a fine zone that the 8-point
    // measure places badly takes several splits near one end (a circular shock past a star's
    // spike in amesh_stress: 3.79 with 4 rounds, 1.84 with 12).
    if (result.report.edge_length.max > 2.0) {
      ctx.progress("report", 0.5, tri.num_vertices());
      for (int pass = 0; pass < 2 && result.report.edge_length.max > 2.0; ++pass) {
        if (gen::repair_long_edges(tri, report_ctx, stats, nullptr, 12,
                                   &result.report.edge_length.longer_than_2) == 0)
          break;
        stats.flips += gen::flip_long_edges(tri, report_ctx, 4);
        stats.flips += gen::flip_flat_triangles(tri, 4);
        if (report_ctx.was_cancelled() || report_ctx.bad_metric(nullptr))
          return cancelled("cancelled while repairing long edges");
        make_mesh();
        result.report = compute_quality(result.mesh, *input.metric);
      }
    }
    if (result.report.edge_length.max > 2.0) warn_long_edges(result, *input.metric);
    clock.lap("report");
  }
  result.counters = {{"generations", static_cast<double>(stats.generations)},
                     {"proposed", static_cast<double>(stats.proposed)},
                     {"inserted", static_cast<double>(stats.inserted)},
                     {"rejected_close", static_cast<double>(stats.rejected_close)},
                     {"rejected_outside", static_cast<double>(stats.rejected_outside)},
                     {"fill_inserted", static_cast<double>(stats.fill_inserted)},
                     {"merged", static_cast<double>(stats.merged)},
                     {"columns_dropped", static_cast<double>(stats.columns_dropped)},
                     {"flips", static_cast<double>(stats.flips)},
                     {"scaffold_inserted", static_cast<double>(stats.scaffold_inserted)},
                     {"scaffold_removed", static_cast<double>(stats.scaffold_removed)}};
  return {};
}

}  // namespace

namespace {
Expected<AdaptResult> adapt_unguarded(const AdaptInput& input, const AdaptOptions& options,
                                      const ProgressFn& progress, const CancelFn& cancel);
}  // namespace

// Memory running out (a metric finer than the machine holds, within max_vertices) is a status
// like any other: nothing throws out of the API.
Expected<AdaptResult> adapt(const AdaptInput& input, const AdaptOptions& options,
                            const ProgressFn& progress, const CancelFn& cancel) {
  const auto out_of_memory = [&options] {
    return resource_exhausted("out of memory while generating the mesh (max_vertices = " +
                              std::to_string(options.max_vertices) + ")");
  };
  try {
    return adapt_unguarded(input, options, progress, cancel);
  } catch (const std::bad_alloc&) {
    return out_of_memory();
  } catch (const std::length_error&) {
    return out_of_memory();
  }
}

namespace {

Expected<AdaptResult> adapt_unguarded(const AdaptInput& input, const AdaptOptions& requested,
                                      const ProgressFn& progress, const CancelFn& cancel) {
  if (!input.metric) return invalid_argument("no metric field given");
  AMESH_RETURN_IF_ERROR(validate_options(requested));
  AdaptOptions options = requested;
  // Quads are merged from right-triangle pairs: a quad-dominant mesh has them everywhere.
  if (options.quad_dominant) options.equilateral_below = 0.0;
  AMESH_RETURN_IF_ERROR(input.domain.validate());
  if (options.reconstruct) {
    bool bare = false;  // a loop without curves, to reconstruct
    for (const BoundaryLoop& l : input.domain.loops) bare = bare || l.curves.empty();
    if (bare) {
      AdaptInput rebuilt{gen::reconstruct_geometry(input.domain, options.ridge_angle_deg),
                         input.metric};
      AdaptOptions o = options;
      o.reconstruct = false;
      return adapt_unguarded(rebuilt, o, progress, cancel);
    }
  }
  AdaptResult result;
  StageClock clock(result.timings);
  std::shared_ptr<const MetricField> field = input.metric;
  if (options.gradation > 1.0) {
    // Gradation bounds the metric's growth along edges, which needs a mesh to grade on: the
    // metric is sampled on a first mesh generated for it, graded there (mmg's hgrad / BAMG's
    // ratio), and the final mesh generated from that background.
    AdaptOptions first = options;
    first.gradation = 0.0;
    first.compute_report = false;
    first.quad_dominant = false;
    AMESH_ASSIGN_OR_RETURN(AdaptResult pre, adapt(input, first, progress, cancel));
    std::vector<Metric2> metrics(pre.mesh.xy.size());
    LocateHint h;
    for (std::size_t i = 0; i < metrics.size(); ++i) {
      metrics[i] = input.metric->at(pre.mesh.xy[i], h);
      if (options.hmin > 0 || options.hmax > 0)
        metrics[i] = metrics[i].clipped(options.hmin, options.hmax);
    }
    AMESH_RETURN_IF_ERROR(apply_gradation(pre.mesh, metrics, options.gradation));
    // The first mesh is unit in the metric, so neighbouring sizes differ little and the
    // paper's interpolation serves; it keeps the analytic cases' meshes as they were.
    AMESH_ASSIGN_OR_RETURN(auto bg, BackgroundField::create(std::move(pre.mesh), std::move(metrics),
                                                            MetricInterpolation::kLogEuclidean));
    field = std::make_shared<GradedField>(std::shared_ptr<const MetricField>(std::move(bg)),
                                          *input.metric);
    clock.lap("gradation");
  }
  gen::Context ctx(*field, options, progress, cancel);
  std::optional<gen::Context> input_ctx;
  if (field != input.metric) input_ctx.emplace(*input.metric, options, progress, cancel);
  const Status st = generate(input, options, ctx, input_ctx ? *input_ctx : ctx, result, clock);
  Vec2 at;
  if (ctx.bad_metric(&at) || (input_ctx && input_ctx->bad_metric(&at))) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the metric field gave a tensor that is not finite and positive definite at "
                  "(%.9g, %.9g)",
                  at.x, at.y);
    return invalid_argument(buf);
  }
  AMESH_RETURN_IF_ERROR(st);
  result.report.timings = result.timings;
  return result;
}

}  // namespace
}  // namespace amesh
