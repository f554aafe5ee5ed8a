// `amesh adapt`: adapt a mesh on an amesh server (the default, --server HOST:PORT) or in this
// process (--local, the very same pipeline: the result is bit-identical).
//
//   amesh adapt --case chi -o chi.mesh --stats chi.json --picture chi.svg      # unit square
//   amesh adapt --mesh bg.mesh --metric bg.sol -o out.meshb                    # tensors per vertex
//   amesh adapt --mesh bg.mesh --field u.sol --norm 2 --complexity 4000
//               --transfer-all -o out.msh                                      # metric from u
//
// Inputs: --mesh (Medit .mesh/.meshb or Gmsh .msh; its boundary is the domain, its triangles the
// background), and exactly one metric source: --case NAME (analytic; without --mesh the domain
// is the unit square), --metric BG.sol (a tensor per vertex of --mesh), or --field F.sol (the
// metric of a scalar field: --field-name, --norm, --complexity, --field-hmin/--field-hmax).
// Fields of --field named by --transfer (or all, --transfer-all) are interpolated onto the new
// mesh and written beside it (OUT.sol; .msh/.vtu also carry them).
// Geometry: --geometry FILE (segments, arcs, circles, splines; docs/geometry.md) is the domain's
// true boundary, sent with the request: new boundary points go on its curves (--hausd bounds
// the chords' distance to them); --reconstruct rebuilds curves from --mesh's boundary instead.
// Outputs: -o by extension (.mesh .meshb .msh .vtu), --stats (JSON report), --picture (SVG),
// the report on stdout (a table, or one JSON object with --json), a progress bar on stderr when
// it is a terminal. Exit codes: see commands.h (2: rejected input, 3: server / meshing failure,
// 4: interrupted or deadline exceeded).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "amesh/client/connection.h"
#include "amesh/client/geometry_text.h"
#include "amesh/io/io.h"
#include "amesh/metric/analytic_field.h"
#include "amesh/metric/interpolation.h"
#include "amesh/quality/picture.h"
#include "amesh/quality/quality_report.h"
#include "amesh/server/local.h"
#include "cli_util.h"
#include "commands.h"
#include "remote_options.h"

