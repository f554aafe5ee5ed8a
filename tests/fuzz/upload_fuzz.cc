// libFuzzer harness: UploadAssembler on an arbitrary sequence of AdaptRequest messages. The
// input is a list of records, each a 2-byte little-endian length and that many bytes of one
// serialized AdaptRequest (a record that does not parse is skipped, as gRPC would refuse it);
// every message goes to add() until one fails, then finish(). It must never crash, and the
// upload must never hold more memory than the Limits allow for what was announced and sent.
// Seeds: tests/fuzz/make_upload_corpus.sh.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include <google/protobuf/stubs/logging.h>

#include "amesh/server/upload.h"
#include "amesh/v1/mesh_adapter.pb.h"

namespace {

// Small limits, so that the fuzzer reaches every one of them with small inputs.
amesh::server::Limits fuzz_limits() {
  amesh::server::Limits l;
  l.max_vertices = 2000;
  l.max_request_bytes = 64u << 10;
  l.max_message_bytes = 16u << 10;
  l.max_fields = 8;
  return l;
}

template <typename V>
std::size_t held(const V& v) {
  return v.capacity() * sizeof(typename V::value_type);
}

std::size_t held_bytes(const amesh::server::Upload& u) {
  std::size_t n = held(u.xy) + held(u.vertex_refs) + held(u.triangles) + held(u.triangle_refs) +
                  held(u.boundary_edges) + held(u.boundary_edge_refs) + held(u.corners) +
                  held(u.metric);
  for (const auto& f : u.fields) n += held(f);
  return n;
}

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "upload invariant broken: %s\n", what);
  std::abort();
}

// What an accepted upload promises the pipeline.
void check_accepted(const amesh::server::Upload& u) {
  const std::uint64_t nv = u.num_vertices();
  if (nv != u.header.num_vertices() || nv == 0) fail("vertex count");
  for (std::uint32_t v : u.triangles)
    if (v >= nv) fail("triangle index out of range");
  for (std::uint32_t v : u.boundary_edges)
    if (v >= nv) fail("edge index out of range");
  for (std::uint32_t v : u.corners)
    if (v >= nv) fail("corner out of range");
  if (u.triangles.size() % 3 != 0 || u.boundary_edges.size() % 2 != 0) fail("partial element");
  if (!u.vertex_refs.empty() && u.vertex_refs.size() != nv) fail("vertex refs");
  if (!u.triangle_refs.empty() && 3 * u.triangle_refs.size() != u.triangles.size())
    fail("triangle refs");
  if (!u.boundary_edge_refs.empty() && 2 * u.boundary_edge_refs.size() != u.boundary_edges.size())
    fail("edge refs");
  if (u.fields.size() != static_cast<std::size_t>(u.header.field_names_size())) fail("field count");
  for (const auto& f : u.fields)
    if (f.size() != nv) fail("field length");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // A string field that is not UTF-8 is refused as gRPC refuses it; no log line each time.
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const amesh::server::Limits limits = fuzz_limits();
  amesh::server::UploadAssembler a(limits);
  // Packed varints of 1 byte become 4-byte indices, and vectors grow by doubling.
  const std::size_t budget = 8 * static_cast<std::size_t>(limits.max_request_bytes) + 4096;
  bool ok = true;
  std::size_t at = 0;
  while (ok && at + 2 <= size) {
    std::size_t len = data[at] | (static_cast<std::size_t>(data[at + 1]) << 8);
    at += 2;
    if (len > size - at) len = size - at;
    amesh::v1::AdaptRequest msg;
    const bool parsed = msg.ParseFromArray(data + at, static_cast<int>(len));
    at += len;
    if (!parsed) continue;
    ok = a.add(msg).ok();
    if (held_bytes(a.upload()) > budget) fail("upload holds more than the limits allow");
  }
  if (ok && a.finish().ok()) check_accepted(a.upload());
  amesh::server::Upload up = a.take();
  return 0;
}
