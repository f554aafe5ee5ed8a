// The per-request pipeline: upload -> core input -> amesh::adapt -> transfer -> events.
#include "amesh/server/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include <fmt/format.h>

#include "amesh/generate/domain.h"
#include "amesh/mesh/mesh.h"
#include "amesh/metric/analytic_field.h"
#include "amesh/metric/background_field.h"
#include "amesh/metric/gradation.h"
#include "amesh/metric/hessian.h"
#include "amesh/server/grpc_status.h"
#include "amesh/transfer/transfer.h"

namespace amesh::server {
namespace {

// MetricSource.sample_gradation when unset (the proto's comment says why).
constexpr double kDefaultSampleGradation = 2.0;

MetricInterpolation interpolation_of(v1::MetricInterpolation m) {
  switch (m) {
    case v1::METRIC_INTERPOLATION_LOG_EUCLIDEAN:
      return MetricInterpolation::kLogEuclidean;
    case v1::METRIC_INTERPOLATION_LINEAR_METRIC:
      return MetricInterpolation::kLinearMetric;
    default:
      return MetricInterpolation::kLinearSize;
  }
}

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The core's message names what is wrong; pick the request field it most likely refers to.
std::string field_of_background_error(const Status& st) {
  const std::string& m = st.message();
  if (m.rfind("metric", 0) == 0 || m.find("metric at vertex") != std::string::npos) return "metric";
  return "triangles";
}

// The sent mesh in the core's layout (indices were range-checked by the assembler).
Mesh to_core_mesh(Upload& up) {
  Mesh m;
  const std::size_t nv = up.xy.size() / 2;
  m.xy.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) m.xy[i] = Vec2{up.xy[2 * i], up.xy[2 * i + 1]};
  m.vertex_ref = std::move(up.vertex_refs);
  const std::size_t nt = up.triangles.size() / 3;
  m.tri.resize(nt);
  for (std::size_t t = 0; t < nt; ++t)
    for (int j = 0; j < 3; ++j) m.tri[t][j] = static_cast<Index>(up.triangles[3 * t + j]);
  m.tri_ref = std::move(up.triangle_refs);
  const std::size_t ne = up.boundary_edges.size() / 2;
  m.edge.resize(ne);
  for (std::size_t e = 0; e < ne; ++e)
    for (int j = 0; j < 2; ++j) m.edge[e][j] = static_cast<Index>(up.boundary_edges[2 * e + j]);
  m.edge_ref = std::move(up.boundary_edge_refs);
  m.corners.reserve(up.corners.size());
  for (std::uint32_t c : up.corners) m.corners.push_back(static_cast<Index>(c));
  std::vector<double>().swap(up.xy);
  std::vector<std::uint32_t>().swap(up.triangles);
  std::vector<std::uint32_t>().swap(up.boundary_edges);
  return m;
}

// Only the vertices and triangles (a background mesh for a field or for transfer).
Mesh triangles_only(const Mesh& m) {
  Mesh b;
  b.xy = m.xy;
  b.tri = m.tri;
  return b;
}

int field_index(const v1::AdaptHeader& h, const std::string& name) {
  for (int i = 0; i < h.field_names_size(); ++i)
    if (h.field_names(i) == name) return i;
  return -1;
}

// The Lp metric of one sent field (FieldMetric at `path`), graded on the sent mesh when asked.
grpc::Status field_metric(const Mesh& mesh, const Upload& up, const v1::FieldMetric& f,
                          const std::string& path, std::vector<Metric2>* out) {
  const int fi = field_index(up.header, f.field());
  if (fi < 0) return bad_request(path + ".field", "unknown field");
  LpMetricOptions lp;
  if (f.norm() > 0) lp.p = f.norm();
  if (f.complexity() > 0) lp.complexity = f.complexity();
  if (f.hmin() > 0) lp.hmin = f.hmin();
  if (f.hmax() > 0) lp.hmax = f.hmax();
  if (f.max_anisotropy() > 0) lp.max_anisotropy = f.max_anisotropy();
  auto lpm = lp_metric(mesh, up.fields[static_cast<std::size_t>(fi)], lp);
  if (!lpm) return to_grpc(lpm.status(), path);
  if (f.gradation() > 1.0)
    AMESH_GRPC_RETURN_IF_ERROR(
        to_grpc(apply_gradation(mesh, *lpm, f.gradation()), path + ".gradation"));
  *out = std::move(*lpm);
  return grpc::Status::OK;
}

// The metric of header.metric.from_field / from_fields on the sent mesh.
grpc::Status metric_from_fields(const Mesh& mesh, const Upload& up, std::vector<Metric2>* out) {
  const v1::MetricSource& ms = up.header.metric();
  if (ms.has_from_field())
    return field_metric(mesh, up, ms.from_field(), "header.metric.from_field", out);
  const v1::FieldsMetric& fs = ms.from_fields();
  std::vector<std::vector<Metric2>> each(static_cast<std::size_t>(fs.fields_size()));
  for (int i = 0; i < fs.fields_size(); ++i)
    AMESH_GRPC_RETURN_IF_ERROR(field_metric(mesh, up, fs.fields(i),
                                            fmt::format("header.metric.from_fields.fields[{}]", i),
                                            &each[static_cast<std::size_t>(i)]));
  auto both = intersect_metrics(each);
  if (!both) return to_grpc(both.status(), "header.metric.from_fields");
  if (fs.complexity() > 0) {
    // Uniform scaling to the total complexity, within the fields' loosest size bounds (a few
    // fixed-point rounds: clipping moves the complexity).
    double hmin = std::numeric_limits<double>::infinity(), hmax = 0.0;
    for (const v1::FieldMetric& f : fs.fields()) {
      hmin = std::min(hmin, f.hmin() > 0 ? f.hmin() : LpMetricOptions{}.hmin);
      hmax = std::max(hmax, f.hmax() > 0 ? f.hmax() : LpMetricOptions{}.hmax);
    }
    const std::vector<Metric2> raw = *both;
    double s = 1.0;
    for (int round = 0; round < 8; ++round) {
      const double c = metric_complexity(mesh, *both);
      if (!(c > 0.0) || std::abs(c - fs.complexity()) <= 1e-3 * fs.complexity()) break;
      s *= fs.complexity() / c;
      for (std::size_t v = 0; v < raw.size(); ++v)
        (*both)[v] = Metric2::from_sym(raw[v].sym() * s).clipped(hmin, hmax);
    }
  }
  if (fs.gradation() > 1.0)
    AMESH_GRPC_RETURN_IF_ERROR(to_grpc(apply_gradation(mesh, *both, fs.gradation()),
                                       "header.metric.from_fields.gradation"));
  *out = std::move(*both);
  return grpc::Status::OK;
}

// Carries header.transfer_fields from the sent mesh onto the new one (amesh::FieldTransfer,
// one point location or supermesh walk for all fields), with a warning when the new mesh
// reaches outside the sent one.
grpc::Status transfer_fields(const Mesh& sent, const Upload& up, const CancelFn& cancel,
                             JobOutput* out) {
  const v1::AdaptHeader& h = up.header;
  const TransferMode mode = h.transfer_mode() == v1::TRANSFER_MODE_CONSERVATIVE
                                ? TransferMode::kConservative
                                : TransferMode::kP1;
  auto t = FieldTransfer::build(sent, out->result.mesh, mode, cancel);
  if (!t) return to_grpc(t.status(), "transfer_fields");
  std::vector<std::span<const double>> values;
  for (int i = 0; i < h.transfer_fields_size(); ++i) {
    const int fi = field_index(h, h.transfer_fields(i));
    if (fi < 0)
      return bad_request(
          fmt::format("header.transfer_fields[{}]", i),
          fmt::format("'{}' is not one of header.field_names", h.transfer_fields(i)));
    values.emplace_back(up.fields[static_cast<std::size_t>(fi)]);
  }
  TransferStats st;
  auto moved = t->apply_all(values, cancel, &st);
  if (!moved) return to_grpc(moved.status(), "transfer_fields");
  for (int i = 0; i < h.transfer_fields_size(); ++i)
    out->fields.push_back({h.transfer_fields(i), std::move((*moved)[static_cast<std::size_t>(i)])});
  if (st.outside_vertices > 0)
    out->result.warnings.push_back(
        fmt::format("field transfer: {} new vertices lie outside the sent mesh and took the value "
                    "at the nearest point of its boundary",
                    st.outside_vertices));
  if (mode == TransferMode::kConservative && st.overlap_area < st.target_area * (1.0 - 1e-9))
    out->result.warnings.push_back(fmt::format(
        "conservative transfer: {:.3g} of the new mesh's area lies outside the sent mesh; "
        "integrals are kept over the overlap only",
        (st.target_area - st.overlap_area) / st.target_area));
  if (mode == TransferMode::kConservative && st.overlap_area < st.source_area * (1.0 - 1e-9))
    out->result.warnings.push_back(fmt::format(
        "conservative transfer: {:.3g} of the sent mesh's area lies outside the new mesh (a "
        "curved boundary resampled by chords?); the fields' integrals over it are not carried "
        "over",
        (st.source_area - st.overlap_area) / st.source_area));
  return grpc::Status::OK;
}

}  // namespace

