// KeySet (advance.h): the generator's open-addressing set of edge and triangle keys.
#include <cstdint>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "amesh/generate/advance.h"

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
      // Keys like the generator's: edge keys (two 32-bit indices) and ones with the top bits
      // set (screened edges, triangle keys); about a third repeat an earlier key.
      std::uint64_t k =
          gen::edge_key(static_cast<Index>(rng() % 3000), static_cast<Index>(rng() % 3000));
      if (rng() % 4 == 0) k |= std::uint64_t{1} << (62 + rng() % 2);
      EXPECT_EQ(ks.insert(k), ref.insert(k).second) << i;
      const std::uint64_t q =
          gen::edge_key(static_cast<Index>(rng() % 3000), static_cast<Index>(rng() % 3000));
      EXPECT_EQ(ks.contains(q), ref.count(q) == 1) << i;
    }
    EXPECT_EQ(ks.size(), ref.size());
    for (std::uint64_t k : ref) EXPECT_TRUE(ks.contains(k));
  }
}

TEST(KeySet, ReserveKeepsTheKeysAndNeverShrinks) {
  gen::KeySet ks;
  EXPECT_FALSE(ks.contains(1));
  for (std::uint64_t k = 0; k < 3000; ++k) ks.insert(k * 0x9e3779b97f4a7c15ULL);
  ks.reserve(10);  // smaller than what is there: nothing lost
  ks.reserve(100000);
  EXPECT_EQ(ks.size(), 3000u);
  for (std::uint64_t k = 0; k < 3000; ++k) {
    EXPECT_TRUE(ks.contains(k * 0x9e3779b97f4a7c15ULL));
    EXPECT_FALSE(ks.insert(k * 0x9e3779b97f4a7c15ULL));
  }
}

}  // namespace
}  // namespace amesh
