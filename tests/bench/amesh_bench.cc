// amesh_bench: the paper's section-5 cases through the generator (and BAMG), one table.
//
//   amesh_bench                         # the full matrix (cases x metric source x placement x
//                                       # aligned x quads), BAMG rows, the cross symmetry table
//   amesh_bench --case chi --source exact --placement ap --aligned 1 --quads 0
//   amesh_bench --repeat 3              # times are the min of 3 runs (default: 5 for the
//                                       # case table, 1 for the growth table)
//   amesh_bench --growth                # chi with eps / 4, 16, 64, 256 (+ eps itself)
//   amesh_bench --out DIR               # also write each mesh (.mesh) and picture (.svg)
//   amesh_bench --bamg off              # no BAMG rows (default: ffbamg from PATH when found)
//
// Figures: vertices, % angles > 120/150/160, % in [70,100], mean metric edge length, % unit,
// mean quality, % anisotropic edges aligned within 10 deg (all against the EXACT metric,
// whatever drove the generator, as ../shared/eval/evaluate.py does), interpolation error
// L-inf / L2 / L2 x N (diag, chi), quads (% of area, non-convex count), wall and CPU time
// (single thread: the generator runs on the calling thread, thread CPU time is measured) and
// wall time per stage. The paper's figures are printed beside each case.
//
// BAMG (ffbamg, see bamg_runner.h) on the same metrics: source "bg" = one round from the
// 200x200 background grid with the exact metric at its vertices (the paper's set-up, BAMG
// interpolating on that background); source "exact" = the eval README's 5 rounds from a 20x20
// grid, re-evaluating the exact metric at each round's vertices (times: the last round).
// Growth: amesh (exact metric, and the 200x200 background) and BAMG (one round from the
// 200x200 background) at each level, each amesh run in a forked child for its peak RSS.
//
// Exit status 1 when a run failed or gave an invalid mesh.
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "amesh/generate/adapt.h"
#include "amesh/io/io.h"
#include "amesh/metric/analytic_field.h"
#include "amesh/quality/picture.h"
#include "bamg_runner.h"
#include "interp_error.h"
#include "mesh_figures.h"

namespace {

using namespace amesh;

double now_wall() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double cpu_clock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double thread_cpu() { return cpu_clock(CLOCK_THREAD_CPUTIME_ID); }
double process_cpu() { return cpu_clock(CLOCK_PROCESS_CPUTIME_ID); }

// VmRSS / VmHWM of this process in kB from /proc/self/status (0 when unreadable).
long proc_status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(in, line))
    if (line.rfind(k, 0) == 0) return std::strtol(line.c_str() + k.size(), nullptr, 10);
  return 0;
}

constexpr int kCaseRepeat = 5;  // default --repeat of the case table

struct Settings {
  int repeat = -1;       // -1: the table's default (kCaseRepeat, or 1 for the growth table)
  int bamg_repeat = -1;  // -1: same as repeat
  std::string out_dir;
  std::string work_dir;
  std::string bamg_exe;
  std::vector<double> bamg_ratios{0.0, 1.3};
  int bamg_rounds = 5;
  double bamg_timeout = 900;  // seconds of wall time per ffbamg run
};

struct Run {
  std::string name, source;
  Placement placement = Placement::kAdvancingPoint;
  bool aligned = true, quads = false;
  double eps_div = 1.0;
};

// One row of the case table: an amesh run, a BAMG run, or the paper's figures.
struct Row {
  std::string tag;
  std::string name;  // the case
  bool ok = false;
  std::string error;
  QualityReport rep;
  bench::InterpError ie;
  bool has_ie = false;
  bench::QuadFigures qf;
  bool has_quads = false;
  bool has_sym = false;
  bench::SymmetryFigures sym[3];
  double wall = 0, cpu = 0;   // min over the repeats, seconds
  double proc_cpu = 0;        // process CPU of the fastest run (== cpu when single-threaded)
  std::string stages;         // text
  double bamg_mesh_cpu = -1;  // BAMG rows: BAMG's own meshing CPU seconds (no I/O)
};

std::map<std::string, double> params_for(double eps_div) {
  std::map<std::string, double> p;
  if (eps_div != 1.0) p["scale"] = eps_div;
  return p;
}

Expected<std::shared_ptr<const MetricField>> field_for(const std::string& name,
                                                       const std::string& source, double eps_div) {
  if (source == "bg") {
    AMESH_ASSIGN_OR_RETURN(auto bg, make_sampled_background(name, params_for(eps_div), 200));
    return std::shared_ptr<const MetricField>(bg);
  }
  return make_analytic_field(name, params_for(eps_div));
}