grpc::Status to_core_domain(const v1::Geometry& g, Domain* out) {
  std::vector<std::vector<geometry::Curve>> loops(static_cast<std::size_t>(g.loops_size()));
  for (int li = 0; li < g.loops_size(); ++li) {
    const v1::GeometryLoop& l = g.loops(li);
    const std::string lpath = fmt::format("header.geometry.loops[{}]", li);
    if (l.curves_size() == 0) return bad_request(lpath + ".curves", "a loop needs curves");
    for (int ci = 0; ci < l.curves_size(); ++ci) {
      const v1::GeometryCurve& c = l.curves(ci);
      const std::string path = fmt::format("{}.curves[{}]", lpath, ci);
      geometry::Curve curve;
      switch (c.shape_case()) {
        case v1::GeometryCurve::kSegment: {
          const auto& s = c.segment();
          curve = geometry::Curve::segment({s.x0(), s.y0()}, {s.x1(), s.y1()}, c.ref());
          AMESH_GRPC_RETURN_IF_ERROR(to_grpc(curve.validate(), path + ".segment"));
          break;
        }
        case v1::GeometryCurve::kArc: {
          const auto& a = c.arc();
          curve = geometry::Curve::arc({a.cx(), a.cy()}, a.radius(), a.start(), a.sweep(), c.ref());
          AMESH_GRPC_RETURN_IF_ERROR(to_grpc(curve.validate(), path + ".arc"));
          break;
        }
        case v1::GeometryCurve::kSpline: {
          const auto& s = c.spline();
          if (s.xy_size() % 2 != 0)
            return bad_request(path + ".spline.xy",
                               fmt::format("{} values (x y pairs expected)", s.xy_size()));
          std::vector<Vec2> pts(static_cast<std::size_t>(s.xy_size() / 2));
          for (std::size_t i = 0; i < pts.size(); ++i)
            pts[i] = {s.xy(static_cast<int>(2 * i)), s.xy(static_cast<int>(2 * i + 1))};
          const geometry::SplineParam param =
              s.parametrization() == v1::SPLINE_PARAMETRIZATION_CHORD_LENGTH
                  ? geometry::SplineParam::kChordLength
                  : geometry::SplineParam::kCentripetal;
          auto sp = geometry::Curve::spline(std::move(pts), s.closed(), param, c.ref());
          if (!sp) return to_grpc(sp.status(), path + ".spline");
          curve = std::move(*sp);
          break;
        }
        default:
          return bad_request(path, "no shape (segment, arc or spline)");
      }
      loops[static_cast<std::size_t>(li)].push_back(std::move(curve));
    }
  }
  auto d = Domain::from_curves(std::move(loops));
  if (!d) return to_grpc(d.status(), "header.geometry");
  AMESH_GRPC_RETURN_IF_ERROR(to_grpc(d->validate(), "header.geometry"));
  *out = std::move(*d);
  return grpc::Status::OK;
}

