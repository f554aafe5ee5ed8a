// File: amesh/generate/adapt.h
//
// The generator's one entry point: a domain and a metric field in, a mesh unit-sized in the
// metric and aligned with it out (Marcum & Alauzet 2014, DESIGN.md §2): boundary
// discretisation in the metric, boundary-only Delaunay triangulation with boundary recovery,
// advancing-point (or advancing-front) point placement along the metric eigenvectors, metric
// reconnection, smoothing, and an optional quad-dominant merge.
//
//   amesh::AdaptInput in{amesh::Domain::unit_square(), field};
//   amesh::AdaptOptions opt;                    // the paper's best: advancing-point, aligned
//   auto r = amesh::adapt(in, opt, on_progress, [&] { return stop_requested; });
//   if (!r) return r.status();
//   write(r->mesh); print(r->report);
//
// Deterministic: the same input and options give bit-identical output. Never returns an
// invalid mesh. A metric that cannot be met still gives a valid mesh, with warnings saying
// where it falls short.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "amesh/common/status.h"
#include "amesh/generate/domain.h"
#include "amesh/mesh/mesh.h"
#include "amesh/metric/metric_field.h"
#include "amesh/quality/quality_report.h"

namespace amesh {

enum class Placement {
  kAdvancingPoint,  // right-angle placement: one point from each end of an active edge
  kAdvancingFront,  // one point from the edge midpoint at metric height sqrt(3)/2
};

struct AdaptOptions {
  Placement placement = Placement::kAdvancingPoint;
  bool aligned = true;         // place along the metric eigenvector nearest the front normal
  bool smoothing = false;      // metric-aware smoothing + final reconnection (off by default: the
                               // paper's meshes are unsmoothed, and it costs alignment here)
  bool quad_dominant = false;  // merge right-angle triangle pairs into quads
  double gradation = 0.0;      // > 1: bound the metric's growth per unit length (mmg hgrad); 0 off
  double hmin = 0.0;           // > 0: clip metric sizes from below
  double hmax = 0.0;           // > 0: clip metric sizes from above
  // RESOURCE_EXHAUSTED beyond this; at once, before meshing, when the metric's integral over
  // the domain (about the vertex count of a unit mesh) is clearly above twice this.
  std::int64_t max_vertices = 50'000'000;
  double corner_angle_deg = 30.0;  // boundary turns sharper than this become corners
  // Cap the metric's long size where its directions turn fast (a curved shock or boundary layer
  // whose long size is more than ~2 sqrt(radius x fine size): no straight-sided mesh is unit
  // there, and the fronts break up): h2 <= 1.75 sqrt(R h1) (amesh/metric/bend_limit.h). Costs
  // one or two evaluations of the field per anisotropic vertex; a Hessian's metric rarely needs
  // it.
  bool bend_limit = true;
  // Advancing-point only: where the metric's anisotropy (h_max / h_min) is below this at both
  // ends of a front edge, the edge places one point at metric height sqrt(3)/2 from its midpoint
  // (equilateral triangles) instead of one from each end (right triangles). Where no direction
  // is preferred the right triangle's hypotenuse only costs interpolation error (docs/metric.md:
  // up to 1.6x the L2 error where |H| is isotropic). Without `smoothing`, the vertices whose
  // ring is below it are smoothed (they follow no direction). 0 = off; quad_dominant: off.
  double equilateral_below = 2.0;
  // Fill AdaptResult::report. The report measures every edge as evaluate.py does (8-point
  // Gauss); edges it finds longer than 2 (across a zone finer than the generator's own
  // measures sample) are split then and the mesh reported again. Without the report that last
  // check is skipped too: such edges stay, and no warning says so.
  bool compute_report = true;
  // Loops with curves (Domain geometry, or the reconstruction below) only: boundary edges no
  // longer than a chord within `hausd` of its curve allows (the metric along the boundary
  // intersected with the size sqrt(8 hausd / curvature), mmg's -hausd). < 0: 0.01 x the
  // domain's bounding-box diagonal; 0: off.
  double hausd = -1.0;
  // Loops without curves: reconstruct a geometry from the polyline (ridges where it turns by
  // more than ridge_angle_deg, at corners and ref changes; an interpolating C2 cubic spline
  // through the vertices between ridges, a closed one for a loop without ridges), so that new
  // boundary points lie on that curve instead of the chords.
  bool reconstruct = false;
  double ridge_angle_deg = 45.0;
};

struct Progress {
  // "boundary", "triangulate", "scaffold" (meshes from 10k vertices), "insert", "fill",
  // "reconnect", "smooth", "quads", "report"
  std::string_view stage;
  double fraction = 0.0;  // 0..1 within the stage, best effort
  std::int64_t vertices = 0;
};
using ProgressFn = std::function<void(const Progress&)>;
// Polled often (at least every few milliseconds of work); true = stop with CANCELLED.
using CancelFn = std::function<bool()>;

struct AdaptInput {
  Domain domain;
  std::shared_ptr<const MetricField> metric;
};

struct AdaptResult {
  Mesh mesh;  // triangles, quads, boundary edges (with refs), corners; adjacency not built
  QualityReport report;
  std::vector<StageTiming> timings;
  std::vector<std::string> warnings;  // where the metric could not be met
  // What the generator did: generations, proposed, inserted, rejected_close, rejected_outside,
  // fill_inserted, merged, columns_dropped, flips, scaffold_inserted, scaffold_removed.
  std::vector<std::pair<std::string, double>> counters;
};

// Errors: INVALID_ARGUMENT (options, domain, a metric tensor that is not finite and positive
// definite), RESOURCE_EXHAUSTED (max_vertices; memory running out), CANCELLED. Nothing throws
// out of it but what the caller's own callbacks or field throw.
Expected<AdaptResult> adapt(const AdaptInput& input, const AdaptOptions& options = {},
                            const ProgressFn& progress = {}, const CancelFn& cancel = {});

}  // namespace amesh
