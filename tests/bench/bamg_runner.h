// File: tests/bench/bamg_runner.h
//
// BAMG (Debian freefem++'s standalone `ffbamg`) as a subprocess, for the benchmark's comparison
// rows, run the way ../shared/eval/README.md ran it:
//   ffbamg -v 1 -nbv NBV -b bg.mesh -M bg.mtr -o out.mesh [-ratio R]
// bg.mesh is a Medit background mesh (vertices, edges with refs, triangles) and bg.mtr the
// metric at its vertices ("<nv> 3", then m11 m12 m22 per vertex). BAMG generates a new mesh of
// the background's domain from scratch for that metric (interpolated linearly on the
// background). The process is timed (wall clock, and user + system CPU and peak RSS from
// wait4), and BAMG's own "Cpu time for meshing" (without its file I/O) is parsed from its log.
//
//   std::string exe = amesh::bench::find_bamg();           // "" when not installed
//   amesh::bench::BamgOptions o{exe, "/tmp/work"};
//   auto r = amesh::bench::bamg_generate(unit_square_grid(200), *field, o);
//   if (r) evaluate(r->mesh);
#pragma once

#include <string>

#include "amesh/common/status.h"
#include "amesh/mesh/mesh.h"
#include "amesh/metric/metric_field.h"

namespace amesh::bench {

// The path of `ffbamg` found in PATH, or "" when there is none.
std::string find_bamg();

struct BamgOptions {
  std::string exe;       // path of ffbamg
  std::string work_dir;  // scratch files go here (created when missing)
  long nbv = 500000;     // -nbv: vertex limit
  double ratio = 0.0;    // > 0: -ratio (BAMG's gradation); 0: BAMG's default (none)
  double timeout_s = 0;  // > 0: kill ffbamg after this many seconds of wall time
};

struct BamgRun {
  Mesh mesh;              // BAMG's output as amesh reads it
  double wall = 0.0;      // seconds from fork to exit of the ffbamg process (includes its I/O)
  double cpu = 0.0;       // user + system seconds of that process
  double mesh_cpu = -1;   // BAMG's "Cpu time for meshing" (no I/O); -1 when not in its log
  long peak_kb = 0;       // ru_maxrss of that process
  double write_wall = 0;  // seconds the bench spent writing bg.mesh and bg.mtr (not BAMG's)
};

// Writes `background` and the metric `field` at its vertices as bg.mesh / bg.mtr in work_dir.
Status write_bamg_input(const Mesh& background, const MetricField& field,
                        const BamgOptions& options);
// Runs ffbamg once on the files write_bamg_input() wrote; the output is read back.
// RESOURCE_EXHAUSTED when BAMG reached -nbv (it then stops quietly with a truncated mesh);
// CANCELLED when it was killed at timeout_s.
Expected<BamgRun> run_bamg(const BamgOptions& options);
// Both, one round: a BAMG mesh for `field` generated from `background`.
Expected<BamgRun> bamg_generate(const Mesh& background, const MetricField& field,
                                const BamgOptions& options);

}  // namespace amesh::bench