AdaptOptions to_core_options(const v1::AdaptOptions& o, const Limits& limits) {
  AdaptOptions a;
  a.placement = o.placement() == v1::PLACEMENT_ADVANCING_FRONT ? Placement::kAdvancingFront
                                                               : Placement::kAdvancingPoint;
  a.aligned = o.has_aligned() ? o.aligned() : true;
  a.smoothing = o.has_smoothing() ? o.smoothing() : AdaptOptions{}.smoothing;
  a.quad_dominant = o.quad_dominant();
  a.gradation = o.gradation();
  a.hmin = o.hmin();
  a.hmax = o.hmax();
  std::uint64_t cap = limits.max_vertices;
  if (o.max_vertices() > 0) cap = std::min<std::uint64_t>(cap, o.max_vertices());
  a.max_vertices = static_cast<std::int64_t>(
      std::min<std::uint64_t>(cap, static_cast<std::uint64_t>(std::numeric_limits<Index>::max())));
  if (o.corner_angle_deg() > 0) a.corner_angle_deg = o.corner_angle_deg();
  a.compute_report = !o.skip_report();
  a.bend_limit = o.has_bend_limit() ? o.bend_limit() : AdaptOptions{}.bend_limit;
  if (o.has_equilateral_below()) a.equilateral_below = o.equilateral_below();
  if (o.has_hausd()) a.hausd = o.hausd();
  a.reconstruct = o.reconstruct();
  if (o.has_ridge_angle_deg()) a.ridge_angle_deg = o.ridge_angle_deg();
  return a;
}

