// File: amesh/quality/quality_report.h
//
// QualityReport: the statistics of DESIGN.md §4 of a mesh against a metric field, the same
// definitions as ../shared/eval/evaluate.py (which the tests compare against):
//   physical angles of triangle corners; metric edge length of every unique edge (triangles
//   and quads) by 8-point Gauss-Legendre quadrature; metric quality Q = 4 sqrt(3) |K|_M /
//   sum l_M(e_i)^2 with M at the centroid; alignment of edges whose midpoint metric has
//   anisotropy >= 2 with the nearest eigenvector; validity; timings.
//
//   amesh::QualityReport r = amesh::compute_quality(mesh, field);
//   std::cout << amesh::to_json(r);
//
// Differences from evaluate.py, which assumes the unit square: area_ok compares the element
// area sum with the area enclosed by the mesh's own boundary loops (not with 1), and there is
// no "boundary edge off the square" / "corners present" check. A mesh with a vertex index out
// of range gets validity.ok = false naming the element, and no statistics (all figures 0).
// Empty figures (no triangles, no anisotropic edge) are 0 here and null in the JSON.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "amesh/mesh/mesh.h"
#include "amesh/metric/metric_field.h"

namespace amesh {

struct StageTiming {
  std::string stage;
  double seconds = 0.0;
};

struct QualityReport {
  std::int64_t vertices = 0, triangles = 0, quads = 0, edges = 0, boundary_edges = 0;

  struct Validity {
    bool ok = false;
    bool orientation_consistent = false;
    std::int64_t n_pos = 0, n_neg = 0, n_zero_area = 0;
    double area_sum = 0.0;  // sum of |element areas|
    std::int64_t duplicate_vertices = 0, unused_vertices = 0, nonmanifold_edges = 0;
    double min_abs_area = 0.0;
    // Area enclosed by the boundary loops: |sum over the mesh boundary edges (edges of one
    // element, oriented as in it) of cross(p, q) / 2|; area_ok: |area_sum - domain_area| <
    // 1e-9 max(domain_area, 1e-300) (evaluate.py: |area_sum - 1| < 1e-9 on the unit square).
    double domain_area = 0.0;
    bool area_ok = false;
    std::int64_t bad_indices = 0;  // elements with a vertex index out of range
    std::string first_problem;     // empty when ok
  } validity;

  struct Angles {                           // physical corner angles of triangles, degrees
    std::array<std::int64_t, 18> hist10{};  // [0,10), [10,20), ... [170,180]
    double pct_gt120 = 0, pct_gt150 = 0, pct_gt160 = 0, pct_70_100 = 0;
    double min = 0, max = 0;
  } angles;

  struct EdgeLengths {  // metric lengths of unique edges
    std::int64_t n = 0;
    double mean = 0, median = 0, min = 0, max = 0, std = 0;
    double pct_unit = 0;  // % within [1/sqrt2, sqrt2]
    double pct_lt_half = 0, pct_gt_2 = 0;
    // The edges longer than 2 (vertex indices, ascending within a pair; the first 10000 in edge
    // order): where the mesh falls short of the metric. Not serialised.
    std::vector<std::array<Index, 2>> longer_than_2;
  } edge_length;

  struct Quality {  // metric quality of triangles
    double mean = 0, min = 0, median = 0, pct_lt_half = 0, pct_lt_08 = 0;
  } quality;

  struct Alignment {  // edges whose midpoint metric has anisotropy >= 2
    std::int64_t n_aniso_edges = 0;
    double pct_aniso_edges = 0, mean_dev_deg = 0, median_dev_deg = 0, pct_within_10deg = 0;
  } alignment;

  std::vector<StageTiming>
      timings;                   // filled by the caller (generation stages); not by compute_quality
  std::string metric;            // MetricField::describe() of the field used
  double compute_seconds = 0.0;  // time compute_quality took
};

struct QualityOptions {
  int gauss_points = 8;          // for metric edge lengths
  double aniso_threshold = 2.0;  // for the alignment figure
  int threads = 0;               // worker threads for the metric evaluations; 0 = hardware
};

QualityReport compute_quality(const Mesh& mesh, const MetricField& field,
                              const QualityOptions& options = {});

// The report as JSON text (keys as evaluate.py's where the figure is the same):
//   {"nv", "nt", "nq", "metric", "valid": {...}, "angles": {"hist10_counts", "hist10_pct",
//    "pct_gt120", "pct_gt150", "pct_gt160", "pct_70_100", "min", "max"},
//    "edge_len_metric": {"n_edges", "mean", "median", "min", "max", "std",
//    "pct_in_[1/sqrt2,sqrt2]", "pct_lt_0.5", "pct_gt_2"}, "quality_metric": {"mean", "min",
//    "median", "pct_lt_0.5", "pct_lt_0.8"}, "alignment": {"n_aniso_edges", "pct_aniso_edges",
//    "mean_dev_deg", "median_dev_deg", "pct_within_10deg"}, "timings": {stage: seconds}}
// hist10_pct is rounded to 4 decimals as evaluate.py does. indent < 0 gives one line.
std::string to_json(const QualityReport& report, int indent = 1);

// A human-readable multi-line table of the report (for the CLI).
std::string to_text(const QualityReport& report);

// Per-element figures (for pictures and .vtu cell fields), one value per triangle followed by
// one per quad. Quads: the largest interior corner angle / the smaller quality of the two
// triangles of the v0-v2 split. Elements with an out-of-range index get NaN.
std::vector<double> element_max_angle(const Mesh& mesh);
std::vector<double> element_metric_quality(const Mesh& mesh, const MetricField& field);

}  // namespace amesh
