// amesh_bench: the paper's section-5 cases through the generator, one table.
//
//   amesh_bench                         # the full matrix (cases x metric source x placement ...)
//   amesh_bench --case chi --source exact --placement ap --aligned 1 --quads 0
//   amesh_bench --growth                # chi with eps / 4, 16, 64, 256
//   amesh_bench --out DIR               # also write each mesh (.mesh) and picture (.svg)
//
// Figures: vertices, % angles > 120/150/160, % in [70,100], mean metric edge length, % unit,
// mean quality, % anisotropic edges aligned within 10 deg, interpolation error (diag, chi),
// and seconds per stage. The same definitions as ../shared/eval/evaluate.py.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "amesh/generate/adapt.h"
#include "amesh/io/io.h"
#include "amesh/metric/analytic_field.h"
#include "amesh/quality/picture.h"
#include "interp_error.h"

namespace {

using namespace amesh;

struct Run {
  std::string name, source;
  Placement placement = Placement::kAdvancingPoint;
  bool aligned = true, quads = false;
  double eps_div = 1.0;
};

struct Row {
  Run run;
  bool ok = false;
  std::string error;
  QualityReport rep;
  bench::InterpError ie;
  bool has_ie = false;
  double seconds = 0;
  std::vector<StageTiming> stages;
};

Expected<std::shared_ptr<const MetricField>> field_for(const Run& r) {
  std::map<std::string, double> params;
  const bool hess = r.name == "diag" || r.name == "chi";
  if (r.eps_div != 1.0) params["scale"] = r.eps_div;
  if (r.source == "bg") {
    AMESH_ASSIGN_OR_RETURN(auto bg, make_sampled_background(r.name, params, 200));
    return std::shared_ptr<const MetricField>(bg);
  }
  (void)hess;
  return make_analytic_field(r.name, params);
}

std::string tag(const Run& r) {
  std::string s = r.name + "_" + r.source + "_" +
                  (r.placement == Placement::kAdvancingPoint ? "ap" : "af") +
                  (r.aligned ? "_aligned" : "_normal") + (r.quads ? "_quads" : "");
  if (r.eps_div != 1.0) s += "_x" + std::to_string(static_cast<int>(r.eps_div));
  return s;
}

Row run_one(const Run& r, const std::string& out_dir) {
  Row row;
  row.run = r;
  auto field = field_for(r);
  if (!field) {
    row.error = field.status().to_string();
    return row;
  }
  AdaptInput in{Domain::unit_square(), *field};
  AdaptOptions opt;
  opt.placement = r.placement;
  opt.aligned = r.aligned;
  opt.quad_dominant = r.quads;
  const auto t0 = std::chrono::steady_clock::now();
  auto res = adapt(in, opt);
  row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!res) {
    row.error = res.status().to_string();
    return row;
  }
  row.ok = true;
  // Quality against the EXACT metric, as evaluate.py does, whatever drove the generator.
  std::map<std::string, double> params;
  if (r.eps_div != 1.0) params["scale"] = r.eps_div;
  auto exact = make_analytic_field(r.name, params);
  row.rep = exact ? compute_quality(res->mesh, **exact) : res->report;
  row.stages = res->timings;
  if (auto f = analytic_function(r.name)) {
    row.ie = bench::interpolation_error(res->mesh, *f);
    row.has_ie = true;
  }
  if (!out_dir.empty()) {
    const std::string base = out_dir + "/" + tag(r);
    if (Status s = io::write_mesh(res->mesh, base + ".mesh"); !s.ok())
      std::fprintf(stderr, "%s\n", s.to_string().c_str());
    if (Status s = write_svg(res->mesh, row.rep, base + ".svg"); !s.ok())
      std::fprintf(stderr, "%s\n", s.to_string().c_str());
  }
  return row;
}