std::string tag(const Run& r) {
  std::string s = r.name + "_" + r.source + "_" +
                  (r.placement == Placement::kAdvancingPoint ? "ap" : "af") +
                  (r.aligned ? "_aligned" : "_normal") + (r.quads ? "_quads" : "");
  if (r.eps_div != 1.0) s += "_x" + std::to_string(static_cast<int>(r.eps_div));
  return s;
}

std::string ms_stages(const std::vector<StageTiming>& st) {
  std::string s;
  for (const StageTiming& t : st) {
    char b[96];
    std::snprintf(b, sizeof b, "%s%s %.1f", s.empty() ? "" : ", ", t.stage.c_str(),
                  1e3 * t.seconds);
    s += b;
  }
  return s;
}

// Figures of a finished mesh against the case's exact metric (and function).
void evaluate(Row& row, const Mesh& mesh, const std::string& name, double eps_div,
              const Settings& set) {
  auto exact = make_analytic_field(name, params_for(eps_div));
  if (!exact) {
    row.ok = false;
    row.error = exact.status().to_string();
    return;
  }
  row.rep = compute_quality(mesh, **exact);
  if (auto f = analytic_function(name)) {
    row.ie = bench::interpolation_error(mesh, *f);
    row.has_ie = true;
  }
  if (!mesh.quad.empty()) {
    row.qf = bench::quad_figures(mesh);
    row.has_quads = true;
  }
  if (name == "cross") {
    row.has_sym = true;
    row.sym[0] = bench::mirror_symmetry(mesh, **exact, bench::Mirror::kX);
    row.sym[1] = bench::mirror_symmetry(mesh, **exact, bench::Mirror::kY);
    row.sym[2] = bench::mirror_symmetry(mesh, **exact, bench::Mirror::kXY);
  }
  if (!set.out_dir.empty()) {
    const std::string base = set.out_dir + "/" + row.tag;
    if (Status s = io::write_mesh(mesh, base + ".mesh"); !s.ok())
      std::fprintf(stderr, "%s\n", s.to_string().c_str());
    PictureOptions po;
    po.colour = PictureOptions::Colour::kQuality;
    po.field = exact->get();
    po.title = row.tag;
    if (Status s = write_svg(mesh, row.rep, base + ".svg", po); !s.ok())
      std::fprintf(stderr, "%s\n", s.to_string().c_str());
  }
}

Row run_amesh(const Run& r, const Settings& set) {
  Row row;
  row.tag = tag(r);
  row.name = r.name;
  auto field = field_for(r.name, r.source, r.eps_div);
  if (!field) {
    row.error = field.status().to_string();
    return row;
  }
  AdaptInput in{Domain::unit_square(), *field};
  AdaptOptions opt;
  opt.placement = r.placement;
  opt.aligned = r.aligned;
  opt.quad_dominant = r.quads;
  opt.compute_report = false;  // not timed: the report is computed below, on the exact metric
  Mesh mesh;
  row.wall = row.cpu = std::numeric_limits<double>::infinity();
  for (int i = 0; i < std::max(1, set.repeat); ++i) {
    const double w0 = now_wall(), c0 = thread_cpu(), p0 = process_cpu();
    auto res = adapt(in, opt);
    const double w = now_wall() - w0, c = thread_cpu() - c0, p = process_cpu() - p0;
    if (!res) {
      row.error = res.status().to_string();
      return row;
    }
    if (w < row.wall) {
      row.wall = w;
      row.proc_cpu = p;
      row.stages = ms_stages(res->timings);
    }
    row.cpu = std::min(row.cpu, c);
    if (i == 0) mesh = std::move(res->mesh);
  }
  row.ok = true;
  evaluate(row, mesh, r.name, r.eps_div, set);
  return row;
}