grpc::Status execute(Upload&& upload, const Limits& limits, const AdaptFn& adapt,
                     const ProgressFn& progress, const CancelFn& cancel, JobOutput* out) {
  Upload up = std::move(upload);
  const v1::AdaptHeader header = up.header;
  out->request_id = header.request_id();
  out->output_chunk_bytes = up.output_chunk_bytes;
  out->skip_report = header.options().skip_report();

  const auto t_prepare = Clock::now();
  Mesh mesh = to_core_mesh(up);
  AdaptInput input;
  if (header.geometry().loops_size() > 0) {
    // The geometry is the domain; the sent mesh only carries the metric and the fields.
    AMESH_GRPC_RETURN_IF_ERROR(to_core_domain(header.geometry(), &input.domain));
  } else {
    if (mesh.edge.empty() && mesh.tri.empty())
      return bad_request("boundary_edges",
                         "no boundary: send boundary edges (a PSLG), triangles (whose free edges "
                         "are the boundary) or a geometry");
    Expected<Domain> domain = Domain::from_mesh_boundary(mesh);
    if (!domain) return to_grpc(domain.status(), "boundary_edges");
    AMESH_GRPC_RETURN_IF_ERROR(to_grpc(domain->validate(), "boundary_edges"));
    input.domain = std::move(*domain);
  }
  std::shared_ptr<const BackgroundField> background;
  const v1::MetricSource& ms = header.metric();
  if (ms.has_analytic()) {
    const std::map<std::string, double> params(ms.analytic().params().begin(),
                                               ms.analytic().params().end());
    auto field = make_analytic_field(ms.analytic().name(), params);
    if (!field) return to_grpc(field.status(), "header.metric.analytic");
    input.metric = *field;
  } else {
    std::vector<Metric2> metrics;
    if (ms.has_per_vertex()) {
      metrics.reserve(up.metric.size() / 3);
      for (std::size_t v = 0; v + 2 < up.metric.size(); v += 3)
        metrics.emplace_back(up.metric[v], up.metric[v + 1], up.metric[v + 2]);
      std::vector<double>().swap(up.metric);
    } else {
      AMESH_GRPC_RETURN_IF_ERROR(metric_from_fields(mesh, up, &metrics));
    }
    const double ratio =
        ms.has_sample_gradation() ? ms.sample_gradation() : kDefaultSampleGradation;
    if (ratio > 1.0) {
      // Its input check names a bad tensor ("metric at vertex 12: ...") as the background's
      // own does, so the same field is blamed.
      const Status graded = apply_gradation(mesh, metrics, ratio);
      if (!graded.ok()) return to_grpc(graded, field_of_background_error(graded));
    }
    auto bg = BackgroundField::create(triangles_only(mesh), std::move(metrics),
                                      interpolation_of(ms.interpolation()));
    if (!bg) return to_grpc(bg.status(), field_of_background_error(bg.status()));
    background = *bg;
    input.metric = background;
  }

  // The sent triangles, for the transfer (its own point locator and adjacency).
  Mesh sent;
  if (header.transfer_fields_size() > 0) sent = triangles_only(mesh);
  out->server_timings.push_back({"server.prepare", since(t_prepare)});

  const auto t_adapt = Clock::now();
  Expected<AdaptResult> r =
      adapt(input, to_core_options(header.options(), limits), progress, cancel);
  // The generator's only quota is the vertex cap (memory runs out with it too).
  if (!r)
    return to_grpc(r.status(), r.status().code() == StatusCode::kResourceExhausted ? "max_vertices"
                                                                                   : "request");
  // Never answered OK with a mesh the report found invalid (the report is skipped on request).
  const QualityReport::Validity& valid = r->report.validity;
  if (!valid.ok && !valid.first_problem.empty())
    return grpc::Status(grpc::StatusCode::INTERNAL,
                        clip_text("the generated mesh is not valid (" + valid.first_problem +
                                      "): refused rather than sent",
                                  1024));
  out->result = std::move(*r);
  out->server_timings.push_back({"server.adapt", since(t_adapt)});

  if (header.transfer_fields_size() > 0) {
    const auto t_transfer = Clock::now();
    AMESH_GRPC_RETURN_IF_ERROR(transfer_fields(sent, up, cancel, out));
    out->server_timings.push_back({"server.transfer", since(t_transfer)});
  }
  return grpc::Status::OK;
}

