// File: amesh/generate/front.h  (internal)
//
// The front (DESIGN.md §2 steps 3-7): the active edges, queued by the level of the step they
// ask for; each generation places points from the finest level's edges (advancing-point from
// their vertices, or advancing-front from their midpoints), merges near-duplicates, inserts
// them, and collects the next front from the triangles around the new vertices; repeated until
// no point is generated.
//
//   AdvanceStats stats;
//   AMESH_RETURN_IF_ERROR(advance_front(tri, ctx, stats));
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "amesh/common/huge_pages.h"
#include "amesh/generate/advance_stats.h"
#include "amesh/generate/context.h"
#include "amesh/generate/triangulation.h"

namespace amesh::gen {

// Per-vertex scratch of advance_front(), kept from one call to the next: the fill's seeded calls
// at 1M vertices each cleared ~70 MB of fresh pages for it (their first new vertex is numbered
// ~1M). What a call finds here from an earlier one does not count: directions belong to the
// call that placed them, and generations are numbered across calls.
class AdvanceScratch {
 public:
  // A new call: the directions placed before are forgotten.
  void begin_call(std::size_t capacity) {
    if (tag_.capacity() < capacity) {
      tag_.reserve(capacity);
      d_.reserve(capacity);
      born_.reserve(capacity);
      advise_huge_pages(tag_);
      advise_huge_pages(d_);
      advise_huge_pages(born_);
    }
    ++call_;
  }
  // False when a direction within `same` (cosine) of d was placed from x in this call;
  // otherwise remembers d (up to two directions per vertex) and returns true.
  bool seen_or_add(Index x, Vec2 d, double same) {
    const auto i = static_cast<std::size_t>(x);
    if (i >= tag_.size()) {  // a little ahead (set_born's step): these pages are zeroed as grown
      tag_.resize(i + i / 8 + 16, 0);
      d_.resize(tag_.size());
    }
    std::uint32_t n = tag_[i] >> 2 == call_ ? tag_[i] & 3 : 0;
    for (std::uint32_t k = 0; k < n; ++k)
      if (dot(d_[i][k], d) > same) return false;
    if (n < 2) d_[i][n++] = d;
    tag_[i] = call_ << 2 | n;
    return true;
  }
  // The generation that inserted x (its low 32 bits) and the vertex it was placed from.
  void set_born(Index x, std::int64_t generation, Index source) {
    const auto i = static_cast<std::size_t>(x);
    if (i >= born_.size()) born_.resize(i + i / 8 + 16, Born{});
    born_[i] = {static_cast<std::uint32_t>(generation), source};
  }
  // The vertex x was placed from (kNone: unknown, or not placed by the front).
  Index source_of(Index x) const {
    const auto i = static_cast<std::size_t>(x);
    return i < born_.size() ? born_[i].source : kNone;
  }
  // True when x was inserted in `generation` from another source than `source`.
  bool born_elsewhere(Index x, std::int64_t generation, Index source) const {
    const auto i = static_cast<std::size_t>(x);
    return i < born_.size() && born_[i].source != kNone &&
           born_[i].generation == static_cast<std::uint32_t>(generation) &&
           born_[i].source != source;
  }

 private:
  struct Born {
    std::uint32_t generation = 0;
    Index source = kNone;
  };
  std::uint32_t call_ = 0;          // below 2^30 calls
  std::vector<std::uint32_t> tag_;  // call << 2 | directions placed in that call
  std::vector<std::array<Vec2, 2>> d_;
  std::vector<Born> born_;
};

class KeySet;
// Advances from the boundary edges, or (seeds given) from the active edges around those vertices.
// `walked` (optional) receives the keys of the edges (source, point) whose metric length the
// placement's walk measured (points not merged nor moved), so that the fill does not measure
// them again. `scratch` (optional) is kept by the caller across calls.
Status advance_front(Tri& tri, Context& ctx, AdvanceStats& stats,
                     const std::vector<Index>* seeds = nullptr, KeySet* walked = nullptr,
                     AdvanceScratch* scratch = nullptr);

}  // namespace amesh::gen
