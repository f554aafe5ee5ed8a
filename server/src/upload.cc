// UploadAssembler: wire-level checks of an Adapt upload (no geometry here).
#include "amesh/server/upload.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "amesh/metric/metric2.h"
#include "amesh/server/grpc_status.h"

namespace amesh::server {
namespace {

const char* payload_name(v1::AdaptRequest::PayloadCase c) {
  switch (c) {
    case v1::AdaptRequest::kHeader:
      return "header";
    case v1::AdaptRequest::kVertices:
      return "vertices";
    case v1::AdaptRequest::kTriangles:
      return "triangles";
    case v1::AdaptRequest::kBoundaryEdges:
      return "boundary_edges";
    case v1::AdaptRequest::kCorners:
      return "corners";
    case v1::AdaptRequest::kMetric:
      return "metric";
    case v1::AdaptRequest::kField:
      return "field";
    default:
      return "nothing";
  }
}

bool finite_nonneg(double v) { return std::isfinite(v) && v >= 0.0; }

// Bounds on the sent coordinates (their squares must stay finite; a domain must span enough
// doubles for the sizes a metric can ask of it).
constexpr double kMaxCoordinate = 1e100;
constexpr double kMinRelativeSpan = 1e-9;

// Refs of one chunk: none in every chunk, or one per element in every chunk.
template <typename Refs>
grpc::Status check_refs(const char* array, std::uint64_t elements, const Refs& refs,
                        bool& seen_with, bool& seen_without, std::uint64_t message) {
  if (elements == 0 && refs.empty()) return grpc::Status::OK;
  if (!refs.empty() && static_cast<std::uint64_t>(refs.size()) != elements)
    return bad_request(std::string(array) + ".refs",
                       fmt::format("{} refs for {} elements in the chunk of message {} (send none "
                                   "or one per element)",
                                   refs.size(), elements, message));
  if (refs.empty()) {
    if (seen_with)
      return bad_request(
          std::string(array) + ".refs",
          fmt::format("chunk of message {} has no refs but earlier chunks had", message));
    seen_without = true;
  } else {
    if (seen_without)
      return bad_request(
          std::string(array) + ".refs",
          fmt::format("chunk of message {} has refs but earlier chunks had none", message));
    seen_with = true;
  }
  return grpc::Status::OK;
}

// The options of one field's metric (FieldMetric at `path`), against the declared names.
grpc::Status check_field_metric(const v1::FieldMetric& f, const std::string& path,
                                const std::set<std::string>& names) {
  if (!names.count(f.field()))
    return bad_request(path + ".field",
                       fmt::format("'{}' is not one of header.field_names", f.field()));
  if (std::isnan(f.norm()) || f.norm() < 0)
    return bad_request(path + ".norm", fmt::format("norm p = {} (must be > 0, or +inf)", f.norm()));
  if (!finite_nonneg(f.complexity()))
    return bad_request(path + ".complexity",
                       fmt::format("complexity {} (must be finite and > 0)", f.complexity()));
  if (!finite_nonneg(f.hmin()) || !finite_nonneg(f.hmax()))
    return bad_request(path + ".hmin", fmt::format("hmin {} / hmax {} must be finite and >= 0",
                                                   f.hmin(), f.hmax()));
  if (f.hmin() > 0 && f.hmax() > 0 && f.hmin() > f.hmax())
    return bad_request(path + ".hmin", fmt::format("hmin {} > hmax {}", f.hmin(), f.hmax()));
  if (!finite_nonneg(f.max_anisotropy()) || (f.max_anisotropy() > 0 && f.max_anisotropy() < 1))
    return bad_request(path + ".max_anisotropy",
                       fmt::format("{} (must be 0 or >= 1)", f.max_anisotropy()));
  if (!finite_nonneg(f.gradation()) || (f.gradation() > 0 && f.gradation() <= 1))
    return bad_request(path + ".gradation",
                       fmt::format("{} (must be 0 = off, or a ratio > 1)", f.gradation()));
  return grpc::Status::OK;
}

template <typename T, typename Src>
void append(std::vector<T>& dst, const Src& src) {
  dst.insert(dst.end(), src.begin(), src.end());
}

}  // namespace

int UploadAssembler::field_index(const std::string& name) const {
  for (int i = 0; i < up_.header.field_names_size(); ++i)
    if (up_.header.field_names(i) == name) return i;
  return -1;
}

grpc::Status UploadAssembler::add_header(const v1::AdaptHeader& h) {
  const std::uint64_t nv = h.num_vertices(), nt = h.num_triangles(), ne = h.num_boundary_edges(),
                      nc = h.num_corners();
  if (nv > limits_.max_vertices)
    return quota_failure("max_vertices",
                         fmt::format("header.num_vertices: {} vertices is over the server limit "
                                     "of {} (--max-vertices)",
                                     nv, limits_.max_vertices));
  constexpr std::uint64_t kIndexMax = std::numeric_limits<std::int32_t>::max();
  if (nv > kIndexMax || nt > kIndexMax || ne > kIndexMax || nc > kIndexMax)
    return quota_failure("max_vertices", "header: more than 2^31 - 1 elements");
  // Everything announced must fit in the request budget (checked again as bytes arrive).
  const std::uint64_t per_vertex_fields =
      static_cast<std::uint64_t>(h.field_names_size()) + (h.metric().has_per_vertex() ? 3u : 0u);
  const long double announced = 16.0L * nv + 12.0L * nt + 8.0L * ne + 4.0L * nc +
                                8.0L * static_cast<long double>(per_vertex_fields) * nv;
  if (announced > static_cast<long double>(limits_.max_request_bytes))
    return quota_failure(
        "max_request_bytes",
        fmt::format("header: the announced arrays need {:.1f} MiB, over the server limit of "
                    "{:.1f} MiB per request (--max-request-mb)",
                    static_cast<double>(announced) / 1048576.0,
                    static_cast<double>(limits_.max_request_bytes) / 1048576.0));
  if (nv == 0) return bad_request("header.num_vertices", "no vertices announced (0)");

  // Fields.
  if (static_cast<std::uint32_t>(h.field_names_size()) > limits_.max_fields)
    return bad_request("header.field_names", fmt::format("{} fields, at most {}",
                                                         h.field_names_size(), limits_.max_fields));
  std::set<std::string> names;
  for (int i = 0; i < h.field_names_size(); ++i) {
    const std::string& n = h.field_names(i);
    const std::string where = fmt::format("header.field_names[{}]", i);
    if (n.empty()) return bad_request(where, "empty field name");
    if (n.size() > 256) return bad_request(where, "field name longer than 256 characters");
    if (!names.insert(n).second) return bad_request(where, fmt::format("duplicate name '{}'", n));
  }
  std::set<std::string> transfer;
  for (int i = 0; i < h.transfer_fields_size(); ++i) {
    const std::string& n = h.transfer_fields(i);
    const std::string where = fmt::format("header.transfer_fields[{}]", i);
    if (!names.count(n))
      return bad_request(where, fmt::format("'{}' is not one of header.field_names", n));
    if (!transfer.insert(n).second) return bad_request(where, fmt::format("'{}' listed twice", n));
  }
  if (!v1::TransferMode_IsValid(h.transfer_mode()))
    return bad_request("header.transfer_mode", fmt::format("unknown transfer mode {}",
                                                           static_cast<int>(h.transfer_mode())));
  if (h.transfer_fields_size() > 0 && nt == 0)
    return bad_request("header.transfer_fields",
                       "fields are interpolated on the sent triangles, but header.num_triangles "
                       "is 0");

  // Metric source.
  const v1::MetricSource& ms = h.metric();
  if (!v1::MetricInterpolation_IsValid(ms.interpolation()))
    return bad_request(
        "header.metric.interpolation",
        fmt::format("unknown metric interpolation {}", static_cast<int>(ms.interpolation())));
  if (ms.has_sample_gradation() && (!finite_nonneg(ms.sample_gradation()) ||
                                    (ms.sample_gradation() > 0 && ms.sample_gradation() <= 1)))
    return bad_request("header.metric.sample_gradation",
                       fmt::format("{} (must be 0 = off, or a ratio > 1)", ms.sample_gradation()));
  switch (ms.source_case()) {
    case v1::MetricSource::kAnalytic:
      if (ms.analytic().name().empty())
        return bad_request("header.metric.analytic.name", "empty analytic metric name");
      for (const auto& [k, v] : ms.analytic().params())
        if (!std::isfinite(v))
          return bad_request(fmt::format("header.metric.analytic.params[{}]", k),
                             "value is not finite");
      break;
    case v1::MetricSource::kPerVertex:
      if (nt == 0)
        return bad_request("header.num_triangles",
                           "a per-vertex metric is interpolated on the sent triangles, but none "
                           "are announced (0)");
      break;
    case v1::MetricSource::kFromField:
      AMESH_GRPC_RETURN_IF_ERROR(
          check_field_metric(ms.from_field(), "header.metric.from_field", names));
      if (nt == 0)
        return bad_request("header.num_triangles",
                           "a metric from a field needs the sent triangles, but none are "
                           "announced (0)");
      break;
    case v1::MetricSource::kFromFields: {
      const v1::FieldsMetric& fs = ms.from_fields();
      if (fs.fields_size() == 0)
        return bad_request("header.metric.from_fields.fields",
                           "no field: list at least one FieldMetric");
      std::set<std::string> used;
      for (int i = 0; i < fs.fields_size(); ++i) {
        const std::string path = fmt::format("header.metric.from_fields.fields[{}]", i);
        AMESH_GRPC_RETURN_IF_ERROR(check_field_metric(fs.fields(i), path, names));
        if (!used.insert(fs.fields(i).field()).second)
          return bad_request(path + ".field",
                             fmt::format("'{}' listed twice", fs.fields(i).field()));
      }
      if (!finite_nonneg(fs.complexity()))
        return bad_request("header.metric.from_fields.complexity",
                           fmt::format("complexity {} (must be finite and >= 0; 0 = the "
                                       "fields' own)",
                                       fs.complexity()));
      if (!finite_nonneg(fs.gradation()) || (fs.gradation() > 0 && fs.gradation() <= 1))
        return bad_request("header.metric.from_fields.gradation",
                           fmt::format("{} (must be 0 = off, or a ratio > 1)", fs.gradation()));
      if (nt == 0)
        return bad_request("header.num_triangles",
                           "a metric from fields needs the sent triangles, but none are "
                           "announced (0)");
      break;
    }
    default:
      return bad_request("header.metric",
                         "no metric source: set analytic, per_vertex, from_field or from_fields");
  }

  // Options.
  const v1::AdaptOptions& o = h.options();
  if (!v1::Placement_IsValid(o.placement()))
    return bad_request("header.options.placement",
                       fmt::format("unknown placement {}", static_cast<int>(o.placement())));
  if (!finite_nonneg(o.gradation()) || (o.gradation() > 0 && o.gradation() < 1))
    return bad_request("header.options.gradation",
                       fmt::format("{} (must be 0 = off, or >= 1)", o.gradation()));
  if (!finite_nonneg(o.hmin()))
    return bad_request("header.options.hmin", fmt::format("{} (must be finite, >= 0)", o.hmin()));
  if (!finite_nonneg(o.hmax()))
    return bad_request("header.options.hmax", fmt::format("{} (must be finite, >= 0)", o.hmax()));
  if (o.hmin() > 0 && o.hmax() > 0 && o.hmin() > o.hmax())
    return bad_request("header.options.hmin", fmt::format("hmin {} > hmax {}", o.hmin(), o.hmax()));
  if (!std::isfinite(o.corner_angle_deg()) || o.corner_angle_deg() < 0 ||
      o.corner_angle_deg() >= 180)
    return bad_request("header.options.corner_angle_deg",
                       fmt::format("{} (must be in [0, 180))", o.corner_angle_deg()));
  if (o.has_equilateral_below() &&
      (!std::isfinite(o.equilateral_below()) || o.equilateral_below() < 0))
    return bad_request(
        "header.options.equilateral_below",
        fmt::format("{} (must be 0 = off, or an anisotropy ratio)", o.equilateral_below()));
  if (o.has_hausd() && !std::isfinite(o.hausd()))
    return bad_request("header.options.hausd",
                       fmt::format("{} (must be finite: < 0 automatic, 0 off)", o.hausd()));
  if (o.has_ridge_angle_deg() &&
      (!std::isfinite(o.ridge_angle_deg()) || o.ridge_angle_deg() < 0 || o.ridge_angle_deg() > 180))
    return bad_request("header.options.ridge_angle_deg",
                       fmt::format("{} (must be in [0, 180])", o.ridge_angle_deg()));
  if (h.request_id().size() > 128)
    return bad_request("header.request_id", "longer than 128 characters");
  for (char c : h.request_id())
    if (c < 0x21 || c > 0x7e)
      return bad_request("header.request_id", "only printable ASCII without spaces is allowed");

  up_.header = h;
  up_.output_chunk_bytes =
      h.output_chunk_bytes() == 0 ? limits_.default_output_chunk_bytes : h.output_chunk_bytes();
  if (up_.output_chunk_bytes < limits_.min_output_chunk_bytes)
    up_.output_chunk_bytes = limits_.min_output_chunk_bytes;
  if (up_.output_chunk_bytes > limits_.max_output_chunk_bytes)
    up_.output_chunk_bytes = limits_.max_output_chunk_bytes;
  up_.fields.resize(static_cast<std::size_t>(h.field_names_size()));
  // Reserve what was announced, up to 1M elements: a header alone must not pin much memory
  // (beyond that the arrays grow as the data actually arrives).
  constexpr std::uint64_t kReserveMax = 1u << 20;
  up_.xy.reserve(2 * std::min(nv, kReserveMax));
  up_.triangles.reserve(3 * std::min(nt, kReserveMax));
  up_.boundary_edges.reserve(2 * std::min(ne, kReserveMax));
  if (ms.has_per_vertex()) up_.metric.reserve(3 * std::min(nv, kReserveMax));
  return grpc::Status::OK;
}

grpc::Status UploadAssembler::add(const v1::AdaptRequest& m) {
  ++up_.messages;
  up_.bytes += m.ByteSizeLong();
  if (up_.bytes > limits_.max_request_bytes)
    return quota_failure(
        "max_request_bytes",
        fmt::format("the upload exceeds the server limit of {:.1f} MiB per "
                    "request at message {} (--max-request-mb)",
                    static_cast<double>(limits_.max_request_bytes) / 1048576.0, up_.messages));
  const auto kind = m.payload_case();
  if (kind == v1::AdaptRequest::PAYLOAD_NOT_SET)
    return bad_request("payload", fmt::format("message {} carries nothing", up_.messages));
  if (kind == v1::AdaptRequest::kHeader) {
    if (have_header_)
      return bad_request(
          "header", fmt::format("a second header at message {}; send exactly one", up_.messages));
    have_header_ = true;
    return add_header(m.header());
  }
  if (!have_header_)
    return bad_request(
        "header", fmt::format("the first message must be the header, got {}", payload_name(kind)));
  const v1::AdaptHeader& h = up_.header;
  const std::uint64_t msg = up_.messages;
  switch (kind) {
    case v1::AdaptRequest::kVertices: {
      const auto& c = m.vertices();
      if (c.xy_size() % 2 != 0)
        return bad_request("vertices.xy",
                           fmt::format("odd number of coordinates ({}) in the chunk of message "
                                       "{}: each chunk holds whole vertices (x, y)",
                                       c.xy_size(), msg));
      AMESH_GRPC_RETURN_IF_ERROR(check_refs("vertices", c.xy_size() / 2, c.refs(),
                                            vertex_refs_seen_, vertex_norefs_, msg));
      if ((up_.xy.size() + c.xy_size()) / 2 > h.num_vertices())
        return bad_request("vertices", fmt::format("more vertices than header.num_vertices = {} "
                                                   "(message {})",
                                                   h.num_vertices(), msg));
      append(up_.xy, c.xy());
      append(up_.vertex_refs, c.refs());
      return grpc::Status::OK;
    }
    case v1::AdaptRequest::kTriangles: {
      const auto& c = m.triangles();
      if (c.vertices_size() % 3 != 0)
        return bad_request("triangles.vertices",
                           fmt::format("{} indices in the chunk of message {}: each chunk holds "
                                       "whole triangles (3 indices)",
                                       c.vertices_size(), msg));
      AMESH_GRPC_RETURN_IF_ERROR(check_refs("triangles", c.vertices_size() / 3, c.refs(),
                                            triangle_refs_seen_, triangle_norefs_, msg));
      if ((up_.triangles.size() + c.vertices_size()) / 3 > h.num_triangles())
        return bad_request("triangles",
                           fmt::format("more triangles than header.num_triangles = {} (message "
                                       "{})",
                                       h.num_triangles(), msg));
      append(up_.triangles, c.vertices());
      append(up_.triangle_refs, c.refs());
      return grpc::Status::OK;
    }
    case v1::AdaptRequest::kBoundaryEdges: {
      const auto& c = m.boundary_edges();
      if (c.vertices_size() % 2 != 0)
        return bad_request("boundary_edges.vertices",
                           fmt::format("{} indices in the chunk of message {}: each chunk holds "
                                       "whole edges (2 indices)",
                                       c.vertices_size(), msg));
      AMESH_GRPC_RETURN_IF_ERROR(check_refs("boundary_edges", c.vertices_size() / 2, c.refs(),
                                            edge_refs_seen_, edge_norefs_, msg));
      if ((up_.boundary_edges.size() + c.vertices_size()) / 2 > h.num_boundary_edges())
        return bad_request("boundary_edges",
                           fmt::format("more edges than header.num_boundary_edges = {} (message "
                                       "{})",
                                       h.num_boundary_edges(), msg));
      append(up_.boundary_edges, c.vertices());
      append(up_.boundary_edge_refs, c.refs());
      return grpc::Status::OK;
    }
    case v1::AdaptRequest::kCorners: {
      const auto& c = m.corners();
      if (up_.corners.size() + c.vertices_size() > h.num_corners())
        return bad_request("corners", fmt::format("more corners than header.num_corners = {} "
                                                  "(message {})",
                                                  h.num_corners(), msg));
      append(up_.corners, c.vertices());
      return grpc::Status::OK;
    }
    case v1::AdaptRequest::kMetric: {
      const auto& c = m.metric();
      if (!h.metric().has_per_vertex())
        return bad_request("metric", fmt::format("tensors sent (message {}) but header.metric is "
                                                 "not per_vertex",
                                                 msg));
      if (c.m_size() % 3 != 0)
        return bad_request("metric.m",
                           fmt::format("{} values in the chunk of message {}: each chunk holds "
                                       "whole tensors (m11 m12 m22)",
                                       c.m_size(), msg));
      if ((up_.metric.size() + c.m_size()) / 3 > h.num_vertices())
        return bad_request("metric", fmt::format("more tensors than header.num_vertices = {} "
                                                 "(message {})",
                                                 h.num_vertices(), msg));
      append(up_.metric, c.m());
      return grpc::Status::OK;
    }
    case v1::AdaptRequest::kField: {
      const auto& c = m.field();
      const int i = field_index(c.name());
      if (i < 0)
        return bad_request("field.name", fmt::format("'{}' (message {}) is not one of "
                                                     "header.field_names",
                                                     c.name(), msg));
      auto& dst = up_.fields[static_cast<std::size_t>(i)];
      if (dst.size() + c.values_size() > h.num_vertices())
        return bad_request(fmt::format("fields['{}']", c.name()),
                           fmt::format("more values than header.num_vertices = {} (message {})",
                                       h.num_vertices(), msg));
      append(dst, c.values());
      return grpc::Status::OK;
    }
    default:
      return bad_request("payload", fmt::format("message {}: unknown payload", msg));
  }
}

grpc::Status UploadAssembler::finish() {
  if (!have_header_)
    return bad_request(
        "header",
        "no header received (the request stream was empty, or its first message did not "
        "parse as an AdaptRequest)");
  const v1::AdaptHeader& h = up_.header;
  const std::uint64_t nv = h.num_vertices();
  auto count = [](const char* what, std::uint64_t got, std::uint64_t want, const char* hname) {
    return bad_request(what, fmt::format("received {} but header.{} = {}", got, hname, want));
  };
  if (up_.xy.size() / 2 != nv) return count("vertices", up_.xy.size() / 2, nv, "num_vertices");
  if (up_.triangles.size() / 3 != h.num_triangles())
    return count("triangles", up_.triangles.size() / 3, h.num_triangles(), "num_triangles");
  if (up_.boundary_edges.size() / 2 != h.num_boundary_edges())
    return count("boundary_edges", up_.boundary_edges.size() / 2, h.num_boundary_edges(),
                 "num_boundary_edges");
  if (up_.corners.size() != h.num_corners())
    return count("corners", up_.corners.size(), h.num_corners(), "num_corners");
  if (h.metric().has_per_vertex() && up_.metric.size() != 3 * nv)
    return bad_request(
        "metric", fmt::format("received {} tensors for {} vertices", up_.metric.size() / 3, nv));
  for (std::size_t i = 0; i < up_.fields.size(); ++i)
    if (up_.fields[i].size() != nv)
      return bad_request(
          fmt::format("fields['{}']", h.field_names(static_cast<int>(i))),
          fmt::format("received {} values for {} vertices", up_.fields[i].size(), nv));

  // Content.
  for (std::size_t k = 0; k < up_.xy.size(); ++k) {
    if (!std::isfinite(up_.xy[k]))
      return bad_request(
          fmt::format("vertices.xy[{}]", k),
          fmt::format("coordinate is {} (vertex {}, {})",
                      std::isnan(up_.xy[k]) ? "NaN" : "infinite", k / 2, k % 2 == 0 ? "x" : "y"));
  }
  // Coordinates whose squares overflow (areas, metric lengths), or a domain so small against
  // its distance from the origin that doubles cannot tell its points apart, are refused: such
  // a request was answered OK after minutes with an empty or NaN mesh.
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY}, far = 0;
  for (std::size_t k = 0; k < up_.xy.size(); ++k) {
    lo[k % 2] = std::min(lo[k % 2], up_.xy[k]);
    hi[k % 2] = std::max(hi[k % 2], up_.xy[k]);
    far = std::max(far, std::abs(up_.xy[k]));
  }
  if (far > kMaxCoordinate)
    return bad_request("vertices.xy", fmt::format("a coordinate of magnitude {:.3g}, above {:.0e}: "
                                                  "scale the domain",
                                                  far, kMaxCoordinate));
  const double span = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  if (nv > 0 && !(span > kMinRelativeSpan * far))
    return bad_request(
        "vertices.xy",
        fmt::format("the domain spans {:.3g} at {:.3g} from the origin: below {:.0e} "
                    "of it, too few doubles to mesh it; translate it nearer the "
                    "origin",
                    span, far, kMinRelativeSpan));
  const std::uint32_t n = static_cast<std::uint32_t>(nv);
  for (std::size_t k = 0; k < up_.triangles.size(); ++k) {
    if (up_.triangles[k] >= n)
      return bad_request(fmt::format("triangles.vertices[{}]", k),
                         fmt::format("vertex index {} out of range [0, {}) (triangle {})",
                                     up_.triangles[k], n, k / 3));
  }
  for (std::size_t t = 0; t + 2 < up_.triangles.size(); t += 3) {
    const std::uint32_t a = up_.triangles[t], b = up_.triangles[t + 1], c = up_.triangles[t + 2];
    if (a == b || b == c || a == c)
      return bad_request(fmt::format("triangles.vertices[{}]", t),
                         fmt::format("triangle {} repeats a vertex ({}, {}, {})", t / 3, a, b, c));
  }
  for (std::size_t k = 0; k < up_.boundary_edges.size(); ++k) {
    if (up_.boundary_edges[k] >= n)
      return bad_request(fmt::format("boundary_edges.vertices[{}]", k),
                         fmt::format("vertex index {} out of range [0, {}) (edge {})",
                                     up_.boundary_edges[k], n, k / 2));
    if (k % 2 == 1 && up_.boundary_edges[k] == up_.boundary_edges[k - 1])
      return bad_request(
          fmt::format("boundary_edges.vertices[{}]", k - 1),
          fmt::format("edge {} starts and ends at vertex {}", k / 2, up_.boundary_edges[k]));
  }
  for (std::size_t k = 0; k < up_.corners.size(); ++k) {
    if (up_.corners[k] >= n)
      return bad_request(fmt::format("corners.vertices[{}]", k),
                         fmt::format("vertex index {} out of range [0, {})", up_.corners[k], n));
  }
  for (std::size_t v = 0; v < up_.metric.size() / 3; ++v) {
    const Metric2 m(up_.metric[3 * v], up_.metric[3 * v + 1], up_.metric[3 * v + 2]);
    const Status st = m.validate(fmt::format("tensor at vertex {}", v));
    if (!st.ok()) {
      std::size_t k = 3 * v;
      for (std::size_t j = 3; j-- > 0;)
        if (!std::isfinite(up_.metric[3 * v + j])) k = 3 * v + j;
      return bad_request(fmt::format("metric.m[{}]", k), st.message());
    }
  }
  for (std::size_t i = 0; i < up_.fields.size(); ++i) {
    const auto& f = up_.fields[i];
    for (std::size_t v = 0; v < f.size(); ++v)
      if (!std::isfinite(f[v]))
        return bad_request(
            fmt::format("fields['{}'].values[{}]", h.field_names(static_cast<int>(i)), v),
            "value is not finite");
  }
  return grpc::Status::OK;
}

}  // namespace amesh::server
