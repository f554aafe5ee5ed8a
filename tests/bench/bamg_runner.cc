// File: tests/bench/bamg_runner.cc — see bamg_runner.h.
#include "bamg_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "amesh/io/io.h"

namespace amesh::bench {

namespace {

std::string path_in(const BamgOptions& o, const char* name) { return o.work_dir + "/" + name; }

}  // namespace

std::string find_bamg() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return "";
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) continue;
    const std::string p = dir + "/ffbamg";
    if (access(p.c_str(), X_OK) == 0) return p;
  }
  return "";
}

Status write_bamg_input(const Mesh& background, const MetricField& field,
                        const BamgOptions& options) {
  std::error_code ec;
  std::filesystem::create_directories(options.work_dir, ec);
  // Only what BAMG needs: vertices, triangles, boundary edges with their refs.
  Mesh bg;
  bg.xy = background.xy;
  bg.tri = background.tri;
  bg.edge = background.edge;
  bg.edge_ref = background.edge_ref;
  if (bg.edge_ref.size() != bg.edge.size()) bg.edge_ref.assign(bg.edge.size(), 1);
  AMESH_RETURN_IF_ERROR(io::write_mesh(bg, path_in(options, "bg.mesh")));
  const std::string mtr = path_in(options, "bg.mtr");
  std::FILE* f = std::fopen(mtr.c_str(), "w");
  if (f == nullptr) return io_error("cannot write " + mtr);
  std::fprintf(f, "%zu 3\n", bg.xy.size());
  LocateHint hint;
  for (const Vec2& p : bg.xy) {
    const Metric2 m = field.at(p, hint);
    std::fprintf(f, "%.17g %.17g %.17g\n", m.m11(), m.m12(), m.m22());
  }
  if (std::fclose(f) != 0) return io_error("cannot write " + mtr);
  return {};
}

Expected<BamgRun> run_bamg(const BamgOptions& options) {
  if (options.exe.empty()) return not_found("ffbamg not found");
  const std::string bg = path_in(options, "bg.mesh"), mtr = path_in(options, "bg.mtr"),
                    out = path_in(options, "out.mesh"), log = path_in(options, "bamg.log");
  std::filesystem::remove(out);
  const std::string nbv = std::to_string(options.nbv);
  char ratio[32];
  std::snprintf(ratio, sizeof ratio, "%g", options.ratio);
  std::vector<std::string> args{options.exe, "-v", "1", "-nbv", nbv, "-b",
                                bg,          "-M", mtr, "-o",   out};
  if (options.ratio > 0) {
    args.push_back("-ratio");
    args.push_back(ratio);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) return internal_error("fork failed");
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  int st = 0;
  rusage ru{};
  bool timed_out = false;
  for (;;) {
    const pid_t got = wait4(pid, &st, options.timeout_s > 0 ? WNOHANG : 0, &ru);
    if (got == pid) break;
    if (got < 0) return internal_error("wait4 failed");
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >
        options.timeout_s) {
      kill(pid, SIGKILL);
      wait4(pid, &st, 0, &ru);
      timed_out = true;
      break;
    }
    usleep(1000);  // the wall figure is ~1 ms late at most
  }
  if (timed_out) {
    char b[64];
    std::snprintf(b, sizeof b, "%g", options.timeout_s);
    return cancelled(std::string("ffbamg killed after ") + b + " s wall (--bamg-timeout)");
  }
  BamgRun r;
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
          1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  r.peak_kb = ru.ru_maxrss;
  std::string text;
  {
    std::ifstream in(log);
    std::stringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
    const std::string tail = text.size() > 300 ? text.substr(text.size() - 300) : text;
    return internal_error("ffbamg " +
                          (WIFEXITED(st) ? "exit " + std::to_string(WEXITSTATUS(st))
                                         : "signal " + std::to_string(WTERMSIG(st))) +
                          ": " + tail);
  }
  // " Cpu time for meshing          : 0.22s  Nb Vertices/s = ..." (the first such line; the
  // next one, "... with io", includes BAMG's reading and writing).
  if (const auto at = text.find("Cpu time for meshing"); at != std::string::npos) {
    if (const auto colon = text.find(':', at); colon != std::string::npos)
      r.mesh_cpu = std::strtod(text.c_str() + colon + 1, nullptr);
  }
  AMESH_ASSIGN_OR_RETURN(r.mesh, io::read_mesh(out));
  // BAMG stops quietly at -nbv vertices (exit 0, a coarser mesh): not a result.
  if (r.mesh.num_vertices() >= options.nbv - 1)
    return resource_exhausted("ffbamg reached -nbv " + std::to_string(options.nbv) +
                              " vertices (its output is truncated)");
  return r;
}

Expected<BamgRun> bamg_generate(const Mesh& background, const MetricField& field,
                                const BamgOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  AMESH_RETURN_IF_ERROR(write_bamg_input(background, field, options));
  const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  AMESH_ASSIGN_OR_RETURN(BamgRun r, run_bamg(options));
  r.write_wall = w;
  return r;
}

}  // namespace amesh::bench
