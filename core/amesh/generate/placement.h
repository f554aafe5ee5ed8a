// File: amesh/generate/placement.h  (internal)
//
// Point placement (DESIGN.md §2.1): from a start point s with inward normal n, a step of
// metric target length along the metric eigenvector nearest n (or along n), its direction taken
// from the chord's middle, its length measured along the step in the field.
//
//   LocateHint h = tri.hint[x];
//   const PlacedPoint pl = place_point(ctx, tri.xy[x], tri.met[x], tri.lm[x], h, n, 1.0, true);
#pragma once

#include "amesh/generate/context.h"
#include "amesh/geometry/vec2.h"
#include "amesh/metric/metric2.h"
#include "amesh/metric/metric_field.h"
#include "amesh/metric/sym2_spectral.h"

namespace amesh::gen {

// The point a placement found, the direction it stepped along and whether the step was
// shortened by the walk's measure of its length.
struct PlacedPoint {
  Vec2 p;
  Vec2 dir;
  bool shortened = false;
};
// Candidate placement from start point s with inward normal n at metric target length; `hint`
// is scratch (meaningless afterwards).
// `other`: a wall's second pass (front.cc, kAlongWall): where the step along the eigenvector
// nearest n in the metric would run nearly along the edge perp(n) there, the other eigenvector.
PlacedPoint place_point(Context& ctx, Vec2 s, const Metric2& ms, LocateHint& hint, Vec2 n,
                        double target, bool aligned, bool other = false);
// The same with ms.log() given (a vertex's Tri::lm): no logarithm to compute again.
PlacedPoint place_point(Context& ctx, Vec2 s, const Metric2& ms, const Sym2& ms_log,
                        LocateHint& hint, Vec2 n, double target, bool aligned, bool other = false);

// The eigenvector a placement with normal n steps along (the one of the larger metric cosine
// with n), and whether that step leaves the edge (direction perp(n)) at a metric angle whose
// sine is below kAlongWall while the other eigenvector's step leaves it more steeply.
struct DirectionChoice {
  bool iso = false;    // below kIsoRatio: the normal itself
  bool first = false;  // v1 (else v2)
  bool along = false;  // the step runs nearly along the edge in the metric
  SymEigen e;
};
DirectionChoice direction_choice(const Metric2& m, Vec2 n, bool need_along = true);

// The placement direction: the eigenvector nearest n in the metric (DirectionChoice), or with
// `other` the other one where that one's step runs nearly along the edge.
Vec2 choose_direction(const Metric2& m, Vec2 n, bool aligned, bool other = false);

// The t in [0, tmax] where the metric length along s + t d reaches `target` (tmax if never).
double step_for_length(Context& ctx, Vec2 s, Vec2 d, double tmax, double target, LocateHint& hint,
                       bool* shortened);

}  // namespace amesh::gen
