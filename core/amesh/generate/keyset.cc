#include "amesh/generate/keyset.h"

#include <new>
#include <utility>

#include "amesh/common/huge_pages.h"

namespace amesh::gen {

void KeySet::rehash(std::size_t slots) {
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

}  // namespace amesh::gen
