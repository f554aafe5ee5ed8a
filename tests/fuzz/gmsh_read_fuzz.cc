// libFuzzer harness: Gmsh 4.1 ASCII meshes with their NodeData from arbitrary bytes, through
// the public in-memory reader. Whatever it accepts must pass the mesh and field invariants.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "amesh/io/io.h"
#include "mesh_invariants.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  auto r = amesh::io::read_mesh_with_fields_from_memory(bytes, "in.msh");
  if (r) {
    amesh::fuzz::check_mesh(r->mesh);
    amesh::fuzz::check_fields(r->fields, r->mesh.xy.size());
  }
  return 0;
}