void print_header() {
  std::printf(
      "| run | vertices | %%>120 | %%>150 | %%>160 | %%[70,100] | mean l_M | %%l_M unit | max l_M "
      "| mean Q "
      "| %%aligned<=10 | L_inf | L2xN | seconds | stages (s) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
}

void print_row(const Row& w) {
  if (!w.ok) {
    std::printf("| %s | failed: %s |\n", tag(w.run).c_str(), w.error.c_str());
    return;
  }
  const QualityReport& q = w.rep;
  std::string stages;
  for (const StageTiming& s : w.stages) {
    char b[64];
    std::snprintf(b, sizeof b, "%s%s %.3f", stages.empty() ? "" : ", ", s.stage.c_str(), s.seconds);
    stages += b;
  }
  char ie[64] = "-";
  char ie2[64] = "-";
  if (w.has_ie) {
    std::snprintf(ie, sizeof ie, "%.4f", w.ie.linf);
    std::snprintf(ie2, sizeof ie2, "%.3f", w.ie.l2_x_nv);
  }
  std::printf(
      "| %s | %lld | %.2f | %.2f | %.2f | %.1f | %.3f | %.1f | %.2f | %.3f | %.1f | %s | %s | %.3f "
      "| %s |%s\n",
      tag(w.run).c_str(), static_cast<long long>(q.vertices), q.angles.pct_gt120,
      q.angles.pct_gt150, q.angles.pct_gt160, q.angles.pct_70_100, q.edge_length.mean,
      q.edge_length.pct_unit, q.edge_length.max, q.quality.mean, q.alignment.pct_within_10deg, ie,
      ie2, w.seconds, stages.c_str(), q.validity.ok ? "" : " INVALID");
  std::fflush(stdout);
}

// Runs one growth step in a child process so that its peak memory is its own.
void growth_step(double div) {
  int fd[2];
  if (pipe(fd) != 0) return;
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    Run r{"chi", "exact"};
    r.eps_div = div;
    auto field = field_for(r);
    AdaptInput in{Domain::unit_square(), *field};
    AdaptOptions opt;
    opt.compute_report = false;
    const auto t0 = std::chrono::steady_clock::now();
    auto res = adapt(in, opt);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    char buf[256];
    const long long nv = res ? res->mesh.num_vertices() : -1;
    const int n = std::snprintf(buf, sizeof buf, "%lld %.4f %ld\n", nv, s, ru.ru_maxrss);
    if (write(fd[1], buf, static_cast<size_t>(n)) < 0) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  char buf[256] = {0};
  const ssize_t got = read(fd[0], buf, sizeof buf - 1);
  close(fd[0]);
  int st = 0;
  waitpid(pid, &st, 0);
  long long nv = 0;
  double s = 0;
  long rss = 0;
  if (got > 0 && std::sscanf(buf, "%lld %lf %ld", &nv, &s, &rss) == 3) {
    const double dn = static_cast<double>(nv);
    std::printf("| chi eps/%g | %lld | %.3f | %.0f | %.3g | %.1f |\n", div, nv, s, dn / s,
                1e6 * s / dn, static_cast<double>(rss) / 1024.0);
  } else {
    std::printf("| chi eps/%g | failed |\n", div);
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"amesh benchmark: the paper's cases, one table"};
  std::vector<std::string> cases{"diag", "chi", "circle", "cross"};
  std::string source = "all", placement = "all", out_dir;
  int aligned = -1, quads = -1;
  bool growth = false;
  std::vector<double> growth_divs{4, 16, 64, 256};
  app.add_option("--case", cases, "cases to run");
  app.add_option("--source", source, "exact | bg | all (diag and chi only)");
  app.add_option("--placement", placement, "ap | af | all");
  app.add_option("--aligned", aligned, "1 | 0 | -1 (both)");
  app.add_option("--quads", quads, "1 | 0 | -1 (both)");
  app.add_option("--out", out_dir, "write meshes and pictures here");
  app.add_flag("--growth", growth, "the growth table only");
  app.add_option("--growth-divs", growth_divs, "eps divisors for the growth table");
  CLI11_PARSE(app, argc, argv);
  if (!out_dir.empty()) std::filesystem::create_directories(out_dir);

  if (growth) {
    std::printf(
        "| run | vertices | seconds | vertices/s | us/vertex | peak MiB "
        "|\n|---|---|---|---|---|---|\n");
    growth_step(1);
    for (double d : growth_divs) growth_step(d);
    return 0;
  }
  print_header();
  for (const std::string& c : cases) {
    const bool hess = c == "diag" || c == "chi";
    std::vector<std::string> sources;
    if (hess && (source == "all" || source == "bg")) sources.push_back("bg");
    if (source == "all" || source == "exact" || !hess) sources.push_back("exact");
    for (const std::string& s : sources)
      for (int pl = 0; pl < 2; ++pl) {
        if (placement == "ap" && pl == 1) continue;
        if (placement == "af" && pl == 0) continue;
        for (int al = 1; al >= 0; --al) {
          if (aligned >= 0 && al != aligned) continue;
          for (int q = 0; q < 2; ++q) {
            if (quads >= 0 && q != quads) continue;
            if (q == 1 && (pl == 1 || al == 0)) continue;  // quads only for the aligned AP mesh
            Run r{c, s, pl == 0 ? Placement::kAdvancingPoint : Placement::kAdvancingFront, al == 1,
                  q == 1};
            print_row(run_one(r, out_dir));
          }
        }
      }
  }
  return 0;
}