namespace amesh::cli {
namespace {

const char* kCmd = "adapt";

struct AdaptCliOptions {
  std::string server = "localhost:50051";
  bool local = false;
  client::Connection conn;
  double timeout = 0.0;
  // Inputs.
  std::string mesh, metric_sol, field_sol, field_name;
  double norm = 2.0, complexity = 0.0, field_hmin = 0.0, field_hmax = 0.0;
  std::string case_name;
  std::optional<double> eps, scale;
  std::vector<std::string> params, transfer;
  bool transfer_all = false;
  // Generator options.
  std::string placement = "advancing-point";
  bool no_align = false, smooth = false, quads = false, no_bend_limit = false;
  double gradation = 0.0, hmin = 0.0, hmax = 0.0, corner_angle = 0.0;
  std::uint64_t max_vertices = 0;
  std::string interpolation;                // "" = the server's default
  std::optional<double> sample_gradation;   // unset = the server's default
  std::optional<double> equilateral_below;  // unset = the generator's default
  // Geometry (docs/geometry.md).
  std::string geometry;
  std::optional<double> hausd, ridge_angle;
  bool reconstruct = false;
  // Outputs.
  std::string out, stats, picture, request_id;
  bool json = false, quiet = false;
  int chunk_kb = 0;
};

// --- inputs -> Job -------------------------------------------------------------------------------

void append_mesh(const Mesh& m, client::MeshData& d) {
  d.xy.reserve(2 * m.xy.size());
  for (const Vec2& p : m.xy) {
    d.xy.push_back(p.x);
    d.xy.push_back(p.y);
  }
  if (m.vertex_ref.size() == m.xy.size())
    d.vertex_refs.assign(m.vertex_ref.begin(), m.vertex_ref.end());
  const bool tref = m.tri_ref.size() == m.tri.size();
  for (std::size_t t = 0; t < m.tri.size(); ++t) {
    for (Index v : m.tri[t]) d.triangles.push_back(static_cast<std::uint32_t>(v));
    if (tref) d.triangle_refs.push_back(m.tri_ref[t]);
  }
  // The wire takes triangles only: a quad becomes two triangles along v0-v2 (as the background
  // field does).
  const bool qref = m.quad_ref.size() == m.quad.size();
  for (std::size_t q = 0; q < m.quad.size(); ++q) {
    const auto& v = m.quad[q];
    for (Index i : {v[0], v[1], v[2], v[0], v[2], v[3]})
      d.triangles.push_back(static_cast<std::uint32_t>(i));
    if (tref && qref) {
      d.triangle_refs.push_back(m.quad_ref[q]);
      d.triangle_refs.push_back(m.quad_ref[q]);
    }
  }
  if (d.triangle_refs.size() * 3 != d.triangles.size()) d.triangle_refs.clear();
  for (const auto& e : m.edge)
    for (Index v : e) d.boundary_edges.push_back(static_cast<std::uint32_t>(v));
  if (m.edge_ref.size() == m.edge.size())
    d.boundary_edge_refs.assign(m.edge_ref.begin(), m.edge_ref.end());
  for (Index c : m.corners) d.corners.push_back(static_cast<std::uint32_t>(c));
}

// The job, or a Status with the exit code to use.
struct Built {
  client::Job job;
  std::shared_ptr<const MetricField> local_field;  // for the picture's colours, when known
};

Expected<Built> build_job(const AdaptCliOptions& o) {
  Built b;
  client::Job& job = b.job;
  Index nv = 4;
  if (!o.mesh.empty()) {
    AMESH_ASSIGN_OR_RETURN(Mesh m, io::read_mesh(o.mesh));
    append_mesh(m, job.mesh);
    nv = m.num_vertices();
  } else {
    job.mesh.xy = {0, 0, 1, 0, 1, 1, 0, 1};
    job.mesh.boundary_edges = {0, 1, 1, 2, 2, 3, 3, 0};
    job.mesh.boundary_edge_refs = {1, 2, 3, 4};
    job.mesh.corners = {0, 1, 2, 3};
  }
  if (!o.field_sol.empty()) {
    auto sol = io::read_sol(o.field_sol, nv);
    if (!sol) return sol.status().with_context(o.field_sol);
    for (const io::Field& f : sol->fields)
      if (f.type == io::FieldType::kScalar) job.fields.push_back({f.name, f.values});
    if (job.fields.empty())
      return invalid_argument(o.field_sol + ": no scalar field (SolAtVertices type 1)");
  }
  auto* metric = job.header.mutable_metric();
  if (!o.case_name.empty()) {
    AMESH_ASSIGN_OR_RETURN(auto params, parse_params(o.params));
    if (o.eps) params["eps"] = *o.eps;
    if (o.scale) params["scale"] = *o.scale;
    auto* a = metric->mutable_analytic();
    a->set_name(o.case_name);
    for (const auto& [k, v] : params) (*a->mutable_params())[k] = v;
    auto field = make_analytic_field(o.case_name, params);
    if (field) b.local_field = *field;
  } else if (!o.metric_sol.empty()) {
    auto sol = io::read_sol(o.metric_sol, nv);
    if (!sol) return sol.status().with_context(o.metric_sol);
    const io::Field* tensor = nullptr;
    for (const io::Field& f : sol->fields)
      if (f.type == io::FieldType::kTensor && tensor == nullptr) tensor = &f;
    if (tensor == nullptr)
      return invalid_argument(o.metric_sol + ": no metric field (type 3, m11 m12 m22)");
    job.metric = tensor->values;
    metric->mutable_per_vertex();
  } else {
    auto* f = metric->mutable_from_field();
    f->set_field(o.field_name.empty() ? job.fields.front().name : o.field_name);
    f->set_norm(std::isinf(o.norm) || o.norm == 0 ? std::numeric_limits<double>::infinity()
                                                  : o.norm);
    f->set_complexity(o.complexity);
    f->set_hmin(o.field_hmin);
    f->set_hmax(o.field_hmax);
  }
  if (!o.interpolation.empty()) {
    AMESH_ASSIGN_OR_RETURN(const MetricInterpolation mode,
                           parse_metric_interpolation(o.interpolation));
    metric->set_interpolation(
        mode == MetricInterpolation::kLogEuclidean   ? v1::METRIC_INTERPOLATION_LOG_EUCLIDEAN
        : mode == MetricInterpolation::kLinearMetric ? v1::METRIC_INTERPOLATION_LINEAR_METRIC
                                                     : v1::METRIC_INTERPOLATION_LINEAR_SIZE);
  }
  if (o.sample_gradation) metric->set_sample_gradation(*o.sample_gradation);
  if (o.transfer_all)
    for (const client::Field& f : job.fields) job.header.add_transfer_fields(f.name);
  for (const std::string& t : o.transfer) job.header.add_transfer_fields(t);

  auto* opt = job.header.mutable_options();
  opt->set_placement(o.placement == "advancing-front" ? v1::PLACEMENT_ADVANCING_FRONT
                                                      : v1::PLACEMENT_ADVANCING_POINT);
  opt->set_aligned(!o.no_align);
  opt->set_smoothing(o.smooth);
  if (o.no_bend_limit) opt->set_bend_limit(false);
  if (o.equilateral_below) opt->set_equilateral_below(*o.equilateral_below);
  opt->set_quad_dominant(o.quads);
  opt->set_gradation(o.gradation);
  opt->set_hmin(o.hmin);
  opt->set_hmax(o.hmax);
  opt->set_max_vertices(o.max_vertices);
  opt->set_corner_angle_deg(o.corner_angle);
  if (o.hausd) opt->set_hausd(*o.hausd);
  opt->set_reconstruct(o.reconstruct);
  if (o.ridge_angle) opt->set_ridge_angle_deg(*o.ridge_angle);
  if (!o.geometry.empty()) {
    auto g = client::read_geometry_file(o.geometry);
    if (!g) {
      return g.error().code == grpc::StatusCode::NOT_FOUND ? not_found(g.error().message)
                                                           : parse_error(g.error().message);
    }
    *job.header.mutable_geometry() = std::move(*g);
  }
  if (o.chunk_kb > 0) {
    job.header.set_output_chunk_bytes(static_cast<std::uint32_t>(o.chunk_kb) * 1024u);
    job.upload_chunk_bytes = static_cast<std::size_t>(o.chunk_kb) * 1024u;
  }
  job.header.set_request_id(o.request_id);
  return b;
}

// --- result -> files -----------------------------------------------------------------------------

Mesh to_core_mesh(const client::MeshData& d) {
  Mesh m;
  m.xy.resize(d.num_vertices());
  for (std::size_t i = 0; i < m.xy.size(); ++i) m.xy[i] = {d.xy[2 * i], d.xy[2 * i + 1]};
  m.vertex_ref.assign(d.vertex_refs.begin(), d.vertex_refs.end());
  m.tri.resize(d.num_triangles());
  for (std::size_t t = 0; t < m.tri.size(); ++t)
    for (int j = 0; j < 3; ++j) m.tri[t][j] = static_cast<Index>(d.triangles[3 * t + j]);
  m.tri_ref.assign(d.triangle_refs.begin(), d.triangle_refs.end());
  m.quad.resize(d.num_quads());
  for (std::size_t q = 0; q < m.quad.size(); ++q)
    for (int j = 0; j < 4; ++j) m.quad[q][j] = static_cast<Index>(d.quads[4 * q + j]);
  m.quad_ref.assign(d.quad_refs.begin(), d.quad_refs.end());
  m.edge.resize(d.num_boundary_edges());
  for (std::size_t e = 0; e < m.edge.size(); ++e)
    for (int j = 0; j < 2; ++j) m.edge[e][j] = static_cast<Index>(d.boundary_edges[2 * e + j]);
  m.edge_ref.assign(d.boundary_edge_refs.begin(), d.boundary_edge_refs.end());
  for (std::uint32_t c : d.corners) m.corners.push_back(static_cast<Index>(c));
  return m;
}

// OUT.mesh -> OUT.sol
std::string sol_beside(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + ".sol";
  return path.substr(0, dot) + ".sol";
}

int exit_code_of(const client::Error& e) {
  switch (e.code) {
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::NOT_FOUND:
    case grpc::StatusCode::OUT_OF_RANGE:
      return kExitInput;
    case grpc::StatusCode::CANCELLED:
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return kExitCancelled;
    default:
      return kExitFailure;
  }
}

// A one-line progress bar on stderr (only when it is a terminal).
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled) {}
  void update(const v1::Progress& p) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (p.stage() == stage_ && now - last_ < std::chrono::milliseconds(80)) return;
    last_ = now;
    stage_ = p.stage();
    const int width = 24;
    const int filled = static_cast<int>(std::lround(std::clamp(p.fraction(), 0.0, 1.0) * width));
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(static_cast<std::size_t>(width), '-');
    std::fprintf(stderr, "\r\x1b[K%-11s [%s] %3.0f%%  %llu vertices  %.1f s", p.stage().c_str(),
                 bar.c_str(), 100.0 * p.fraction(), static_cast<unsigned long long>(p.vertices()),
                 p.elapsed_seconds());
    std::fflush(stderr);
    shown_ = true;
  }
  void finish() {
    if (shown_) std::fprintf(stderr, "\r\x1b[K");
    shown_ = false;
  }

 private:
  bool enabled_;
  bool shown_ = false;
  std::string stage_;
  std::chrono::steady_clock::time_point last_{};
};

