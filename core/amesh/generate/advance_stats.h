// File: amesh/generate/advance_stats.h  (internal)
//
// AdvanceStats: the counters of the insertion stages (the front, the scaffold, the fill, the
// repair and the flips), summed across the stages of one adapt() run.
#pragma once

#include <cstdint>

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

}  // namespace amesh::gen
