// KeySet (keyset.h): the generator's open-addressing set of edge and triangle keys.
#include <cstdint>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "amesh/generate/keyset.h"

namespace amesh {
namespace {

// Against std::set on random keys with repeats: the same answers from insert and contains,
// through the growths (from empty) and after a reserve made in the middle.
TEST(KeySet, AgreesWithStdSetThroughGrowthAndReserve) {
  for (const bool reserve : {false, true}) {
    SCOPED_TRACE(reserve ? "reserve" : "grow");
    gen::KeySet ks;
    std::set<std::uint64_t> ref;
    std::mt19937_64 rng(7);
    for (int i = 0; i < 20000; ++i) {
      if (reserve && i == 5000) ks.reserve(ks.size() + 40000);
      // Keys like the generator's: edge keys (two vertex indices below 2^30), some of vertices
      // near that bound; about a third repeat an earlier key.
      std::uint64_t k =
          gen::edge_key(static_cast<Index>(rng() % 3000), static_cast<Index>(rng() % 3000));
      if (rng() % 4 == 0) k |= std::uint64_t{1} << (61 - rng() % 2);
      EXPECT_EQ(ks.insert(k), ref.insert(k).second) << i;
      const std::uint64_t q =
          gen::edge_key(static_cast<Index>(rng() % 3000), static_cast<Index>(rng() % 3000));
      EXPECT_EQ(ks.contains(q), ref.count(q) == 1) << i;
    }
    EXPECT_EQ(ks.size(), ref.size());
    for (std::uint64_t k : ref) EXPECT_TRUE(ks.contains(k));
  }
}

// Marks against a std::set of marked keys: a mark inserts its key, is kept through growths and
// a reserve, and a marked key is found and refused by insert like any other.
TEST(KeySet, MarksAreKeptThroughGrowthAndReserveAndOnlyOnTheirKeys) {
  gen::KeySet ks;
  std::set<std::uint64_t> keys, marks;
  std::mt19937_64 rng(11);
  const auto key = [&] {
    return gen::edge_key(static_cast<Index>(rng() % 2000), static_cast<Index>(rng() % 2000));
  };
  for (int i = 0; i < 30000; ++i) {
    if (i == 12000) ks.reserve(ks.size() + 50000);
    const std::uint64_t k = key();
    switch (rng() % 3) {
      case 0:
        EXPECT_EQ(ks.insert(k), keys.insert(k).second) << i;
        break;
      case 1:
        ks.mark(k);
        keys.insert(k);
        marks.insert(k);
        break;
      default: {
        const std::uint64_t q = key();
        EXPECT_EQ(ks.contains(q), keys.count(q) == 1) << i;
        EXPECT_EQ(ks.marked(q), marks.count(q) == 1) << i;
      }
    }
  }
  EXPECT_EQ(ks.size(), keys.size());
  for (std::uint64_t k : keys) {
    EXPECT_TRUE(ks.contains(k));
    EXPECT_EQ(ks.marked(k), marks.count(k) == 1);
    EXPECT_FALSE(ks.insert(k));
  }
  gen::KeySet empty;
  EXPECT_FALSE(empty.marked(5));
}

TEST(KeySet, ReserveKeepsTheKeysAndNeverShrinks) {
  gen::KeySet ks;
  EXPECT_FALSE(ks.contains(1));
  for (std::uint64_t k = 0; k < 3000; ++k) ks.insert((k * 0x9e3779b97f4a7c15ULL) >> 2);
  ks.reserve(10);  // smaller than what is there: nothing lost
  ks.reserve(100000);
  EXPECT_EQ(ks.size(), 3000u);
  for (std::uint64_t k = 0; k < 3000; ++k) {
    EXPECT_TRUE(ks.contains((k * 0x9e3779b97f4a7c15ULL) >> 2));
    EXPECT_FALSE(ks.insert((k * 0x9e3779b97f4a7c15ULL) >> 2));
  }
}

// Keys crowded onto a few slots: a hub vertex with 100k edges (a fan; their local probes hold
// 8 slots' worth, the rest go on from a full mix of the key), its neighbours' edges beside it, and
// vertices 2^k apart whose first slots coincide in any table smaller than 8 * 2^k. Every key is
// found, every repeat refused, none found that was not inserted.
TEST(KeySet, CrowdedSlotsOfAHubAndOfAliasedVerticesAreAllKept) {
  gen::KeySet ks;
  std::set<std::uint64_t> ref;
  const auto add = [&](Index a, Index b) {
    const std::uint64_t k = gen::edge_key(a, b);
    EXPECT_EQ(ks.insert(k), ref.insert(k).second) << a << " " << b;
  };
  for (Index b = 1; b < 100000; ++b) add(100, b);  // the hub: most keys past its local probes
  for (Index a = 90; a < 110; ++a)
    for (Index b = a + 1; b < a + 8; ++b) add(a, b);
  for (Index k = 0; k < 22; ++k)
    for (Index b = 0; b < 50; ++b) add(Index{1} << k, b);
  for (Index b = 1; b < 100000; b += 7) add(100, b);  // repeats
  EXPECT_EQ(ks.size(), ref.size());
  for (std::uint64_t k : ref) EXPECT_TRUE(ks.contains(k));
  for (Index b = 100000; b < 101000; ++b) EXPECT_FALSE(ks.contains(gen::edge_key(100, b)));
  for (Index b = 50; b < 60; ++b) EXPECT_FALSE(ks.contains(gen::edge_key(Index{1} << 21, b)));
}

}  // namespace
}  // namespace amesh