// BAMG on the case's metric; source "bg": one round from the 200x200 grid; "exact": rounds
// from a 20x20 grid with the exact metric re-evaluated at each round's vertices.
Row run_bamg_case(const std::string& name, const std::string& source, double ratio,
                  const Settings& set) {
  Row row;
  char rs[32] = "";
  if (ratio > 0) std::snprintf(rs, sizeof rs, "_r%g", ratio);
  row.tag = name + "_" + source + "_bamg" + rs;
  row.name = name;
  auto exact = make_analytic_field(name);
  if (!exact) {
    row.error = exact.status().to_string();
    return row;
  }
  bench::BamgOptions bo{set.bamg_exe, set.work_dir + "/" + row.tag, 500000, ratio,
                        set.bamg_timeout};
  const int rounds = source == "bg" ? 1 : std::max(1, set.bamg_rounds);
  Mesh bg = unit_square_grid(source == "bg" ? 200 : 20);
  double total = 0;
  for (int k = 0; k < rounds; ++k) {
    if (Status s = bench::write_bamg_input(bg, **exact, bo); !s.ok()) {
      row.error = s.to_string();
      return row;
    }
    const bool last = k + 1 == rounds;
    const int reps = last ? std::max(1, set.bamg_repeat < 0 ? set.repeat : set.bamg_repeat) : 1;
    row.wall = row.cpu = std::numeric_limits<double>::infinity();
    double mesh_cpu = std::numeric_limits<double>::infinity();
    long peak = 0;
    for (int i = 0; i < reps; ++i) {
      auto r = bench::run_bamg(bo);
      if (!r) {
        row.error = "round " + std::to_string(k + 1) + ": " + r.status().to_string();
        return row;
      }
      if (i == 0) total += r->wall;
      row.wall = std::min(row.wall, r->wall);
      row.cpu = std::min(row.cpu, r->cpu);
      if (r->mesh_cpu >= 0) mesh_cpu = std::min(mesh_cpu, r->mesh_cpu);
      peak = std::max(peak, r->peak_kb);
      if (i == 0) bg = std::move(r->mesh);
    }
    if (last) {
      char b[160];
      std::snprintf(
          b, sizeof b, "%d round%s (first runs %.0f ms), BAMG's meshing cpu %.1f, peak %.0f MiB",
          rounds, rounds > 1 ? "s" : "", 1e3 * total,
          std::isfinite(mesh_cpu) ? 1e3 * mesh_cpu : -1.0, static_cast<double>(peak) / 1024.0);
      row.stages = b;
      if (std::isfinite(mesh_cpu)) row.bamg_mesh_cpu = mesh_cpu;
    }
  }
  row.proc_cpu = row.cpu;
  row.ok = true;
  evaluate(row, bg, name, 1.0, set);
  return row;
}

void print_header(int repeat) {
  std::printf(
      "| run | vertices | %%>120 | %%>150 | %%>160 | %%[70,100] | mean l_M | %%l_M unit | max "
      "l_M | mean Q | %%aligned<=10 | L_inf | L2 | L2xN | %%area quads | quads: non-convex / "
      "corner>170 / all | ms "
      "(wall, min of %d) | ms cpu | stages (ms wall) |\n",
      repeat);
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
}

void print_row(const Row& w) {
  if (!w.ok) {
    std::printf("| %s | failed: %s |\n", w.tag.c_str(), w.error.c_str());
    std::fflush(stdout);
    return;
  }
  const QualityReport& q = w.rep;
  char ie[3][32] = {"-", "-", "-"};
  if (w.has_ie) {
    std::snprintf(ie[0], sizeof ie[0], "%.4f", w.ie.linf);
    std::snprintf(ie[1], sizeof ie[1], "%.3g", w.ie.l2);
    std::snprintf(ie[2], sizeof ie[2], "%.3f", w.ie.l2_x_nv);
  }
  char qa[32] = "-", qn[64] = "-";
  if (w.has_quads) {
    std::snprintf(qa, sizeof qa, "%.1f", w.qf.pct_area_quads);
    std::snprintf(qn, sizeof qn, "%lld / %lld / %lld", static_cast<long long>(w.qf.non_convex),
                  static_cast<long long>(w.qf.corner_gt_170), static_cast<long long>(w.qf.quads));
  }
  std::printf(
      "| %s | %lld | %.2f | %.2f | %.2f | %.1f | %.3f | %.1f | %.2f | %.3f | %.1f | %s | %s | %s "
      "| %s | %s | %.1f | %.1f | %s |%s\n",
      w.tag.c_str(), static_cast<long long>(q.vertices), q.angles.pct_gt120, q.angles.pct_gt150,
      q.angles.pct_gt160, q.angles.pct_70_100, q.edge_length.mean, q.edge_length.pct_unit,
      q.edge_length.max, q.quality.mean, q.alignment.pct_within_10deg, ie[0], ie[1], ie[2], qa, qn,
      1e3 * w.wall, 1e3 * w.cpu, w.stages.c_str(),
      q.validity.ok ? "" : (" INVALID: " + q.validity.first_problem).c_str());
  std::fflush(stdout);
}