namespace {

// Fills MeshChunk events up to `budget` bytes each, section after section.
class MeshChunker {
 public:
  MeshChunker(std::size_t budget, const std::function<bool(const v1::AdaptEvent&)>& sink,
              std::uint64_t* bytes)
      : budget_(budget), sink_(sink), bytes_(bytes) {
    chunk_ = ev_.mutable_mesh();
  }

  // Emits n elements of `per` bytes each; add(chunk, first, count) appends a slice.
  template <typename Add>
  bool section(std::size_t n, std::size_t per, Add add) {
    std::size_t i = 0;
    while (i < n) {
      std::size_t room = (budget_ - std::min(budget_, used_)) / per;
      if (room == 0) {
        if (!flush()) return false;
        room = std::max<std::size_t>(1, budget_ / per);
      }
      const std::size_t k = std::min(room, n - i);
      add(*chunk_, i, k);
      used_ += k * per;
      i += k;
    }
    return true;
  }

  bool flush() {
    if (used_ == 0) return true;
    *bytes_ += ev_.ByteSizeLong();
    const bool ok = sink_(ev_);
    ev_.Clear();
    chunk_ = ev_.mutable_mesh();
    used_ = 0;
    return ok;
  }

 private:
  std::size_t budget_;
  const std::function<bool(const v1::AdaptEvent&)>& sink_;
  std::uint64_t* bytes_;
  v1::AdaptEvent ev_;
  v1::MeshChunk* chunk_ = nullptr;
  std::size_t used_ = 0;
};

template <typename Repeated, typename Vec>
void add_refs(Repeated* dst, const Vec& refs, std::size_t i, std::size_t k) {
  if (refs.empty()) return;
  dst->Add(refs.begin() + static_cast<std::ptrdiff_t>(i),
           refs.begin() + static_cast<std::ptrdiff_t>(i + k));
}

}  // namespace

