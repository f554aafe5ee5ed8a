// File: amesh/common/huge_pages.h
//
// Transparent huge pages for the few large arrays a big mesh fills once (the triangulation's
// per-vertex and per-triangle arrays, the front's scratch, hash tables of edges). On Linux with
// THP in "madvise" mode (Debian's default) such an array is otherwise faulted in 4 KiB at a
// time: a 1M-vertex mesh took ~118k page faults, a tenth of its run. Advice only: no effect on
// results, a no-op elsewhere, on small arrays and where the kernel declines.
//
//   std::vector<Vec2> xy;
//   xy.reserve(n);
//   advise_huge_pages(xy);  // before the memory is first written
#pragma once

#include <cstddef>

namespace amesh {

// Advises the 2 MiB-aligned pages inside [data, data + bytes) (none below 4 MiB).
void advise_huge_pages(const void* data, std::size_t bytes) noexcept;

// The capacity of a contiguous container (std::vector), written or not.
template <class V>
void advise_huge_pages(const V& v) noexcept {
  advise_huge_pages(v.data(), v.capacity() * sizeof(*v.data()));
}

}  // namespace amesh