// The paper's published figures for the case ("-" where it gives none).
void print_paper(const std::string& name) {
  auto line = [](const char* what, const char* nv, const char* a120, const char* a150,
                 const char* a160, const char* a70, const char* lm) {
    std::printf(
        "| %s | %s | %s | %s | %s | %s | %s | - | - | - | - | - | - | - | - | - | - | - | paper "
        "|\n",
        what, nv, a120, a150, a160, a70, lm);
  };
  if (name == "diag") {
    line("paper: diag bg, AP aligned", "356", "1.5", "-", "-", "-", "1.13");
    line("paper: diag bg, Yams remesher", "517", "29", "-", "18", "-", "0.89");
  } else if (name == "chi") {
    line("paper: chi bg, AP aligned", "4312", "4.7", "-", "1.7", "50", "1.21");
    line("paper: chi bg, Yams remesher", "6793", "32", "-", "10", "-", "0.93");
  } else if (name == "circle") {
    line("paper: circle, AP aligned", "-", "-", "< 2", "-", "-", "-");
    line("paper: circle, AF aligned", "-", "-", "24", "-", "-", "-");
  } else if (name == "cross") {
    line("paper: cross (symmetric, only high-quality elements)", "-", "-", "-", "-", "-", "-");
  }
}

void print_symmetry(const std::vector<Row>& rows) {
  bool any = false;
  for (const Row& w : rows) any = any || (w.ok && w.has_sym);
  if (!any) return;
  std::printf(
      "\nSymmetry of cross (mirror p' of each vertex about x = 0.5, y = 0.5, both; distance to "
      "the nearest vertex in the exact metric at p'; elements: %% whose mirror image is an "
      "element)\n\n"
      "| run | vertices | x: max d_M | x: %% d_M<=0.05 | x: %% elements | y: max d_M | y: %% "
      "d_M<=0.05 | y: %% elements | xy: max d_M | xy: %% d_M<=0.05 | xy: %% elements |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& w : rows) {
    if (!w.ok || !w.has_sym) continue;
    std::printf("| %s | %lld", w.tag.c_str(), static_cast<long long>(w.rep.vertices));
    for (const auto& s : w.sym) {
      if (!s.computed)
        std::printf(" | - | - | -");
      else
        std::printf(" | %.3g | %.1f | %.1f", s.max_dist, s.pct_within, s.pct_elements);
    }
    std::printf(" |\n");
  }
}

// The Done-when figures that the case table shows, in one place.
void print_targets(const std::vector<Row>& rows) {
  auto find = [&](const std::string& t) -> const Row* {
    for (const Row& w : rows)
      if (w.ok && w.tag == t) return &w;
    return nullptr;
  };
  std::printf("\nTargets (issue 3):\n");
  for (const char* t : {"chi_exact_ap_aligned_quads", "chi_bg_ap_aligned_quads"})
    if (const Row* w = find(t); w != nullptr && w->has_quads)
      std::printf(
          "  %s: %.1f%% of the area in quads (target >= 70), %lld of %lld quads "
          "non-convex (target 0), %lld with a corner > 170 deg, largest corner %.1f deg\n",
          t, w->qf.pct_area_quads, static_cast<long long>(w->qf.non_convex),
          static_cast<long long>(w->qf.quads), static_cast<long long>(w->qf.corner_gt_170),
          w->qf.max_corner_deg);
  for (const char* t : {"cross_exact_ap_aligned", "cross_exact_ap_aligned_quads"})
    if (const Row* w = find(t); w != nullptr && w->has_sym && w->sym[0].computed)
      std::printf(
          "  %s symmetry: x = 0.5: %.1f%% of vertex mirrors within 0.05 (max %.3g), "
          "%.1f%% of elements mirrored; y = 0.5: %.1f%% (max %.3g), %.1f%% (target: "
          "symmetric)\n",
          t, w->sym[0].pct_within, w->sym[0].max_dist, w->sym[0].pct_elements, w->sym[1].pct_within,
          w->sym[1].max_dist, w->sym[1].pct_elements);
  for (const char* t : {"chi_exact_ap_aligned", "chi_bg_ap_aligned"})
    if (const Row* w = find(t); w != nullptr)
      std::printf("  %s: %.1f ms cpu, %.1f ms wall, one thread (target <= 50 ms)\n", t,
                  1e3 * w->cpu, 1e3 * w->wall);
  for (const char* t : {"chi_exact_bamg", "chi_bg_bamg"})
    if (const Row* w = find(t); w != nullptr)
      std::printf(
          "  %s: %.1f ms cpu of the process, %.1f ms BAMG's own meshing cpu, %.1f ms "
          "wall (the issue quotes 120 ms)\n",
          t, 1e3 * w->cpu, 1e3 * w->bamg_mesh_cpu, 1e3 * w->wall);
}