bool emit_events(JobOutput& out, const std::function<bool(const v1::AdaptEvent&)>& sink) {
  const auto t0 = Clock::now();
  const Mesh& m = out.result.mesh;
  std::uint64_t& bytes = out.bytes_out;
  auto send = [&](const v1::AdaptEvent& e) {
    bytes += e.ByteSizeLong();
    return sink(e);
  };

  // Refs arrays that are not one per element are not sent (the core promises one or none).
  const bool vref = m.vertex_ref.size() == m.xy.size() && !m.xy.empty();
  const bool tref = m.tri_ref.size() == m.tri.size() && !m.tri.empty();
  const bool qref = m.quad_ref.size() == m.quad.size() && !m.quad.empty();
  const bool eref = m.edge_ref.size() == m.edge.size() && !m.edge.empty();

  {
    v1::AdaptEvent ev;
    v1::AdaptResult* r = ev.mutable_result();
    r->set_request_id(out.request_id);
    r->set_num_vertices(m.xy.size());
    r->set_num_triangles(m.tri.size());
    r->set_num_quads(m.quad.size());
    r->set_num_boundary_edges(m.edge.size());
    r->set_num_corners(m.corners.size());
    for (const TransferredField& f : out.fields) r->add_field_names(f.name);
    for (const std::string& w : out.result.warnings) r->add_warnings(w);
    if (!send(ev)) return false;
  }

  const std::size_t budget = out.output_chunk_bytes;
  MeshChunker ch(budget, sink, &bytes);
  const std::vector<std::int32_t> none;
  if (!ch.section(m.xy.size(), 16 + (vref ? 10 : 0),
                  [&](v1::MeshChunk& c, std::size_t i, std::size_t k) {
                    auto* xy = c.mutable_xy();
                    xy->Reserve(xy->size() + static_cast<int>(2 * k));
                    for (std::size_t v = i; v < i + k; ++v) {
                      xy->AddAlreadyReserved(m.xy[v].x);
                      xy->AddAlreadyReserved(m.xy[v].y);
                    }
                    if (vref) add_refs(c.mutable_vertex_refs(), m.vertex_ref, i, k);
                  }))
    return false;
  if (!ch.section(m.tri.size(), 15 + (tref ? 10 : 0),
                  [&](v1::MeshChunk& c, std::size_t i, std::size_t k) {
                    auto* t = c.mutable_triangles();
                    t->Reserve(t->size() + static_cast<int>(3 * k));
                    for (std::size_t e = i; e < i + k; ++e)
                      for (Index v : m.tri[e]) t->AddAlreadyReserved(static_cast<std::uint32_t>(v));
                    if (tref) add_refs(c.mutable_triangle_refs(), m.tri_ref, i, k);
                  }))
    return false;
  if (!ch.section(m.quad.size(), 20 + (qref ? 10 : 0),
                  [&](v1::MeshChunk& c, std::size_t i, std::size_t k) {
                    auto* q = c.mutable_quads();
                    q->Reserve(q->size() + static_cast<int>(4 * k));
                    for (std::size_t e = i; e < i + k; ++e)
                      for (Index v : m.quad[e])
                        q->AddAlreadyReserved(static_cast<std::uint32_t>(v));
                    if (qref) add_refs(c.mutable_quad_refs(), m.quad_ref, i, k);
                  }))
    return false;
  if (!ch.section(m.edge.size(), 10 + (eref ? 10 : 0),
                  [&](v1::MeshChunk& c, std::size_t i, std::size_t k) {
                    auto* be = c.mutable_boundary_edges();
                    be->Reserve(be->size() + static_cast<int>(2 * k));
                    for (std::size_t e = i; e < i + k; ++e)
                      for (Index v : m.edge[e])
                        be->AddAlreadyReserved(static_cast<std::uint32_t>(v));
                    if (eref) add_refs(c.mutable_boundary_edge_refs(), m.edge_ref, i, k);
                  }))
    return false;
  if (!ch.section(m.corners.size(), 5, [&](v1::MeshChunk& c, std::size_t i, std::size_t k) {
        for (std::size_t e = i; e < i + k; ++e)
          c.add_corners(static_cast<std::uint32_t>(m.corners[e]));
      }))
    return false;
  if (!ch.flush()) return false;

  for (const TransferredField& f : out.fields) {
    const std::size_t step = std::max<std::size_t>(1, budget / 8);
    for (std::size_t i = 0; i < f.values.size(); i += step) {
      v1::AdaptEvent ev;
      v1::FieldChunk* c = ev.mutable_field();
      c->set_name(f.name);
      const std::size_t end = std::min(f.values.size(), i + step);
      c->mutable_values()->Add(f.values.begin() + static_cast<std::ptrdiff_t>(i),
                               f.values.begin() + static_cast<std::ptrdiff_t>(end));
      if (!send(ev)) return false;
    }
  }

  v1::AdaptEvent ev;
  v1::QualityReport* rep = ev.mutable_report();
  if (out.skip_report) {
    rep->set_vertices(m.xy.size());
    rep->set_triangles(m.tri.size());
    rep->set_quads(m.quad.size());
    rep->set_boundary_edges(m.edge.size());
  } else {
    to_proto(out.result.report, rep);
  }
  rep->clear_timings();
  const auto& core_timings =
      out.result.timings.empty() ? out.result.report.timings : out.result.timings;
  for (const StageTiming& t : core_timings) {
    auto* pt = rep->add_timings();
    pt->set_stage(t.stage);
    pt->set_seconds(t.seconds);
  }
  for (const StageTiming& t : out.server_timings) {
    auto* pt = rep->add_timings();
    pt->set_stage(t.stage);
    pt->set_seconds(t.seconds);
  }
  auto* st = rep->add_timings();
  st->set_stage("server.stream");
  st->set_seconds(since(t0));
  return send(ev);
}

