#include "amesh/common/huge_pages.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

namespace amesh {
namespace {

// Advice only: null, empty, small and unaligned ranges are accepted and the data is untouched.
TEST(HugePages, AnyRangeIsAcceptedAndDataKept) {
  advise_huge_pages(nullptr, 0);
  advise_huge_pages(nullptr, std::size_t{1} << 30);
  std::vector<int> small(100);
  advise_huge_pages(small);
  std::vector<std::uint64_t> big(std::size_t{3} << 20);
  std::iota(big.begin(), big.end(), std::uint64_t{7});
  advise_huge_pages(big.data() + 1, (big.size() - 3) * sizeof(std::uint64_t));
  advise_huge_pages(big);
  for (std::size_t i = 0; i < big.size(); i += 4099) ASSERT_EQ(big[i], 7 + i);
}

#if defined(__linux__)
std::string read_file(const char* path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Kilobytes of AnonHugePages in the mapping that holds `p` (/proc/self/smaps), -1 if not found.
long huge_kb_at(const void* p) {
  std::ifstream in("/proc/self/smaps");
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    unsigned long lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = a >= lo && a < hi;
      continue;
    }
    if (inside && line.rfind("AnonHugePages:", 0) == 0) return std::stol(line.substr(14));
  }
  return -1;
}

// Where the kernel offers THP on request, a reserved array advised before it is written is
// backed by huge pages (without the advice, "madvise" mode gives none).
TEST(HugePages, ReservedArrayAdvisedBeforeWritingGetsHugePages) {
  const std::string mode = read_file("/sys/kernel/mm/transparent_hugepage/enabled");
  if (mode.find("[never]") != std::string::npos || mode.empty())
    GTEST_SKIP() << "transparent huge pages off on this machine";
  std::vector<std::uint64_t> v;
  v.reserve(std::size_t{8} << 20);  // 64 MiB
  advise_huge_pages(v);
  v.assign(v.capacity(), 1);
  const long kb = huge_kb_at(v.data() + v.size() / 2);
  ASSERT_GE(kb, 0) << "mapping not found in /proc/self/smaps";
  // The kernel may fall back to small pages when memory is fragmented: ask for a quarter.
  EXPECT_GE(kb, 16 * 1024) << "AnonHugePages " << kb << " kB";
}
#endif

}  // namespace
}  // namespace amesh
