// File: amesh/generate/keyset.h  (internal)
//
// KeySet: a set of 64-bit keys (edge keys) with open addressing, each key with an optional
// mark; edge_key(): the key of a directed edge.
//
//   KeySet used;
//   used.reserve(n);
//   if (used.insert(edge_key(std::min(a, b), std::max(a, b)))) { /* first time */ }
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>

#include "amesh/mesh/mesh.h"

namespace amesh::gen {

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
  void rehash(std::size_t slots);
  std::unique_ptr<std::uint64_t[], Free> slots_;
  std::size_t n_ = 0;  // slots (a power of two, or 0)
  std::size_t size_ = 0;
};

}  // namespace amesh::gen
