// The solver's adaptation loop (amesh/client/loop.h): solve, adapt from the solution, repeat.
#include "amesh/client/loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

namespace amesh::client {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Error invalid(const std::string& what) { return Error(grpc::StatusCode::INVALID_ARGUMENT, what); }

bool relatively_close(double a, double b, double tol) {
  if (tol <= 0.0) return false;
  const double scale = std::max(std::abs(a), std::abs(b));
  return scale == 0.0 || std::abs(a - b) <= tol * scale;
}

}  // namespace

double loop_complexity(const LoopOptions& options, int k) {
  if (k >= 0 && static_cast<std::size_t>(k) < options.complexity_schedule.size())
    return options.complexity_schedule[static_cast<std::size_t>(k)];
  return options.complexity * std::pow(options.complexity_factor, k);
}

Result<Job> make_adapt_job(const MeshData& mesh, const std::vector<Field>& fields,
                           const LoopOptions& options, double complexity, int k) {
  if (mesh.num_triangles() == 0) return invalid("adapt_loop: the mesh has no triangles");
  if (!(complexity > 0.0) || !std::isfinite(complexity))
    return invalid("adapt_loop: complexity of adaptation " + std::to_string(k) +
                   " is not a positive number");
  const std::size_t nv = mesh.num_vertices();
  for (const Field& f : fields) {
    if (f.values.size() != nv)
      return invalid("adapt_loop: field '" + f.name + "' has " + std::to_string(f.values.size()) +
                     " values for " + std::to_string(nv) + " vertices");
  }
  if (fields.empty()) return invalid("adapt_loop: the solver returned no field");
  std::string metric_field = options.metric_field.empty() ? fields[0].name : options.metric_field;
  bool found = false;
  for (const Field& f : fields) found = found || f.name == metric_field;
  if (!found) return invalid("adapt_loop: no solver field named '" + metric_field + "'");
  for (const std::string& t : options.transfer_fields) {
    bool have = false;
    for (const Field& f : fields) have = have || f.name == t;
    if (!have) return invalid("adapt_loop: transfer field '" + t + "' is not a solver field");
  }

  Job job;
  job.mesh.xy = mesh.xy;
  job.mesh.vertex_refs = mesh.vertex_refs;
  job.mesh.triangles = mesh.triangles;
  job.mesh.triangle_refs = mesh.triangle_refs;
  job.mesh.boundary_edges = mesh.boundary_edges;
  job.mesh.boundary_edge_refs = mesh.boundary_edge_refs;
  job.mesh.corners = mesh.corners;
  job.fields = fields;
  v1::FieldMetric* fm = job.header.mutable_metric()->mutable_from_field();
  *fm = options.metric;
  fm->set_field(metric_field);
  fm->set_complexity(complexity);
  *job.header.mutable_options() = options.adapt;
  if (options.geometry.loops_size() > 0) *job.header.mutable_geometry() = options.geometry;
  for (const std::string& t : options.transfer_fields) job.header.add_transfer_fields(t);
  job.header.set_request_id(options.request_id_prefix + "-" + std::to_string(k));
  return job;
}