void to_proto(const QualityReport& r, v1::QualityReport* p) {
  auto u = [](std::int64_t v) { return static_cast<std::uint64_t>(std::max<std::int64_t>(v, 0)); };
  p->set_vertices(u(r.vertices));
  p->set_triangles(u(r.triangles));
  p->set_quads(u(r.quads));
  p->set_edges(u(r.edges));
  p->set_boundary_edges(u(r.boundary_edges));

  auto* v = p->mutable_validity();
  v->set_ok(r.validity.ok);
  v->set_orientation_consistent(r.validity.orientation_consistent);
  v->set_n_pos(u(r.validity.n_pos));
  v->set_n_neg(u(r.validity.n_neg));
  v->set_n_zero_area(u(r.validity.n_zero_area));
  v->set_area_sum(r.validity.area_sum);
  v->set_duplicate_vertices(u(r.validity.duplicate_vertices));
  v->set_unused_vertices(u(r.validity.unused_vertices));
  v->set_nonmanifold_edges(u(r.validity.nonmanifold_edges));
  v->set_min_abs_area(r.validity.min_abs_area);
  v->set_first_problem(r.validity.first_problem);
  v->set_domain_area(r.validity.domain_area);
  v->set_area_ok(r.validity.area_ok);
  v->set_bad_indices(u(r.validity.bad_indices));

  auto* a = p->mutable_angles();
  for (std::int64_t c : r.angles.hist10) a->add_hist10(u(c));
  a->set_pct_gt120(r.angles.pct_gt120);
  a->set_pct_gt150(r.angles.pct_gt150);
  a->set_pct_gt160(r.angles.pct_gt160);
  a->set_pct_70_100(r.angles.pct_70_100);
  a->set_min(r.angles.min);
  a->set_max(r.angles.max);

  auto* e = p->mutable_edge_length();
  e->set_n(u(r.edge_length.n));
  e->set_mean(r.edge_length.mean);
  e->set_median(r.edge_length.median);
  e->set_min(r.edge_length.min);
  e->set_max(r.edge_length.max);
  e->set_std(r.edge_length.std);
  e->set_pct_unit(r.edge_length.pct_unit);
  e->set_pct_lt_half(r.edge_length.pct_lt_half);
  e->set_pct_gt_2(r.edge_length.pct_gt_2);

  auto* q = p->mutable_quality();
  q->set_mean(r.quality.mean);
  q->set_min(r.quality.min);
  q->set_median(r.quality.median);
  q->set_pct_lt_half(r.quality.pct_lt_half);
  q->set_pct_lt_08(r.quality.pct_lt_08);

  auto* al = p->mutable_alignment();
  al->set_n_aniso_edges(u(r.alignment.n_aniso_edges));
  al->set_pct_aniso_edges(r.alignment.pct_aniso_edges);
  al->set_mean_dev_deg(r.alignment.mean_dev_deg);
  al->set_median_dev_deg(r.alignment.median_dev_deg);
  al->set_pct_within_10deg(r.alignment.pct_within_10deg);

  for (const StageTiming& t : r.timings) {
    auto* pt = p->add_timings();
    pt->set_stage(t.stage);
    pt->set_seconds(t.seconds);
  }
  p->set_metric(r.metric);
  p->set_compute_seconds(r.compute_seconds);
}