int run_adapt(const AdaptCliOptions& o, int verbosity) {
  auto built = build_job(o);
  if (!built) return fail(kCmd, "bad input", built.status(), input_exit_code(built.status()));
  const client::Job& job = built->job;
  for (const std::string& t : o.transfer) {
    bool known = false;
    for (const client::Field& f : job.fields) known |= f.name == t;
    if (!known)
      return fail(kCmd,
                  "--transfer " + t + ": no such field in --field" +
                      (o.field_sol.empty() ? " (none given)" : " " + o.field_sol),
                  kExitInput);
  }

  ProgressBar bar(!o.quiet && isatty(STDERR_FILENO));
  auto on_progress = [&bar](const v1::Progress& p) { bar.update(p); };
  auto cancel = [] { return interrupted(); };
  client::Deadline deadline;
  if (o.timeout > 0)
    deadline = std::chrono::system_clock::now() +
               std::chrono::duration_cast<std::chrono::system_clock::duration>(
                   std::chrono::duration<double>(o.timeout));

  client::Result<client::AdaptOutput> out = client::Error();
  std::string where;
  if (o.local) {
    where = "local";
    server::LocalOptions lo;
    if (o.max_vertices > 0)
      lo.limits.max_vertices = std::max(lo.limits.max_vertices, o.max_vertices);
    out = server::adapt_in_process(job, lo, on_progress, cancel);
  } else {
    where = o.server;
    client::Connection c = o.conn;
    c.target = o.server;
    auto cl = client::connect(c);
    if (!cl) return fail(kCmd, cl.error().to_string(), kExitUsage);
    out = cl->adapt(job, on_progress, deadline, cancel);
  }
  bar.finish();
  if (!out) {
    const client::Error& e = out.error();
    std::string msg = (o.local ? "" : "server " + o.server + ": ") + e.to_string();
    for (std::size_t i = 1; i < e.violations.size(); ++i)
      msg += "\n  " + e.violations[i].field + ": " + e.violations[i].description;
    return fail(kCmd, msg, exit_code_of(e));
  }

  const Mesh mesh = to_core_mesh(out->mesh);
  QualityReport report = server::from_proto(out->report);
  std::vector<io::Field> fields;
  for (const client::Field& f : out->fields)
    fields.push_back({f.name, io::FieldType::kScalar, f.values});

  if (!o.out.empty()) {
    if (Status st = io::write_mesh(mesh, o.out, fields); !st.ok())
      return fail(kCmd, "cannot write " + o.out, st, kExitFailure);
    if (!fields.empty()) {
      io::Solution sol;
      sol.num_vertices = mesh.num_vertices();
      sol.fields = fields;
      const std::string sp = sol_beside(o.out);
      if (Status st = io::write_sol(sol, sp); !st.ok())
        return fail(kCmd, "cannot write " + sp, st, kExitFailure);
    }
  }
  if (!o.stats.empty()) {
    if (Status st = write_text_file(o.stats, to_json(report) + "\n"); !st.ok())
      return fail(kCmd, "cannot write the statistics", st, kExitFailure);
  }
  if (!o.picture.empty()) {
    PictureOptions po;
    po.colour =
        built->local_field ? PictureOptions::Colour::kQuality : PictureOptions::Colour::kMaxAngle;
    po.field = built->local_field.get();
    po.title = (o.case_name.empty() ? o.mesh : "case " + o.case_name) + ", " +
               std::to_string(mesh.num_vertices()) + " vertices";
    if (Status st = write_svg(mesh, report, o.picture, po); !st.ok())
      return fail(kCmd, "cannot write the picture", st, kExitFailure);
  }

  if (o.json) {
    nlohmann::ordered_json j;
    j["mode"] = o.local ? "local" : "remote";
    j["server"] = o.local ? nlohmann::ordered_json() : nlohmann::ordered_json(o.server);
    j["request_id"] = out->request_id;
    j["vertices"] = mesh.num_vertices();
    j["triangles"] = mesh.num_triangles();
    j["quads"] = mesh.num_quads();
    j["boundary_edges"] = mesh.num_edges();
    j["output"] = o.out.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(o.out);
    nlohmann::ordered_json names = nlohmann::ordered_json::array();
    for (const auto& f : out->fields) names.push_back(f.name);
    j["fields"] = names;
    j["warnings"] = out->warnings;
    j["seconds"] = out->stats.seconds;
    j["bytes_sent"] = out->stats.bytes_sent;
    j["bytes_received"] = out->stats.bytes_received;
    j["messages_received"] = out->stats.messages_received;
    j["report"] = nlohmann::ordered_json::parse(to_json(report));
    std::cout << j.dump(1) << "\n";
  } else {
    std::cout << "adapted (" << where << "): " << mesh.num_vertices() << " vertices, "
              << mesh.num_triangles() << " triangles, " << mesh.num_quads() << " quads in "
              << out->stats.seconds << " s\n";
    for (const std::string& w : out->warnings) std::cout << "warning: " << w << "\n";
    std::cout << to_text(report);
  }
  if (verbosity > 0)
    std::cerr << "amesh adapt: sent " << out->stats.bytes_sent << " B in "
              << out->stats.messages_sent << " messages, received " << out->stats.bytes_received
              << " B in " << out->stats.messages_received << " messages\n";
  return kExitOk;
}

}  // namespace

