// File: amesh/generate/complexity.h  (internal)
//
// The metric's complexity over the triangulated domain, C = integral of sqrt(det M): a mesh
// unit in the metric has about C vertices (2 / sqrt(3) C for equilateral unit triangles; the
// generator gives 1.05-1.3 C on the paper's cases). adapt() estimates it on the initial
// triangulation to refuse, before the front starts, a metric far finer than max_vertices allows.
#pragma once

#include <cstdint>
#include <functional>

#include "amesh/common/status.h"
#include "amesh/generate/context.h"
#include "amesh/generate/domain.h"
#include "amesh/generate/triangulation.h"

namespace amesh::gen {

// C estimated from `samples` evaluations of the metric, stratified by area over the live
// triangles: the k-th at the area fraction (k + 1/2) / samples of the triangles in index order,
// placed inside its triangle by the R2 low-discrepancy sequence (offset by `sequence`, so that
// two calls with different offsets are independent estimates). Deterministic; 0 for a
// triangulation without area.
double metric_complexity(const Tri& tri, Context& ctx, int samples, int sequence = 0);

// C estimated before any triangulation, by the midpoint rule on an n x n grid of the domain's
// bounding box, inside by the even-odd rule along each row (holes included).
double domain_complexity(const Domain& domain, Context& ctx, LocateHint& hint, int n);

// RESOURCE_EXHAUSTED "<subject> asks for about N <unit>, more than max_vertices = ..." when a
// first estimate and a second, independent one (computed only then) both exceed twice
// max_vertices and agree within a factor 2: a sample that lands in a spot finer than the
// samples' spacing over- or underestimates at random, and the two then disagree.
Status refuse_estimates(double first, const std::function<double()>& second,
                        std::int64_t max_vertices, const char* subject, const char* unit);

}  // namespace amesh::gen
