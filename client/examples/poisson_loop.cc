// amesh_poisson_loop: a P1 finite-element solver that adapts its mesh through a running
// amesh-server (the client library's adapt_loop): -Δu = f on the unit square with the
// manufactured solution u = tanh(100 (y - 0.5 - 0.25 sin 2πx)), Dirichlet u = exact on the
// boundary. Each iteration solves on the current mesh, prints N, the L2 and H1 errors and the
// times, and sends the mesh and u_h to the server, which returns the mesh adapted to the L2
// (p = 2) metric of u_h's recovered Hessian with the next complexity (doubling).
//
//   amesh-server --listen 127.0.0.1:50051 &
//   amesh_poisson_loop --server 127.0.0.1:50051 --iterations 8 --complexity 500 --uniform
//                      --csv convergence.csv --mesh-out final_mesh.txt
//
// --uniform also solves on structured grids with the same vertex counts (the comparison), and
// the summary gives the log-log slope of the L2 error over the last four iterations and the
// adapted / uniform ratios. Exit codes: 0 done, 1 a solve or an adaptation failed, 2 bad flags,
// 3 connection settings unusable.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "amesh/client/connection.h"
#include "amesh/client/loop.h"
#include "poisson/fem.h"

namespace {

using amesh::client::MeshData;
using Clock = std::chrono::steady_clock;

struct Row {
  std::string kind;  // "adapted" or "uniform"
  int iteration = 0;
  std::size_t vertices = 0, triangles = 0;
  double complexity = 0.0, l2 = 0.0, h1 = 0.0;
  double l2_interp = 0.0;  // ||u - I_h u||_L2: the P1 interpolant of the exact solution
  double solve_seconds = 0.0, adapt_seconds = 0.0;
};

// Least-squares slope of log(e) against log(n).
double loglog_slope(const std::vector<Row>& rows) {
  const double m = static_cast<double>(rows.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const Row& r : rows) {
    const double x = std::log(static_cast<double>(r.vertices)), y = std::log(r.l2);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

bool write_mesh(const std::string& path, const MeshData& m, const std::vector<double>& u) {
  std::ofstream out(path);
  if (!out) return false;
  // Plain text: "nv nt", then nv lines "x y u", then nt lines "a b c" (0-based).
  out.precision(17);
  out << m.num_vertices() << " " << m.num_triangles() << "\n";
  for (std::size_t v = 0; v < m.num_vertices(); ++v)
    out << m.xy[2 * v] << " " << m.xy[2 * v + 1] << " " << (v < u.size() ? u[v] : 0.0) << "\n";
  for (std::size_t t = 0; t < m.num_triangles(); ++t)
    out << m.triangles[3 * t] << " " << m.triangles[3 * t + 1] << " " << m.triangles[3 * t + 2]
        << "\n";
  return static_cast<bool>(out);
}

void print_row(const Row& r) {
  std::printf("%-8s %3d %8zu %9.0f %12.4e %12.4e %8.3f %8.3f %8.3f\n", r.kind.c_str(), r.iteration,
              r.vertices, r.complexity, r.l2, r.h1, r.solve_seconds, r.adapt_seconds,
              r.solve_seconds + r.adapt_seconds);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"P1 FEM Poisson solver adapted through amesh-server (tanh layer)"};
  amesh::client::Connection conn;
  amesh::client::LoopOptions opt;
  opt.iterations = 8;
  opt.complexity = 500;
  opt.complexity_factor = 2.0;
  opt.settle_vertices = 0.0;  // a doubling schedule never settles: run every iteration
  int start_cells = 10;
  double gradation = 1.5, hmin = 1e-5, hmax = 0.3, norm = 2.0, sharpness = 100.0, phase = 0.0;
  bool uniform = false, quality = false, exact_metric = false;
  std::string csv_path, mesh_path, mesh_prefix;
  app.add_option("--server", conn.target, "amesh-server target")->capture_default_str();
  app.add_option("--token-file", conn.token_file, "bearer token file");
  app.add_option("--tls-ca", conn.tls_ca, "CA of the server certificate (enables TLS)");
  app.add_option("--iterations", opt.iterations, "solves (adaptations + 1)")
      ->capture_default_str()
      ->check(CLI::Range(1, 30));
  app.add_option("--complexity", opt.complexity, "complexity of the first adaptation")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--factor", opt.complexity_factor, "complexity growth per iteration")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--start-cells", start_cells, "the first mesh: n x n cells, 2 triangles each")
      ->capture_default_str()
      ->check(CLI::Range(1, 2000));
  app.add_option("--norm", norm, "p of the Lp metric")->capture_default_str();
  app.add_option("--gradation", gradation, "metric gradation (0 = off)")->capture_default_str();
  app.add_option("--hmin", hmin, "smallest size")->capture_default_str();
  app.add_option("--hmax", hmax, "largest size")->capture_default_str();
  app.add_option("--sharpness", sharpness, "k of u = tanh(k (y - 0.5 - 0.25 sin 2 pi x))")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--phase", phase,
                 "u = tanh(k (y - 0.5 - 0.25 sin(2 pi x + phase))); pi/2: the layer meets the "
                 "walls at right angles")
      ->capture_default_str();
  app.add_flag("--uniform", uniform, "also solve on structured grids with the same N");
  app.add_flag("--quality", quality,
               "ask for the quality report and print the metric edge lengths");
  app.add_flag("--exact-metric", exact_metric,
               "diagnostic: adapt to the interpolant of the exact u instead of u_h");
  app.add_option("--csv", csv_path, "write every row (adapted and uniform) as CSV");
  app.add_option("--mesh-out", mesh_path, "write the last adapted mesh and u_h (text)");
  app.add_option("--mesh-prefix", mesh_prefix, "write every mesh and u_h to <prefix><k>.txt");
  CLI11_PARSE(app, argc, argv);