// ---- growth ------------------------------------------------------------------------------

struct GrowthRow {
  std::string tool, source;
  double div = 1;
  bool ok = false;
  std::string error;
  long long nv = 0;
  double wall = 0, cpu = 0;  // min over the repeats
  long peak_kb = 0, base_kb = 0;
  std::string stages;
};

// One amesh generation in a forked child: vertices, wall, thread CPU, peak RSS, RSS before.
// save_path: the child also writes its mesh there (after the measurement).
GrowthRow amesh_growth_once(const std::string& name, const std::string& source, double div,
                            const std::string& save_path) {
  GrowthRow g;
  g.tool = "amesh";
  g.source = source == "bg" ? "bg200" : source;
  g.div = div;
  int fd[2];
  if (pipe(fd) != 0) {
    g.error = "pipe failed";
    return g;
  }
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    std::string msg;
    auto field = field_for(name, source, div);
    if (!field) {
      msg = "E " + field.status().to_string();
    } else {
      AdaptInput in{Domain::unit_square(), *field};
      AdaptOptions opt;
      opt.compute_report = false;
      const long base = proc_status_kb("VmRSS");
      const double w0 = now_wall(), c0 = thread_cpu();
      auto res = adapt(in, opt);
      const double w = now_wall() - w0, c = thread_cpu() - c0;
      rusage ru{};
      getrusage(RUSAGE_SELF, &ru);
      if (!res) {
        msg = "E " + res.status().to_string();
      } else {
        char buf[256];
        std::snprintf(buf, sizeof buf, "O %lld %.6f %.6f %ld %ld ",
                      static_cast<long long>(res->mesh.num_vertices()), w, c, ru.ru_maxrss, base);
        msg = buf + ms_stages(res->timings);
        if (!save_path.empty())
          if (Status s = io::write_mesh(res->mesh, save_path); !s.ok()) msg = "E " + s.to_string();
      }
    }
    msg += "\n";
    std::size_t off = 0;
    while (off < msg.size()) {
      const ssize_t n = write(fd[1], msg.data() + off, msg.size() - off);
      if (n <= 0) _exit(1);
      off += static_cast<std::size_t>(n);
    }
    _exit(0);
  }
  close(fd[1]);
  std::string text;
  char buf[512];
  ssize_t got = 0;
  while ((got = read(fd[0], buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(got));
  close(fd[0]);
  int st = 0;
  waitpid(pid, &st, 0);
  if (text.rfind("O ", 0) == 0) {
    std::istringstream in(text.substr(2));
    in >> g.nv >> g.wall >> g.cpu >> g.peak_kb >> g.base_kb;
    std::getline(in, g.stages);
    if (!g.stages.empty() && g.stages[0] == ' ') g.stages.erase(0, 1);
    g.ok = static_cast<bool>(in) || in.eof();
  } else {
    g.error = text.empty() ? "child died (status " + std::to_string(st) + ")" : text.substr(2);
    while (!g.error.empty() && g.error.back() == '\n') g.error.pop_back();
  }
  return g;
}

GrowthRow min_of(const std::vector<GrowthRow>& runs) {
  GrowthRow best = runs.front();
  for (const GrowthRow& r : runs) {
    if (!r.ok) return r;
    if (r.wall < best.wall) {
      const double cpu = std::min(best.cpu, r.cpu);
      const long peak = std::max(best.peak_kb, r.peak_kb);
      best = r;
      best.cpu = cpu;
      best.peak_kb = peak;
    } else {
      best.cpu = std::min(best.cpu, r.cpu);
      best.peak_kb = std::max(best.peak_kb, r.peak_kb);
    }
  }
  return best;
}

// BAMG, one round, from `background` (the 200x200 grid when null) with the exact metric at its
// vertices.
GrowthRow bamg_growth(const std::string& name, double div, const Settings& set,
                      long long expected_nv, const Mesh* background) {
  GrowthRow g;
  g.tool = "bamg";
  g.source = background == nullptr ? "bg200" : "bg=amesh mesh";
  g.div = div;
  auto exact = make_analytic_field(name, params_for(div));
  if (!exact) {
    g.error = exact.status().to_string();
    return g;
  }
  char d[32];
  std::snprintf(d, sizeof d, "%g", div);
  bench::BamgOptions bo{set.bamg_exe,
                        set.work_dir + "/growth_bamg_" + name + "_x" + d +
                            (background == nullptr ? "_grid" : "_amesh"),
                        500000, 0.0, set.bamg_timeout};
  if (Status s = bench::write_bamg_input(
          background == nullptr ? unit_square_grid(200) : *background, **exact, bo);
      !s.ok()) {
    g.error = s.to_string();
    return g;
  }
  // -nbv sizes BAMG's arrays up front (time and memory): start at 500k (or 3x the vertices
  // amesh made at this level), x4 until it fits.
  // The first run that fits counts as the first repeat.
  bo.nbv = std::max(500000L, static_cast<long>(3 * expected_nv));
  auto first = bench::run_bamg(bo);
  while (!first && first.status().code() == StatusCode::kResourceExhausted && bo.nbv < 32000000) {
    bo.nbv *= 4;
    first = bench::run_bamg(bo);
  }
  const int reps = std::max(1, set.bamg_repeat < 0 ? set.repeat : set.bamg_repeat);
  g.wall = g.cpu = std::numeric_limits<double>::infinity();
  double mesh_cpu = std::numeric_limits<double>::infinity();
  for (int i = 0; i < reps; ++i) {
    auto r = i == 0 ? std::move(first) : bench::run_bamg(bo);
    if (!r) {
      g.error = r.status().to_string();
      return g;
    }
    g.nv = r->mesh.num_vertices();
    g.wall = std::min(g.wall, r->wall);
    g.cpu = std::min(g.cpu, r->cpu);
    if (r->mesh_cpu >= 0) mesh_cpu = std::min(mesh_cpu, r->mesh_cpu);
    g.peak_kb = std::max(g.peak_kb, r->peak_kb);
  }
  char b[128];
  std::snprintf(b, sizeof b, "BAMG's meshing cpu %.0f (the rest: its file I/O), -nbv %ld",
                std::isfinite(mesh_cpu) ? 1e3 * mesh_cpu : -1.0, bo.nbv);
  g.stages = b;
  g.ok = true;
  return g;
}

void print_growth_row(const std::string& name, const GrowthRow& g) {
  if (!g.ok) {
    std::printf("| %s %s eps/%g | %s | failed: %s |\n", name.c_str(), g.source.c_str(), g.div,
                g.tool.c_str(), g.error.c_str());
  } else {
    const double n = static_cast<double>(g.nv);
    char base[32] = "-";
    if (g.base_kb > 0)
      std::snprintf(base, sizeof base, "%.1f", static_cast<double>(g.base_kb) / 1024);
    std::printf(
        "| %s %s eps/%g | %s | %lld | %.3f | %.3f | %.0f | %.2f | %.2f | %.1f | %s | %s |\n",
        name.c_str(), g.source.c_str(), g.div, g.tool.c_str(), g.nv, g.wall, g.cpu, n / g.wall,
        1e6 * g.wall / n, 1e6 * g.cpu / n, static_cast<double>(g.peak_kb) / 1024.0, base,
        g.stages.c_str());
  }
  std::fflush(stdout);
}

// Time per vertex at the largest level over that at the level nearest 20k vertices.
void print_growth_ratio(const std::string& label, const std::vector<GrowthRow>& rows) {
  const GrowthRow* small = nullptr;
  const GrowthRow* large = nullptr;
  for (const GrowthRow& g : rows) {
    if (!g.ok || g.nv <= 0) continue;
    if (small == nullptr || std::abs(std::log(static_cast<double>(g.nv) / 2e4)) <
                                std::abs(std::log(static_cast<double>(small->nv) / 2e4)))
      small = &g;
    if (large == nullptr || g.nv > large->nv) large = &g;
  }
  if (small == nullptr || large == nullptr || small == large) return;
  auto per = [](const GrowthRow& g, double t) { return t / static_cast<double>(g.nv); };
  std::printf("%s: time per vertex from %lld to %lld vertices grows x%.2f (wall), x%.2f (cpu)\n",
              label.c_str(), small->nv, large->nv,
              per(*large, large->wall) / per(*small, small->wall),
              per(*large, large->cpu) / per(*small, small->cpu));
}

int run_growth(const std::string& name, const std::vector<double>& divs, const std::string& sources,
               const std::string& bamg_bg, const Settings& set) {
  std::printf(
      "| run | tool | vertices | s wall (min of %d) | s cpu | vertices/s (wall) | us/vertex "
      "(wall) | us/vertex (cpu) | peak MiB | MiB before | stages (ms wall) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n",
      set.repeat);
  std::vector<double> levels{1.0};
  for (double d : divs)
    if (d != 1.0) levels.push_back(d);
  std::map<std::string, std::vector<GrowthRow>> series;
  int bad = 0;
  for (double d : levels) {
    for (const std::string src : {"exact", "bg"}) {
      if (sources != "both" && sources != src) continue;
      std::vector<GrowthRow> runs;
      // The exact-metric amesh mesh is kept as a background for BAMG ("amesh" rows).
      const bool keep = !set.bamg_exe.empty() && std::string(src) == "exact" && bamg_bg != "grid";
      for (int i = 0; i < std::max(1, set.repeat); ++i) {
        runs.push_back(amesh_growth_once(
            name, src, d, keep && i == 0 ? set.work_dir + "/growth_amesh.mesh" : ""));
        if (!runs.back().ok) break;
      }
      const GrowthRow g = min_of(runs);
      if (!g.ok) ++bad;
      print_growth_row(name, g);
      series["amesh " + std::string(src)].push_back(g);
    }
    if (!set.bamg_exe.empty()) {
      long long expected = 0;
      for (const auto& [label, rows] : series)
        if (!rows.empty() && rows.back().div == d) expected = std::max(expected, rows.back().nv);
      if (bamg_bg != "amesh") {
        const GrowthRow g = bamg_growth(name, d, set, expected, nullptr);
        if (!g.ok) ++bad;
        print_growth_row(name, g);
        series["bamg bg200"].push_back(g);
      }
      if (bamg_bg != "grid" && sources != "bg") {
        auto bg = io::read_mesh(set.work_dir + "/growth_amesh.mesh");
        GrowthRow g;
        if (bg) {
          g = bamg_growth(name, d, set, expected, &*bg);
        } else {
          g.tool = "bamg";
          g.div = d;
          g.error = bg.status().to_string();
        }
        if (!g.ok) ++bad;
        print_growth_row(name, g);
        series["bamg bg=amesh mesh"].push_back(g);
      }
    }
  }
  std::printf("\n");
  for (const auto& [label, rows] : series) print_growth_ratio(label, rows);
  // The largest level of each amesh series against the issue's ~1M vertices in 5 s (BAMG's
  // growth row, 886k in 59 s, is from the 200x200 grid).
  for (const char* label : {"amesh exact", "amesh bg"}) {
    auto it = series.find(label);
    if (it == series.end()) continue;
    const GrowthRow* large = nullptr;
    for (const GrowthRow& g : it->second)
      if (g.ok && (large == nullptr || g.nv > large->nv)) large = &g;
    if (large != nullptr)
      std::printf(
          "Target (issue 3): ~1M vertices in <= 5 s single thread: %s: %lld vertices in %.2f s "
          "cpu (%.2f s wall); time per vertex 20k -> 1M grows <= 1.5x (lines above)\n",
          label, large->nv, large->cpu, large->wall);
  }
  std::printf(
      "peak MiB: ru_maxrss of the child that ran the generation (amesh; \"MiB before\" = its RSS "
      "before adapt) or of the ffbamg process (which sizes its arrays by -nbv).\n"
      "Metric: exact = analytic; bg200 = the 200x200 background grid (amesh: log-Euclidean "
      "interpolation; BAMG: its own, on that grid); bg=amesh mesh: BAMG from amesh's exact-metric "
      "mesh of the same level with the exact metric at its vertices (a background that resolves "
      "the metric).\n");
  return bad;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"amesh benchmark: the paper's cases (and BAMG), one table"};
  std::vector<std::string> cases{"diag", "chi", "circle", "cross"};
  std::string source = "all", placement = "all", bamg = "auto", growth_source = "both";
  std::string growth_case = "chi", growth_bamg = "both";
  int aligned = -1, quads = -1;
  bool growth = false;
  std::vector<double> growth_divs{4, 16, 64, 256};
  Settings set;
  app.add_option("--case", cases, "cases to run");
  app.add_option("--source", source, "exact | bg | all (bg: diag and chi only)");
  app.add_option("--placement", placement, "ap | af | all");
  app.add_option("--aligned", aligned, "1 | 0 | -1 (both)");
  app.add_option("--quads", quads, "1 | 0 | -1 (both)");
  app.add_option("--out", set.out_dir, "write meshes (.mesh) and pictures (.svg) here");
  app.add_option("--repeat", set.repeat,
                 "times are the min of this many runs (default: 5 for the case table, whose "
                 "runs take milliseconds on a machine whose speed drifts; 1 for the growth table)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--bamg", bamg, "auto (ffbamg from PATH when found) | off | path of ffbamg");
  app.add_option("--bamg-ratio", set.bamg_ratios, "BAMG rows for these -ratio values (0: none)");
  app.add_option("--bamg-rounds", set.bamg_rounds, "BAMG rounds for the exact metric");
  app.add_option("--bamg-repeat", set.bamg_repeat, "repeats of BAMG runs (default: --repeat)");
  app.add_option("--bamg-timeout", set.bamg_timeout,
                 "kill an ffbamg run after this many seconds of wall time (0: never)");
  app.add_option("--work", set.work_dir, "scratch directory for BAMG files (default: a temp dir)");
  app.add_flag("--growth", growth, "the growth table only");
  app.add_option("--growth-divs", growth_divs, "eps divisors for the growth table (eps/1 always)");
  app.add_option("--growth-case", growth_case, "case of the growth table");
  app.add_option("--growth-source", growth_source, "amesh growth rows: exact | bg | both");
  app.add_option("--growth-bamg", growth_bamg,
                 "BAMG growth rows from: grid (200x200) | amesh (amesh's exact mesh) | both");
  CLI11_PARSE(app, argc, argv);
  if (!set.out_dir.empty()) std::filesystem::create_directories(set.out_dir);
  if (bamg == "auto")
    set.bamg_exe = bench::find_bamg();
  else if (bamg != "off")
    set.bamg_exe = bamg;
  bool own_work = false;
  if (set.work_dir.empty() && !set.bamg_exe.empty()) {
    char tmpl[] = "/tmp/amesh_bench_XXXXXX";
    if (mkdtemp(tmpl) != nullptr) {
      set.work_dir = tmpl;
      own_work = true;
    }
  }
  std::printf(
      "amesh_bench: times single-threaded (the generator runs on the calling thread); "
      "BAMG: %s\n\n",
      set.bamg_exe.empty() ? "not found (no BAMG rows)" : set.bamg_exe.c_str());

  // One run of a case is a sample of this machine's drifting speed; the min of five is the
  // figure that is stable from one bench run to the next. The growth table's large levels take
  // seconds to minutes each (BAMG's), so it runs once unless asked.
  if (set.repeat < 0) set.repeat = growth ? 1 : kCaseRepeat;
  int bad = 0;
  if (growth) {
    bad = run_growth(growth_case, growth_divs, growth_source, growth_bamg, set);
  } else {
    print_header(set.repeat);
    std::vector<Row> all;
    double sum_proc = 0, sum_thread = 0;
    for (const std::string& c : cases) {
      print_paper(c);
      const bool hess = c == "diag" || c == "chi";
      std::vector<std::string> sources;
      if (hess && (source == "all" || source == "bg")) sources.push_back("bg");
      if (source == "all" || source == "exact" || !hess) sources.push_back("exact");
      for (const std::string& s : sources) {
        for (int pl = 0; pl < 2; ++pl) {
          if (placement == "ap" && pl == 1) continue;
          if (placement == "af" && pl == 0) continue;
          for (int al = 1; al >= 0; --al) {
            if (aligned >= 0 && al != aligned) continue;
            for (int q = 0; q < 2; ++q) {
              if (quads >= 0 && q != quads) continue;
              Run r{c, s, pl == 0 ? Placement::kAdvancingPoint : Placement::kAdvancingFront,
                    al == 1, q == 1};
              Row row = run_amesh(r, set);
              print_row(row);
              if (!row.ok || !row.rep.validity.ok) ++bad;
              if (row.ok) {
                sum_proc += row.proc_cpu;
                sum_thread += row.cpu;
              }
              all.push_back(std::move(row));
            }
          }
        }
        if (!set.bamg_exe.empty())
          for (double ratio : set.bamg_ratios) {
            Row row = run_bamg_case(c, s, ratio, set);
            print_row(row);
            if (!row.ok) ++bad;
            all.push_back(std::move(row));
          }
      }
    }
    print_symmetry(all);
    print_targets(all);
    std::printf(
        "\namesh: process CPU / thread CPU of adapt, all runs: %.3f (1 = one thread). ms cpu = "
        "thread CPU time, the honest figure on a shared machine. BAMG times: the ffbamg process "
        "(wall incl. its file I/O; cpu = user + system).\n",
        sum_thread > 0 ? sum_proc / sum_thread : 0.0);
  }
  if (own_work) {
    std::error_code ec;
    std::filesystem::remove_all(set.work_dir, ec);
  }
  return bad == 0 ? 0 : 1;
}
