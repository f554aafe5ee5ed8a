// libFuzzer harness: Medit solution files from arbitrary bytes, ASCII (.sol) or binary (.solb)
// by the input's first word, through the public in-memory reader. Whatever it accepts must have
// num_components(type) finite values per vertex in every field.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "amesh/io/io.h"
#include "mesh_invariants.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  std::int32_t first = 0;
  if (size >= sizeof first) std::memcpy(&first, data, sizeof first);
  const bool binary = first == 1 || first == 0x01000000;  // either byte order
  auto r = amesh::io::read_sol_from_memory(bytes, binary ? "in.solb" : "in.sol");
  if (r) {
    if (r->num_vertices < 0) amesh::fuzz::fail("negative vertex count");
    amesh::fuzz::check_fields(r->fields, static_cast<std::size_t>(r->num_vertices));
  }
  return 0;
}