QualityReport from_proto(const v1::QualityReport& p) {
  auto i = [](std::uint64_t v) { return static_cast<std::int64_t>(v); };
  QualityReport r;
  r.vertices = i(p.vertices());
  r.triangles = i(p.triangles());
  r.quads = i(p.quads());
  r.edges = i(p.edges());
  r.boundary_edges = i(p.boundary_edges());

  const auto& v = p.validity();
  r.validity.ok = v.ok();
  r.validity.orientation_consistent = v.orientation_consistent();
  r.validity.n_pos = i(v.n_pos());
  r.validity.n_neg = i(v.n_neg());
  r.validity.n_zero_area = i(v.n_zero_area());
  r.validity.area_sum = v.area_sum();
  r.validity.duplicate_vertices = i(v.duplicate_vertices());
  r.validity.unused_vertices = i(v.unused_vertices());
  r.validity.nonmanifold_edges = i(v.nonmanifold_edges());
  r.validity.min_abs_area = v.min_abs_area();
  r.validity.first_problem = v.first_problem();
  r.validity.domain_area = v.domain_area();
  r.validity.area_ok = v.area_ok();
  r.validity.bad_indices = i(v.bad_indices());

  const auto& a = p.angles();
  for (int k = 0; k < a.hist10_size() && k < static_cast<int>(r.angles.hist10.size()); ++k)
    r.angles.hist10[static_cast<std::size_t>(k)] = i(a.hist10(k));
  r.angles.pct_gt120 = a.pct_gt120();
  r.angles.pct_gt150 = a.pct_gt150();
  r.angles.pct_gt160 = a.pct_gt160();
  r.angles.pct_70_100 = a.pct_70_100();
  r.angles.min = a.min();
  r.angles.max = a.max();

  const auto& e = p.edge_length();
  r.edge_length.n = i(e.n());
  r.edge_length.mean = e.mean();
  r.edge_length.median = e.median();
  r.edge_length.min = e.min();
  r.edge_length.max = e.max();
  r.edge_length.std = e.std();
  r.edge_length.pct_unit = e.pct_unit();
  r.edge_length.pct_lt_half = e.pct_lt_half();
  r.edge_length.pct_gt_2 = e.pct_gt_2();

  const auto& q = p.quality();
  r.quality.mean = q.mean();
  r.quality.min = q.min();
  r.quality.median = q.median();
  r.quality.pct_lt_half = q.pct_lt_half();
  r.quality.pct_lt_08 = q.pct_lt_08();

  const auto& al = p.alignment();
  r.alignment.n_aniso_edges = i(al.n_aniso_edges());
  r.alignment.pct_aniso_edges = al.pct_aniso_edges();
  r.alignment.mean_dev_deg = al.mean_dev_deg();
  r.alignment.median_dev_deg = al.median_dev_deg();
  r.alignment.pct_within_10deg = al.pct_within_10deg();

  for (const auto& t : p.timings()) r.timings.push_back({t.stage(), t.seconds()});
  r.metric = p.metric();
  r.compute_seconds = p.compute_seconds();
  return r;
}

}  // namespace amesh::server
