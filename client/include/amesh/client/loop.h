// File: amesh/client/loop.h
//
// The solver's adaptation loop: solve on the current mesh, send the mesh (as the background) and
// the solution (as a field) to the server, which derives the Lp metric from the recovered Hessian
// of the field (MetricSource.from_field), generates the adapted mesh and transfers the requested
// fields onto it; repeat with the next complexity of the schedule. Each iteration is reported
// (vertex count, complexity, the solver's error estimate, solve / adapt times) to a callback.
//
//   amesh::client::LoopOptions opt;
//   opt.iterations = 7;                 // solves; the server is called iterations - 1 times
//   opt.complexity = 500;               // the complexity of the first adaptation ...
//   opt.complexity_factor = 2.0;        // ... doubled each iteration
//   opt.metric.hmin = 1e-5;  opt.metric.hmax = 0.3;
//   opt.adapt.set_gradation(1.5);
//   auto solve = [](const amesh::client::SolveInput& in) -> amesh::client::Result<SolveOutput> {
//     SolveOutput out;
//     out.fields.push_back({"u", my_fem_solve(in.mesh)});   // fields[0] drives the metric
//     out.error_estimate = my_estimate();
//     return out;
//   };
//   auto r = amesh::client::adapt_loop(client, uniform_grid(10), solve, opt,
//                                      [](const amesh::client::IterationReport& it) { print(it);
//                                      });
//   if (!r) { std::cerr << r.error().to_string(); return 1; }
//   // r->mesh: the last mesh; r->history: one IterationReport per solve; r->stop_reason.
//
// The loop stops after `iterations` solves, or earlier when the solution has settled: the
// vertex count and the error estimate both changed by less than the tolerances between two
// consecutive iterations (meaningful with a constant complexity, complexity_factor = 1). A failed
// solve or adaptation ends the loop with that Error (the history so far is lost with it: use the
// callback to keep it). Depends on the client library only (no mesher, no linear algebra).
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "amesh/client/client.h"
#include "amesh/client/error.h"
#include "amesh/client/job.h"
#include "amesh/v1/mesh_adapter.pb.h"

namespace amesh::client {

// What the solver gets at each iteration.
struct SolveInput {
  int iteration = 0;               // 0-based
  const MeshData* mesh = nullptr;  // triangles, boundary edges with refs, corners
  // The fields of LoopOptions::transfer_fields interpolated from the previous mesh (empty on the
  // first iteration): an initial guess, or the state of a time-dependent solver.
  const std::vector<Field>* transferred = nullptr;
};

// What the solver returns: one value per vertex of SolveInput::mesh for each field.
struct SolveOutput {
  // fields[0] (or the one named LoopOptions::metric_field) drives the metric; all are sent.
  std::vector<Field> fields;
  // Any scalar measure of the error (an a posteriori estimate, or the exact error of a
  // manufactured solution); used for the settle test and reported. <= 0: unknown.
  double error_estimate = 0.0;
};

using SolveFn = std::function<Result<SolveOutput>(const SolveInput&)>;
// One Adapt call; the default is Client::adapt (a test can fake the server).
using AdaptCallFn = std::function<Result<AdaptOutput>(const Job&)>;

struct LoopOptions {
  int iterations = 6;  // solves (>= 1); the server is called at most iterations - 1 times
  // Complexity of adaptation k (0-based): complexity_schedule[k] when the schedule has that
  // entry, else complexity * complexity_factor^k.
  double complexity = 1000.0;
  double complexity_factor = 2.0;
  std::vector<double> complexity_schedule;

  // The metric from the field: norm p (0 = 2), hmin, hmax, max_anisotropy (0 = the server's
  // defaults). complexity is overwritten by the schedule, field by metric_field.
  v1::FieldMetric metric;
  std::string metric_field;                  // empty: the first field the solver returns
  v1::AdaptOptions adapt;                    // placement, gradation, smoothing, max_vertices, ...
  std::vector<std::string> transfer_fields;  // solver fields to interpolate onto the new mesh
  // The domain's true boundary (geometry_text.h reads one), sent with every call so that new
  // boundary points go on its curves: a curved wall then survives any number of adaptations.
  // Empty: the mesh's own boundary is the domain (adapt.reconstruct rebuilds curves from it).
  v1::Geometry geometry;

  // Settled: |dN| / N < settle_vertices and |de| / e < settle_error between two iterations.
  // Either <= 0 disables the test.
  double settle_vertices = 0.02;
  double settle_error = 0.02;

  // Per Adapt call; 0 = no deadline.
  double adapt_timeout_seconds = 300.0;
  std::string request_id_prefix = "adapt-loop";  // request ids "<prefix>-<k>"
};

struct IterationReport {
  int iteration = 0;         // 0-based
  std::size_t vertices = 0;  // of the mesh solved on
  std::size_t triangles = 0;
  double complexity = 0.0;      // requested for the mesh solved on (0 for the initial mesh)
  double error_estimate = 0.0;  // the solver's
  double solve_seconds = 0.0;
  double adapt_seconds = 0.0;         // the Adapt call that made this mesh (0 for the initial one)
  v1::QualityReport quality;          // of this mesh (empty for the initial one)
  std::vector<std::string> warnings;  // the server's, for this mesh
};

struct LoopResult {
  MeshData mesh;              // the last mesh solved on
  std::vector<Field> fields;  // the last solution
  std::vector<IterationReport> history;
  std::string stop_reason;  // "iterations" or "settled"
};

using IterationFn = std::function<void(const IterationReport&)>;

// Complexity of adaptation k under `options` (see LoopOptions).
double loop_complexity(const LoopOptions& options, int k);

// The Job of one adaptation: `mesh` as the background and the domain (its boundary edges, refs
// and corners), `fields` sent, the metric from the metric field with `complexity`.
// INVALID_ARGUMENT when the mesh has no triangles, a field's size is not the vertex count, or the
// metric field is missing.
Result<Job> make_adapt_job(const MeshData& mesh, const std::vector<Field>& fields,
                           const LoopOptions& options, double complexity, int k);

Result<LoopResult> adapt_loop(const AdaptCallFn& adapt, MeshData initial, const SolveFn& solve,
                              const LoopOptions& options, const IterationFn& on_iteration = {});
// Through a server: Client::adapt with options.adapt_timeout_seconds.
Result<LoopResult> adapt_loop(const Client& client, MeshData initial, const SolveFn& solve,
                              const LoopOptions& options, const IterationFn& on_iteration = {});

// A structured triangulation of [x0, x1] x [y0, y1] with nx x ny cells (each split along its
// diagonal from the lower left), boundary edges with refs 1 (bottom), 2 (right), 3 (top),
// 4 (left) and the four corners: the usual first mesh of a loop. Empty for nx or ny < 1.
MeshData structured_rectangle(int nx, int ny, double x0 = 0.0, double y0 = 0.0, double x1 = 1.0,
                              double y1 = 1.0);

}  // namespace amesh::client
