#include "amesh/generate/edge_measure.h"

#include "amesh/generate/keyset.h"

namespace amesh::gen {

double screen_length(const Context& ctx, Vec2 pa, const EdgeEnds& ends, LocateHint& h) {
  const double l1 = metric_length(ctx.capped(ctx.field().at(pa + ends.e * (1.0 / 3.0), h)), ends.e);
  const double l2 = metric_length(ctx.capped(ctx.field().at(pa + ends.e * (2.0 / 3.0), h)), ends.e);
  return (ends.la + 3.0 * (l1 + l2) + ends.lb) * 0.125;
}

double EdgeLengthMemo::get(const Tri& tri, const MetricField& field, Index a, Index b) {
  const auto [it, fresh] = map_.try_emplace(edge_key(a, b), 0.0);
  if (fresh) {
    LocateHint h = tri.hint[a];
    it->second = edge_length(field, tri.xy[a], tri.xy[b], h, 8);
  }
  return it->second;
}

}  // namespace amesh::gen
