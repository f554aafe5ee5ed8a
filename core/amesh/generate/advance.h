// File: amesh/generate/advance.h  (internal)
//
// Steps 3-8 of DESIGN.md §2: the front of active edges, point placement (advancing-point or
// advancing-front, aligned with the metric eigenvectors or not), filtering, insertion by
// splitting, local reconnection, repeated until no point is generated; then a fill-in pass that
// splits the edges still too long (where fronts met) so that no edge is left far above unit.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>
#include <unordered_map>
#include <vector>

#include "amesh/common/huge_pages.h"
#include "amesh/generate/context.h"
#include "amesh/generate/triangulation.h"

namespace amesh::gen {

struct AdvanceStats {
  std::int64_t generations = 0;
  std::int64_t proposed = 0, inserted = 0, rejected_close = 0, rejected_outside = 0;
  std::int64_t fill_inserted = 0;
  std::int64_t merged = 0;           // candidates merged with a point of the same generation
  std::int64_t columns_dropped = 0;  // candidates dropped where a row ends a column
  std::int64_t flips = 0;
  std::int64_t scaffold_inserted = 0, scaffold_removed = 0;
};

// Candidate placement from start point s with inward normal n at metric target length.
// Exposed for tests: returns the candidate, the direction used and whether the step was
// shortened by the quadrature check. `hint` is scratch (meaningless afterwards).
struct Placement1 {
  Vec2 p;
  Vec2 dir;
  bool shortened = false;
};
// `other`: a wall's second pass (advance.cc, kAlongWall): where the step along the eigenvector
// nearest n in the metric would run nearly along the edge perp(n) there, the other eigenvector.
Placement1 place_point(Context& ctx, Vec2 s, const Metric2& ms, LocateHint& hint, Vec2 n,
                       double target, bool aligned, bool other = false);
// The same with ms.log() given (a vertex's Tri::lm): no logarithm to compute again.
Placement1 place_point(Context& ctx, Vec2 s, const Metric2& ms, const Sym2& ms_log,
                       LocateHint& hint, Vec2 n, double target, bool aligned, bool other = false);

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
// Key of the directed edge a -> b (use (min, max) for an undirected one).
inline std::uint64_t edge_key(Index a, Index b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

// A set of 64-bit keys (edge keys) with open addressing: no allocation per key, unlike
// std::unordered_set, whose nodes made the front bookkeeping slower per vertex as meshes grew.
// The slot of an edge key (a, b) starts at 8 a plus 0-7 from b: vertices are numbered as the
// front inserts them, so the keys of one generation's neighbourhood share a few cache lines,
// where a full mix of the key sent each lookup to a random line of a table of tens of MB (chi
// with eps/64, 303k vertices: about a tenth of the run's time). A key's probe sequence is
// kLocalProbes growing steps there (offsets 0, 1, 3, 6, ...: 36 slots), then growing steps from
// a full mix of the key: the keys of a vertex with thousands of edges (a fan) would otherwise
// all queue behind each other from the same 8 slots. A key is found at, or is absent before,
// the first empty slot of its sequence (nothing is ever removed). At most 3/4 of the slots used.
// Keys are below 2^62 - 1 (edge keys of vertices below 2^30); each key can carry a mark (bit 62
// of its slot), so that a fact about an edge costs no second key. A slot holds its key plus one
// (0: empty), so that a table comes zeroed from calloc: a large one as untouched pages from the
// kernel, with no pass over it before use, and with no page touched for the vertices that never
// come (a reserve ahead of the mesh costs address space only).
class KeySet {
 public:
  // True when `key` was not in the set (it is now).
  bool insert(std::uint64_t key) {
    if (4 * (size_ + 1) > 3 * n_) grow();
    const std::size_t i = find(key);
    if (slots_[i] != kEmpty) return false;
    slots_[i] = key + 1;
    ++size_;
    return true;
  }
  bool contains(std::uint64_t key) const {
    if (n_ == 0) return false;
    return slots_[find(key)] != kEmpty;
  }
  // Marks `key` (inserting it when absent).
  void mark(std::uint64_t key) {
    if (4 * (size_ + 1) > 3 * n_) grow();
    const std::size_t i = find(key);
    if (slots_[i] == kEmpty) ++size_;
    slots_[i] = (key + 1) | kMark;
  }
  // True when `key` is in the set and marked.
  bool marked(std::uint64_t key) const {
    if (n_ == 0) return false;
    const std::uint64_t k = slots_[find(key)];
    return k != kEmpty && (k & kMark) != 0;
  }
  std::size_t size() const { return size_; }
  // Room for n keys in all without growing (at most 3/4 of the slots used, as insert keeps).
  void reserve(std::size_t n) {
    std::size_t want = 1024;
    while (3 * want < 4 * n) want *= 2;
    if (want > n_) rehash(want);
  }

 private:
  static constexpr std::uint64_t kEmpty = 0;
  static constexpr std::uint64_t kMark = std::uint64_t{1} << 62;
  static constexpr int kLocalProbes = 8;
  struct Free {
    void operator()(std::uint64_t* p) const { std::free(p); }
  };
  // The slot holding `key` (marked or not), or the first empty one of its sequence (the table is
  // never full).
  std::size_t find(std::uint64_t key) const {
    const std::size_t mask = n_ - 1;
    const std::uint64_t stored = key + 1;
    const std::uint64_t hi = key >> 32;
    const std::uint64_t lo = (key & 0xffffffffULL) * 0x9E3779B97F4A7C15ULL;
    std::size_t i = static_cast<std::size_t>((hi << 3) + (lo >> 61)) & mask;
    for (int step = 1; step <= kLocalProbes; ++step) {
      if ((slots_[i] & ~kMark) == stored || slots_[i] == kEmpty) return i;
      i = (i + static_cast<std::size_t>(step)) & mask;
    }
    std::uint64_t m = key ^ (key >> 33);  // murmur3's finaliser
    m *= 0xff51afd7ed558ccdULL;
    m ^= m >> 33;
    i = static_cast<std::size_t>(m) & mask;
    for (std::size_t step = 1;; ++step) {
      if ((slots_[i] & ~kMark) == stored || slots_[i] == kEmpty) return i;
      i = (i + step) & mask;
    }
  }
  void grow() { rehash(n_ == 0 ? 1024 : 2 * n_); }
  void rehash(std::size_t slots) {
    std::unique_ptr<std::uint64_t[], Free> old = std::move(slots_);
    const std::size_t old_n = n_;
    auto* fresh = static_cast<std::uint64_t*>(std::calloc(slots, sizeof(std::uint64_t)));
    if (fresh == nullptr) throw std::bad_alloc();
    slots_.reset(fresh);
    n_ = slots;
    advise_huge_pages(fresh, slots * sizeof(std::uint64_t));  // before the slots are written
    size_ = 0;
    for (std::size_t j = 0; j < old_n; ++j) {
      const std::uint64_t k = old[j];
      if (k == kEmpty) continue;
      slots_[find((k & ~kMark) - 1)] = k;
      ++size_;
    }
  }
  std::unique_ptr<std::uint64_t[], Free> slots_;
  std::size_t n_ = 0;  // slots (a power of two, or 0)
  std::size_t size_ = 0;
};

// The fill splits edges longer than this in the metric (by their vertex metrics, or measured
// along the edge where those may hide a fine zone); flip_long_edges() uses it too. Halves of a
// split edge are >= 0.85. 1.8 left triangles with every edge near 1.7 where fronts met, and
// their P1 error at 1.7^2 ~ 2.9 times that of a unit edge (chi: L-inf 0.0054 at 1.8, 0.0047 at
// 1.7, 0.0042 at 1.6 with 4.7% more vertices and more obtuse angles).
inline constexpr double kFillSplit = 1.7;

// repair_long_edges() splits the edges measured (8-point quadrature) above kRepairLong; an edge
// whose screen (the field at its thirds, the vertex metrics at its ends) is below kRepairScreen
// is not measured at 8 points (the fill marks, in the set of measured edges, those whose screen
// it took below kRepairScreen).
// At 0.75 kRepairLong, 7% of chi's edges at 850k vertices (screens 1.43-1.7, the fill splitting
// above 1.7) were measured at 8 points: 1.7 of the run's 25 field evaluations per vertex. At
// 0.85 the meshes of the paper's cases and of chi x4-x64 are the same bit for bit (x256: the
// same vertex count), and the stress sweeps flag the same cases.
inline constexpr double kRepairLong = 1.9;  // below the report's 2.0, with room for its rounding
inline constexpr double kRepairScreen = 0.85 * kRepairLong;

// The scaffold: interior points spaced several unit lengths apart (the vertices of a mesh of
// the metric scaled down), inserted before the front starts, so that the triangles ahead of a
// front row reach a scaffold point a few lengths away instead of the far side of the domain.
// Each insertion's reconnection then stays local: without it, a new point of a row takes over
// the fan of edges its neighbour had to the far side, whose size grows with the distance to it
// (~N^(1/4) flips per vertex). The front clears a scaffold vertex as its points come within
// kScaffoldClear of it; remove_scaffold() clears the rest. Points closer than kScaffoldClear to
// a vertex or a boundary edge are not inserted.
inline constexpr double kScaffoldClear = 3.0;
// `coarse`: a mesh of the domain, with its adjacency built (build_adjacency), whose interior
// vertices are the scaffold's points.
Status insert_scaffold(Tri& tri, Context& ctx, AdvanceStats& stats, const Mesh& coarse);
// Removes every scaffold vertex still in `tri` (they keep their slots, flagged kVBox, until
// tri.compact()). Returns how many could not be removed (they stay as ordinary vertices).
Index remove_scaffold(Tri& tri, Context& ctx, AdvanceStats& stats);

// Splits edges longer than kFillSplit in the metric at their metric midpoint (vertex metrics,
// and on the first pass, when measure_hidden, a 4-point quadrature of the field for edges near
// unit so that a fine zone between vertices is found); appends the new vertices to *inserted
// when given.
// `measured` (optional) remembers the edges already measured by quadrature across calls, so an
// edge that survives from one call to the next is not measured again.
// With `since` > 0, only the triangles around the vertices numbered `since` and above (those
// inserted after an earlier call scanned the mesh) and their neighbours are examined.
// `checked` (optional) remembers, per triangle slot, the triangle whose centroid metric was
// checked, so that a triangle that survives from one call to the next is not checked again.
Status fill_long_edges(Tri& tri, Context& ctx, AdvanceStats& stats,
                       std::vector<Index>* inserted = nullptr, bool measure_hidden = true,
                       KeySet* measured = nullptr, Index since = 0,
                       std::vector<std::uint64_t>* checked = nullptr);

// Last resort for edges still longer than the fill's threshold (their splits were refused: a
// vertex lies close to every split point): flips each into the quad's other diagonal when that
// is shorter, both measured along the edge in the field. Run after the last reconnection
// sweep, which would undo it. Returns the flips.
// With `memo`, each directed edge's 8-point length is measured once across calls (the
// vertices must not move in between): the same flips, fewer metric evaluations.
class EdgeLengthMemo;
int flip_long_edges(Tri& tri, Context& ctx, int max_sweeps, EdgeLengthMemo* memo = nullptr);

// 8-point lengths (edge_length) of directed edges a -> b, measured from a with a's locate hint,
// remembered by (a, b): valid while no vertex moves.
class EdgeLengthMemo {
 public:
  double get(const Tri& tri, const MetricField& field, Index a, Index b) {
    const auto [it, fresh] = map_.try_emplace(edge_key(a, b), 0.0);
    if (fresh) {
      LocateHint h = tri.hint[a];
      it->second = edge_length(field, tri.xy[a], tri.xy[b], h, 8);
    }
    return it->second;
  }

 private:
  std::unordered_map<std::uint64_t, double> map_;
};

// Last pass for the edges the report would call long (8-point quadrature of the field above
// ~1.9): splits each at its field midpoint (or a third from either end), with a looser closeness
// limit than the fill's, in up to max_rounds rounds. Measures the edges whose vertex metrics say
// longer than 1.2, and those above 0.8 not in `measured` (when given). Returns the vertices
// added. With `seeds` (edges as vertex pairs, the quality report's long ones), the first round
// looks only at their triangles and those triangles' neighbours, and every edge looked at is
// measured at 8 points (a fine zone can lie between the screens' points).
int repair_long_edges(Tri& tri, Context& ctx, AdvanceStats& stats, const KeySet* measured,
                      int max_rounds, const std::vector<std::array<Index, 2>>* seeds = nullptr);

// Triangles flat to rounding (as a reader computes the area from the coordinates, in the stored
// vertex order: zero, negative, or below 1e-10 of the longest edge squared, though positive to
// the exact predicates) are flipped across their longest edge when that makes both triangles
// less flat. Run last. Returns the flips.
int flip_flat_triangles(Tri& tri, int max_sweeps);

// Metric2::length(u), computed the same way (sqrt of the clamped quadratic form) but inline:
// the hot loops below call it millions of times, and across translation units it is a call.
inline double metric_length(const Metric2& m, Vec2 u) {
  return std::sqrt(std::max(0.0, m.length2(u)));
}

// Metric length of the edge (a, b) from the vertex metrics (geometric law, paper eq. 6).
inline double vertex_edge_length(const Tri& tri, Index a, Index b) {
  return edge_length_geometric(tri.xy[b] - tri.xy[a], tri.met[a], tri.met[b]);
}

// vertex_edge_length(tri, a, b) > threshold, mostly without the logarithm: that length is the
// logarithmic mean of the two end lengths, which lies between their geometric and arithmetic
// means.
inline bool vertex_edge_longer(const Tri& tri, Index a, Index b, double threshold) {
  const Vec2 e = tri.xy[b] - tri.xy[a];
  const double la = metric_length(tri.met[a], e), lb = metric_length(tri.met[b], e);
  if (la + lb <= 2 * threshold) return false;
  if (la * lb > threshold * threshold) return true;
  return edge_length_geometric(e, tri.met[a], tri.met[b]) > threshold;
}

// The end lengths of the edge (a, b) in its two vertex metrics, for several vertex_edge_longer()
// tests of one edge: longer(threshold) is vertex_edge_longer(tri, a, b, threshold), bit for bit.
struct EdgeEnds {
  EdgeEnds() = default;
  EdgeEnds(const Tri& tri, Index a, Index b)
      : e(tri.xy[b] - tri.xy[a]),
        ma(&tri.met[a]),
        mb(&tri.met[b]),
        la(metric_length(tri.met[a], e)),
        lb(metric_length(tri.met[b], e)) {}
  bool longer(double threshold) const {
    if (la + lb <= 2 * threshold) return false;
    if (la * lb > threshold * threshold) return true;
    return edge_length_geometric(e, *ma, *mb) > threshold;
  }
  Vec2 e{};
  const Metric2* ma = nullptr;
  const Metric2* mb = nullptr;
  double la = 0.0, lb = 0.0;
};

}  // namespace amesh::gen