  auto client = amesh::client::connect(conn);
  if (!client) {
    std::cerr << "amesh_poisson_loop: " << client.error().to_string() << "\n";
    return 3;
  }

  const amesh::examples::TanhLayer problem(sharpness, 0.5, 0.25, phase);
  opt.metric.set_norm(norm);
  opt.metric.set_hmin(hmin);
  opt.metric.set_hmax(hmax);
  opt.adapt.set_gradation(gradation);
  opt.adapt.set_skip_report(!quality);
  opt.request_id_prefix = "poisson-loop";
  if (exact_metric) opt.metric_field = "u_exact";

  std::vector<Row> rows;
  std::vector<double> last_error_seconds;
  std::printf("%-8s %3s %8s %9s %12s %12s %8s %8s %8s\n", "mesh", "it", "N", "C", "L2 error",
              "H1 error", "solve s", "adapt s", "total s");
  std::string failure;
  amesh::examples::ErrorNorms last_err;
  double last_interp = 0.0;
  auto solve = [&](const amesh::client::SolveInput& in)
      -> amesh::client::Result<amesh::client::SolveOutput> {
    amesh::examples::PoissonSolution s = amesh::examples::solve_poisson(*in.mesh, problem);
    if (!s.ok)
      return amesh::client::Error(
          grpc::StatusCode::INTERNAL,
          "solve on mesh " + std::to_string(in.iteration) + ": " + s.message);
    last_err = amesh::examples::error_norms(*in.mesh, s.u, problem);
    std::vector<double> iu(in.mesh->num_vertices());
    for (std::size_t v = 0; v < iu.size(); ++v)
      iu[v] = problem.u(in.mesh->xy[2 * v], in.mesh->xy[2 * v + 1]);
    last_interp = amesh::examples::error_norms(*in.mesh, iu, problem).l2;
    if (!mesh_prefix.empty()) {
      const std::string path = mesh_prefix + std::to_string(in.iteration) + ".txt";
      if (!write_mesh(path, *in.mesh, s.u))
        return amesh::client::Error(grpc::StatusCode::INTERNAL, "cannot write " + path);
    }
    amesh::client::SolveOutput out;
    out.fields.push_back({"u", std::move(s.u)});
    if (exact_metric) out.fields.push_back({"u_exact", iu});
    out.error_estimate = last_err.l2;  // a manufactured solution: the true error
    return out;
  };
  auto on_iteration = [&](const amesh::client::IterationReport& it) {
    Row r;
    r.kind = "adapted";
    r.iteration = it.iteration;
    r.vertices = it.vertices;
    r.triangles = it.triangles;
    r.complexity = it.complexity;
    r.l2 = last_err.l2;
    r.h1 = last_err.h1;
    r.l2_interp = last_interp;
    r.solve_seconds = it.solve_seconds;  // assembly, solve and the error norms
    r.adapt_seconds = it.adapt_seconds;
    rows.push_back(r);
    print_row(r);
    if (quality && it.quality.has_edge_length()) {
      const auto& l = it.quality.edge_length();
      const auto& q = it.quality.quality();
      const auto& al = it.quality.alignment();
      std::printf(
          "         metric edge lengths: mean %.3f median %.3f min %.3f max %.2f, %.1f%% in "
          "[1/sqrt2, sqrt2], %.2f%% > 2; quality mean %.3f min %.3f; aligned within 10 "
          "deg %.1f%% (mean deviation %.1f deg); ||u - I_h u|| %.4e\n",
          l.mean(), l.median(), l.min(), l.max(), l.pct_unit(), l.pct_gt_2(), q.mean(), q.min(),
          al.pct_within_10deg(), al.mean_dev_deg(), r.l2_interp);
    }
  };
  const MeshData start = amesh::client::structured_rectangle(start_cells, start_cells);
  auto result = amesh::client::adapt_loop(*client, start, solve, opt, on_iteration);
  if (!result) {
    std::cerr << "amesh_poisson_loop: " << result.error().to_string() << "\n";
    return 1;
  }

