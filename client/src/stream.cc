// The two halves of the Adapt streaming protocol: chunking a Job into AdaptRequest messages and
// reassembling AdaptEvent messages into an AdaptOutput.
#include <algorithm>
#include <cstdint>
#include <string>
#include <unordered_map>

#include "amesh/client/job.h"

namespace amesh::client {
namespace {

// Upper bounds of the encoded size of one packed value (varints: uint32 5, negative int32 10).
constexpr std::size_t kDoubleBytes = 8, kUint32Bytes = 5, kInt32Bytes = 10;
constexpr std::size_t kMinChunk = 1024, kMaxChunk = 3 * 1024 * 1024;

// Sends `values` (arity values per element) and `refs` (one per element) in slices of `step`
// elements; fill(request, values range, refs range) builds one message.
template <typename V, typename R, typename Fill, typename Sink>
bool send_chunked(const std::vector<V>& values, std::size_t arity, const std::vector<R>& refs,
                  std::size_t step, Fill fill, const Sink& sink) {
  const std::size_t n = (values.size() + arity - 1) / arity;
  const std::size_t n_all = std::max(n, refs.size());
  v1::AdaptRequest req;
  for (std::size_t i = 0; i < n_all; i += step) {
    const std::size_t end = std::min(n_all, i + step);
    const bool last = end == n_all;
    const std::size_t v0 = std::min(values.size(), i * arity);
    const std::size_t v1 = last ? values.size() : std::min(values.size(), end * arity);
    const std::size_t r0 = std::min(refs.size(), i);
    const std::size_t r1 = last ? refs.size() : std::min(refs.size(), end);
    req.Clear();
    fill(req, values.begin() + static_cast<std::ptrdiff_t>(v0),
         values.begin() + static_cast<std::ptrdiff_t>(v1),
         refs.begin() + static_cast<std::ptrdiff_t>(r0),
         refs.begin() + static_cast<std::ptrdiff_t>(r1));
    if (!sink(req)) return false;
  }
  return true;
}

std::size_t step_for(std::size_t budget, std::size_t bytes_per_element) {
  return std::max<std::size_t>(1, budget / bytes_per_element);
}

Error data_loss(const std::string& what) {
  return Error(grpc::StatusCode::DATA_LOSS, "inconsistent answer from the server: " + what);
}

}  // namespace

void set_transfer(Job& job, const std::vector<std::string>& names, v1::TransferMode mode) {
  job.header.clear_transfer_fields();
  for (const std::string& n : names) job.header.add_transfer_fields(n);
  job.header.set_transfer_mode(mode);
}

void set_metric_from_fields(Job& job, const std::vector<v1::FieldMetric>& fields, double gradation,
                            double complexity) {
  v1::FieldsMetric* fs = job.header.mutable_metric()->mutable_from_fields();
  fs->Clear();
  for (const v1::FieldMetric& f : fields) *fs->add_fields() = f;
  fs->set_gradation(gradation);
  fs->set_complexity(complexity);
}

bool for_each_request(const Job& job, const std::function<bool(const v1::AdaptRequest&)>& sink) {
  const MeshData& m = job.mesh;
  v1::AdaptRequest req;
  v1::AdaptHeader* h = req.mutable_header();
  *h = job.header;
  h->set_num_vertices(m.num_vertices());
  h->set_num_triangles(m.num_triangles());
  h->set_num_boundary_edges(m.num_boundary_edges());
  h->set_num_corners(m.corners.size());
  h->clear_field_names();
  for (const Field& f : job.fields) h->add_field_names(f.name);
  if (!sink(req)) return false;

  const std::size_t budget = std::clamp(job.upload_chunk_bytes, kMinChunk, kMaxChunk);
  const std::vector<std::int32_t> no_refs;
  using DIt = std::vector<double>::const_iterator;
  using UIt = std::vector<std::uint32_t>::const_iterator;
  using RIt = std::vector<std::int32_t>::const_iterator;

  const std::size_t vstep =
      step_for(budget, 2 * kDoubleBytes + (m.vertex_refs.empty() ? 0 : kInt32Bytes));
  if (!send_chunked(
          m.xy, 2, m.vertex_refs, vstep,
          [](v1::AdaptRequest& r, DIt a, DIt b, RIt ra, RIt rb) {
            auto* c = r.mutable_vertices();
            c->mutable_xy()->Add(a, b);
            c->mutable_refs()->Add(ra, rb);
          },
          sink))
    return false;
  const std::size_t tstep =
      step_for(budget, 3 * kUint32Bytes + (m.triangle_refs.empty() ? 0 : kInt32Bytes));
  if (!send_chunked(
          m.triangles, 3, m.triangle_refs, tstep,
          [](v1::AdaptRequest& r, UIt a, UIt b, RIt ra, RIt rb) {
            auto* c = r.mutable_triangles();
            c->mutable_vertices()->Add(a, b);
            c->mutable_refs()->Add(ra, rb);
          },
          sink))
    return false;
  const std::size_t estep =
      step_for(budget, 2 * kUint32Bytes + (m.boundary_edge_refs.empty() ? 0 : kInt32Bytes));
  if (!send_chunked(
          m.boundary_edges, 2, m.boundary_edge_refs, estep,
          [](v1::AdaptRequest& r, UIt a, UIt b, RIt ra, RIt rb) {
            auto* c = r.mutable_boundary_edges();
            c->mutable_vertices()->Add(a, b);
            c->mutable_refs()->Add(ra, rb);
          },
          sink))
    return false;
  if (!send_chunked(
          m.corners, 1, no_refs, step_for(budget, kUint32Bytes),
          [](v1::AdaptRequest& r, UIt a, UIt b, RIt, RIt) {
            r.mutable_corners()->mutable_vertices()->Add(a, b);
          },
          sink))
    return false;
  if (!send_chunked(
          job.metric, 3, no_refs, step_for(budget, 3 * kDoubleBytes),
          [](v1::AdaptRequest& r, DIt a, DIt b, RIt, RIt) {
            r.mutable_metric()->mutable_m()->Add(a, b);
          },
          sink))
    return false;
  for (const Field& f : job.fields) {
    const std::size_t fstep = step_for(
        budget > f.name.size() + 16 ? budget - f.name.size() - 16 : kMinChunk, kDoubleBytes);
    if (!send_chunked(
            f.values, 1, no_refs, fstep,
            [&f](v1::AdaptRequest& r, DIt a, DIt b, RIt, RIt) {
              auto* c = r.mutable_field();
              c->set_name(f.name);
              c->mutable_values()->Add(a, b);
            },
            sink))
      return false;
  }
  return true;
}

Result<bool> ResultAssembler::add(const v1::AdaptEvent& event) {
  if (have_report_) return data_loss("an event after the quality report");
  switch (event.event_case()) {
    case v1::AdaptEvent::kProgress:
      if (progress_) progress_(event.progress());
      return true;
    case v1::AdaptEvent::kResult: {
      if (have_header_) return data_loss("a second result header");
      have_header_ = true;
      header_ = event.result();
      out_.request_id = header_.request_id();
      out_.warnings.assign(header_.warnings().begin(), header_.warnings().end());
      for (const std::string& name : header_.field_names()) out_.fields.push_back({name, {}});
      // Reserve what was announced, within reason (a wrong header must not allocate terabytes).
      constexpr std::uint64_t kReserveCap = 1ull << 26;
      if (header_.num_vertices() < kReserveCap) out_.mesh.xy.reserve(2 * header_.num_vertices());
      if (header_.num_triangles() < kReserveCap)
        out_.mesh.triangles.reserve(3 * header_.num_triangles());
      return true;
    }
    case v1::AdaptEvent::kMesh: {
      if (!have_header_) return data_loss("a mesh chunk before the result header");
      const v1::MeshChunk& c = event.mesh();
      MeshData& m = out_.mesh;
      m.xy.insert(m.xy.end(), c.xy().begin(), c.xy().end());
      m.vertex_refs.insert(m.vertex_refs.end(), c.vertex_refs().begin(), c.vertex_refs().end());
      m.triangles.insert(m.triangles.end(), c.triangles().begin(), c.triangles().end());
      m.triangle_refs.insert(m.triangle_refs.end(), c.triangle_refs().begin(),
                             c.triangle_refs().end());
      m.quads.insert(m.quads.end(), c.quads().begin(), c.quads().end());
      m.quad_refs.insert(m.quad_refs.end(), c.quad_refs().begin(), c.quad_refs().end());
      m.boundary_edges.insert(m.boundary_edges.end(), c.boundary_edges().begin(),
                              c.boundary_edges().end());
      m.boundary_edge_refs.insert(m.boundary_edge_refs.end(), c.boundary_edge_refs().begin(),
                                  c.boundary_edge_refs().end());
      m.corners.insert(m.corners.end(), c.corners().begin(), c.corners().end());
      if (m.xy.size() > 2 * header_.num_vertices())
        return data_loss("more vertices than announced");
      if (m.triangles.size() > 3 * header_.num_triangles())
        return data_loss("more triangles than announced");
      return true;
    }
    case v1::AdaptEvent::kField: {
      if (!have_header_) return data_loss("a field chunk before the result header");
      for (Field& f : out_.fields) {
        if (f.name == event.field().name()) {
          f.values.insert(f.values.end(), event.field().values().begin(),
                          event.field().values().end());
          if (f.values.size() > header_.num_vertices())
            return data_loss("field '" + f.name + "' longer than the vertex count");
          return true;
        }
      }
      return data_loss("a chunk of field '" + event.field().name() + "' that was not announced");
    }
    case v1::AdaptEvent::kReport:
      have_report_ = true;
      out_.report = event.report();
      return true;
    default:
      return data_loss("an empty or unknown event");
  }
}

Result<AdaptOutput> ResultAssembler::finish() {
  if (!have_header_) return data_loss("the stream ended before the result header");
  if (!have_report_) return data_loss("the stream ended before the quality report");
  const MeshData& m = out_.mesh;
  auto check = [](std::size_t got, std::uint64_t want, const char* what) -> std::string {
    if (got == want) return {};
    return std::string(what) + ": received " + std::to_string(got) + " values, announced " +
           std::to_string(want);
  };
  auto check_refs = [](std::size_t got, std::uint64_t n, const char* what) -> std::string {
    if (got == 0 || got == n) return {};
    return std::string(what) + ": " + std::to_string(got) + " refs for " + std::to_string(n) +
           " elements";
  };
  const std::uint64_t nv = header_.num_vertices(), nt = header_.num_triangles(),
                      nq = header_.num_quads(), ne = header_.num_boundary_edges();
  for (const std::string& problem :
       {check(m.xy.size(), 2 * nv, "vertices"), check(m.triangles.size(), 3 * nt, "triangles"),
        check(m.quads.size(), 4 * nq, "quads"),
        check(m.boundary_edges.size(), 2 * ne, "boundary edges"),
        check(m.corners.size(), header_.num_corners(), "corners"),
        check_refs(m.vertex_refs.size(), nv, "vertex refs"),
        check_refs(m.triangle_refs.size(), nt, "triangle refs"),
        check_refs(m.quad_refs.size(), nq, "quad refs"),
        check_refs(m.boundary_edge_refs.size(), ne, "boundary edge refs")}) {
    if (!problem.empty()) return data_loss(problem);
  }
  for (const Field& f : out_.fields) {
    if (f.values.size() != nv)
      return data_loss("field '" + f.name + "': " + std::to_string(f.values.size()) +
                       " values for " + std::to_string(nv) + " vertices");
  }
  return std::move(out_);
}

}  // namespace amesh::client