Result<LoopResult> adapt_loop(const AdaptCallFn& adapt, MeshData initial, const SolveFn& solve,
                              const LoopOptions& options, const IterationFn& on_iteration) {
  if (options.iterations < 1) return invalid("adapt_loop: iterations must be >= 1");
  if (!solve) return invalid("adapt_loop: no solver");
  if (initial.num_triangles() == 0) return invalid("adapt_loop: the initial mesh has no triangles");

  LoopResult out;
  out.mesh = std::move(initial);
  std::vector<Field> transferred;
  IterationReport next;  // what is known of the mesh about to be solved on
  for (int k = 0; k < options.iterations; ++k) {
    IterationReport it = std::move(next);
    next = IterationReport{};
    it.iteration = k;
    it.vertices = out.mesh.num_vertices();
    it.triangles = out.mesh.num_triangles();

    const auto t_solve = Clock::now();
    SolveInput in;
    in.iteration = k;
    in.mesh = &out.mesh;
    in.transferred = &transferred;
    Result<SolveOutput> sol = solve(in);
    if (!sol) return sol.error();
    it.solve_seconds = since(t_solve);
    it.error_estimate = sol->error_estimate;
    out.fields = std::move(sol->fields);
    out.history.push_back(it);
    if (on_iteration) on_iteration(out.history.back());

    if (k > 0) {
      const IterationReport& prev = out.history[out.history.size() - 2];
      if (relatively_close(static_cast<double>(prev.vertices), static_cast<double>(it.vertices),
                           options.settle_vertices) &&
          prev.error_estimate > 0.0 && it.error_estimate > 0.0 &&
          relatively_close(prev.error_estimate, it.error_estimate, options.settle_error)) {
        out.stop_reason = "settled";
        return out;
      }
    }
    if (k + 1 == options.iterations) break;

    const double complexity = loop_complexity(options, k);
    Result<Job> job = make_adapt_job(out.mesh, out.fields, options, complexity, k);
    if (!job) return job.error();
    const auto t_adapt = Clock::now();
    Result<AdaptOutput> r = adapt(*job);
    if (!r) return r.error();
    if (r->mesh.num_triangles() == 0)
      return Error(grpc::StatusCode::DATA_LOSS, "adapt_loop: the server returned no triangles");
    next.complexity = complexity;
    next.adapt_seconds = since(t_adapt);
    next.quality = std::move(r->report);
    next.warnings = std::move(r->warnings);
    out.mesh = std::move(r->mesh);
    transferred = std::move(r->fields);
  }
  out.stop_reason = "iterations";
  return out;
}

Result<LoopResult> adapt_loop(const Client& client, MeshData initial, const SolveFn& solve,
                              const LoopOptions& options, const IterationFn& on_iteration) {
  const double timeout = options.adapt_timeout_seconds;
  AdaptCallFn call = [&client, timeout](const Job& job) {
    Deadline deadline;
    if (timeout > 0.0)
      deadline = std::chrono::system_clock::now() +
                 std::chrono::duration_cast<std::chrono::system_clock::duration>(
                     std::chrono::duration<double>(timeout));
    return client.adapt(job, {}, deadline);
  };
  return adapt_loop(call, std::move(initial), solve, options, on_iteration);
}

MeshData structured_rectangle(int nx, int ny, double x0, double y0, double x1, double y1) {
  MeshData m;
  if (nx < 1 || ny < 1) return m;
  const auto id = [nx](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
  m.xy.reserve(2 * static_cast<std::size_t>(nx + 1) * static_cast<std::size_t>(ny + 1));
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      // The last row and column exactly at x1, y1.
      m.xy.push_back(i == nx ? x1 : x0 + (x1 - x0) * i / nx);
      m.xy.push_back(j == ny ? y1 : y0 + (y1 - y0) * j / ny);
    }
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const std::uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      m.triangles.insert(m.triangles.end(), {a, b, c, a, c, d});
    }
  }
  const auto edge = [&m](std::uint32_t a, std::uint32_t b, int ref) {
    m.boundary_edges.insert(m.boundary_edges.end(), {a, b});
    m.boundary_edge_refs.push_back(ref);
  };
  for (int i = 0; i < nx; ++i) edge(id(i, 0), id(i + 1, 0), 1);
  for (int j = 0; j < ny; ++j) edge(id(nx, j), id(nx, j + 1), 2);
  for (int i = nx; i > 0; --i) edge(id(i, ny), id(i - 1, ny), 3);
  for (int j = ny; j > 0; --j) edge(id(0, j), id(0, j - 1), 4);
  m.corners = {id(0, 0), id(nx, 0), id(nx, ny), id(0, ny)};
  return m;
}

}  // namespace amesh::client