  std::vector<Row> adapted = rows;
  if (uniform) {
    for (const Row& a : adapted) {
      const int n = std::max(1, static_cast<int>(std::lround(std::sqrt(double(a.vertices)))) - 1);
      const MeshData grid = amesh::client::structured_rectangle(n, n);
      const auto t0 = Clock::now();
      amesh::examples::PoissonSolution s = amesh::examples::solve_poisson(grid, problem);
      if (!s.ok) {
        std::cerr << "amesh_poisson_loop: uniform " << n << "x" << n << ": " << s.message << "\n";
        return 1;
      }
      const amesh::examples::ErrorNorms e = amesh::examples::error_norms(grid, s.u, problem);
      Row r;
      r.kind = "uniform";
      r.iteration = a.iteration;
      r.vertices = grid.num_vertices();
      r.triangles = grid.num_triangles();
      r.l2 = e.l2;
      r.h1 = e.h1;
      std::vector<double> iu(grid.num_vertices());
      for (std::size_t v = 0; v < iu.size(); ++v)
        iu[v] = problem.u(grid.xy[2 * v], grid.xy[2 * v + 1]);
      r.l2_interp = amesh::examples::error_norms(grid, iu, problem).l2;
      r.solve_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      rows.push_back(r);
      print_row(r);
    }
  }

  std::printf("stop: %s after %zu iterations\n", result->stop_reason.c_str(), adapted.size());
  if (adapted.size() >= 4) {
    const std::vector<Row> last4(adapted.end() - 4, adapted.end());
    std::printf("L2 slope over the last four adapted iterations (N %zu..%zu): %.3f\n",
                last4.front().vertices, last4.back().vertices, loglog_slope(last4));
  }
  if (uniform) {
    for (std::size_t i = 0; i < adapted.size(); ++i) {
      const Row& u = rows[adapted.size() + i];
      std::printf("N %7zu: uniform / adapted L2 = %.2f, H1 = %.2f\n", adapted[i].vertices,
                  u.l2 / adapted[i].l2, u.h1 / adapted[i].h1);
    }
    std::vector<Row> uni(rows.begin() + static_cast<std::ptrdiff_t>(adapted.size()), rows.end());
    if (uni.size() >= 4) {
      const std::vector<Row> last4(uni.end() - 4, uni.end());
      std::printf("L2 slope of the uniform grids (same N): %.3f\n", loglog_slope(last4));
    }
  }

  if (!csv_path.empty()) {
    std::ofstream out(csv_path);
    out << "kind,iteration,vertices,triangles,complexity,l2,h1,solve_seconds,adapt_seconds,"
           "l2_interp\n";
    out.precision(10);
    for (const Row& r : rows)
      out << r.kind << "," << r.iteration << "," << r.vertices << "," << r.triangles << ","
          << r.complexity << "," << r.l2 << "," << r.h1 << "," << r.solve_seconds << ","
          << r.adapt_seconds << "," << r.l2_interp << "\n";
    if (!out) {
      std::cerr << "amesh_poisson_loop: cannot write " << csv_path << "\n";
      return 1;
    }
  }
  if (!mesh_path.empty() && !write_mesh(mesh_path, result->mesh, result->fields.front().values)) {
    std::cerr << "amesh_poisson_loop: cannot write " << mesh_path << "\n";
    return 1;
  }
  return 0;
}
