// libFuzzer harness: Medit meshes from arbitrary bytes, ASCII (.mesh) or binary (.meshb) by the
// input's first word (libMeshb files start with the int 1), through the public in-memory
// reader. Whatever it accepts must pass the mesh invariants.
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
  auto r = amesh::io::read_mesh_with_fields_from_memory(bytes, binary ? "in.meshb" : "in.mesh");
  if (r) {
    amesh::fuzz::check_mesh(r->mesh);
    if (!r->fields.empty()) amesh::fuzz::fail("a Medit mesh came with fields");
  }
  return 0;
}