void register_adapt(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<AdaptCliOptions>();
  auto* sub = app.add_subcommand(
      "adapt",
      "Adapt a mesh to a metric on an amesh server (--server, the default) or in this process "
      "(--local); writes the mesh, the statistics and a picture");
  sub->footer(kExitCodesHelp);
  // Where.
  auto* server = sub->add_option("--server", o->server,
                                 "server target (host:port, dns:///..., "
                                 "ipv4:a:p,b:p)")
                     ->envname("AMESH_SERVER")
                     ->capture_default_str();
  sub->add_flag("--local", o->local, "run in this process instead of on a server")
      ->excludes(server);
  add_connection_options(sub, o->conn);
  sub->add_option("--timeout", o->timeout, "deadline in seconds (0 = none)")
      ->check(CLI::NonNegativeNumber);
  // Inputs.
  sub->add_option("--mesh", o->mesh, "domain / background mesh (.mesh .meshb .msh)");
  auto* cs = sub->add_option("--case", o->case_name,
                             "analytic metric: cross, circle, diag, chi, uniform, isotropic_ramp");
  sub->add_option("--eps", o->eps, "eps of a Hessian case (diag, chi)")->needs(cs);
  sub->add_option("--scale", o->scale, "metric scale (divides eps for diag/chi)")->needs(cs);
  sub->add_option("--param", o->params, "other case parameter, key=value (repeatable)")->needs(cs);
  auto* ms = sub->add_option("--metric", o->metric_sol,
                             "metric tensors per vertex of --mesh (.sol, type 3)");
  auto* fs = sub->add_option("--field", o->field_sol,
                             "scalar fields per vertex of --mesh (.sol): the metric source when "
                             "no --case/--metric, and the fields to --transfer");
  sub->add_option("--interpolation", o->interpolation,
                  "how a per-vertex metric (--metric or --field) is interpolated between the "
                  "vertices of --mesh: linear-size (default), log-euclidean, linear-metric")
      ->check(CLI::IsMember({"linear-size", "log-euclidean", "linear-metric"}));
  sub->add_option("--sample-gradation", o->sample_gradation,
                  "gradation of a per-vertex metric (--metric or --field) on --mesh before it is "
                  "interpolated: widens features thinner than --mesh resolves (> 1; 0 = off; "
                  "default 2)");
  sub->add_option("--field-name", o->field_name,
                  "field of --field to derive the metric from "
                  "(default: the first)");
  sub->add_option("--norm", o->norm, "Lp norm of the field metric (0 or inf = L-infinity)")
      ->capture_default_str();
  sub->add_option("--complexity", o->complexity, "target complexity (~ vertex count)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--field-hmin", o->field_hmin, "smallest size of the field metric");
  sub->add_option("--field-hmax", o->field_hmax, "largest size of the field metric");
  sub->add_option("--transfer", o->transfer,
                  "field of --field to interpolate onto the new mesh "
                  "(repeatable)")
      ->needs(fs);
  sub->add_flag("--transfer-all", o->transfer_all, "transfer every field of --field")->needs(fs);
  cs->excludes(ms);
  ms->needs("--mesh");
  fs->needs("--mesh");
  // Generator options.
  sub->add_option("--placement", o->placement, "advancing-point or advancing-front")
      ->check(CLI::IsMember({"advancing-point", "advancing-front"}))
      ->capture_default_str();
  sub->add_flag("--no-align", o->no_align, "place along the front normal, not the eigenvectors");
  sub->add_flag("--smooth", o->smooth,
                "metric-aware smoothing (off by default: it costs alignment)");
  sub->add_flag("--quads", o->quads, "quad-dominant: merge right-angle triangle pairs");
  sub->add_flag("--no-bend-limit", o->no_bend_limit,
                "keep the metric's long size where its directions turn fast (curved layers)");
  sub->add_option("--gradation", o->gradation, "metric gradation (> 1; 0 = off)");
  sub->add_option("--equilateral-below", o->equilateral_below,
                  "advancing-point: equilateral triangles where the metric's anisotropy is below "
                  "this (default 2; 0 = off, right triangles everywhere; --quads: off)");
  sub->add_option("--hmin", o->hmin, "clip metric sizes from below");
  sub->add_option("--hmax", o->hmax, "clip metric sizes from above");
  sub->add_option("--max-vertices", o->max_vertices, "output vertex cap (0 = the server's)");
  sub->add_option("--corner-angle", o->corner_angle,
                  "boundary turns sharper than this (degrees) "
                  "are corners (0 = 30)");
  // Geometry.
  auto* geom = sub->add_option("--geometry", o->geometry,
                               "the domain's true boundary: segments, arcs, circles, splines "
                               "(text format of docs/geometry.md); new boundary points go on "
                               "its curves");
  sub->add_option("--hausd", o->hausd,
                  "curves only: largest distance of a boundary edge from its curve (< 0 or "
                  "unset: 0.01 x the domain's diagonal; 0 = off)");
  sub->add_flag("--reconstruct", o->reconstruct,
                "without --geometry: rebuild curves from the boundary of --mesh (cubic splines "
                "between ridges) and put new boundary points on them")
      ->excludes(geom);
  sub->add_option("--ridge-angle", o->ridge_angle,
                  "--reconstruct: boundary turns sharper than this (degrees) are ridges "
                  "(default 45)")
      ->check(CLI::Range(0.0, 180.0));
  // Outputs.
  sub->add_option("-o,--out", o->out, "output mesh (.mesh .meshb .msh .vtu)");
  sub->add_option("--stats", o->stats, "write the quality report (JSON)");
  sub->add_option("--picture", o->picture, "write an SVG picture (mesh + angle histogram)");
  sub->add_flag("--json", o->json, "print a JSON summary with the report on stdout");
  sub->add_flag("-q,--quiet", o->quiet, "no progress bar");
  sub->add_option("--chunk-kb", o->chunk_kb, "upload / download chunk size in KiB (0 = 256)")
      ->check(CLI::Range(0, 3072));
  sub->add_option("--request-id", o->request_id, "id echoed in the server's logs");
  sub->callback([o, sub, &ctx] {
    const int sources = !o->case_name.empty() + !o->metric_sol.empty() +
                        (o->case_name.empty() && o->metric_sol.empty() && !o->field_sol.empty());
    if (sources == 0) {
      ctx.exit_code = fail(kCmd,
                           "a metric is needed: --case NAME, --metric BG.sol or --field "
                           "F.sol (with --mesh)",
                           kExitUsage);
      std::cerr << sub->help();
      return;
    }
    if (!o->out.empty()) {
      auto fmt = io::format_from_path(o->out);
      if (!fmt || *fmt == io::Format::kSol || *fmt == io::Format::kSolBinary) {
        ctx.exit_code =
            fail(kCmd, "-o " + o->out + ": use .mesh, .meshb, .msh or .vtu", kExitUsage);
        return;
      }
    }
    ctx.exit_code = run_adapt(*o, ctx.verbosity);
  });
}

}  // namespace amesh::cli
