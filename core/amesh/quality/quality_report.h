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
    std::string first_problem;  // empty when ok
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
  } edge_length;

  struct Quality {  // metric quality of triangles
    double mean = 0, min = 0, median = 0, pct_lt_half = 0, pct_lt_08 = 0;
  } quality;

  struct Alignment {  // edges whose midpoint metric has anisotropy >= 2
    std::int64_t n_aniso_edges = 0;
    double pct_aniso_edges = 0, mean_dev_deg = 0, median_dev_deg = 0, pct_within_10deg = 0;
  } alignment;

  std::vector<StageTiming> timings;
};

struct QualityOptions {
  int gauss_points = 8;          // for metric edge lengths
  double aniso_threshold = 2.0;  // for the alignment figure
};

QualityReport compute_quality(const Mesh& mesh, const MetricField& field,
                              const QualityOptions& options = {});

// The report as JSON text (keys as evaluate.py's where the figure is the same).
std::string to_json(const QualityReport& report, int indent = 1);

}  // namespace amesh
