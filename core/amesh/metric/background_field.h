// File: amesh/metric/background_field.h
//
// BackgroundField: a metric given at the vertices of a triangle mesh, interpolated inside each
// triangle from the barycentric coordinates b of p (interpolation.h): by default the size tensor
// M^(-1/2) linearly (sizes linear between samples, as BAMG and mmg2d do), or log-Euclidean as the
// paper's eq. 5, or M itself. The tensor that is interpolated is stored per vertex.
//
// Point location walks from hint.triangle (amesh::Locator: the walk of amesh::locate() with a
// grid fallback, so points outside or behind a concave boundary cost O(1), not a scan) and leaves
// the hint at the triangle used, so consecutive nearby queries cost a few steps. A point outside
// the mesh gets the metric of the nearest point of the mesh boundary. Queries allocate nothing and
// are safe from several threads at once, each with its own LocateHint.
//
//   AMESH_ASSIGN_OR_RETURN(auto bg, BackgroundField::create(std::move(mesh), std::move(metrics),
//                                                           MetricInterpolation::kLinearSize));
//   LocateHint hint;
//   Metric2 m = bg->at({0.3, 0.7}, hint);
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "amesh/common/status.h"
#include "amesh/mesh/locator.h"
#include "amesh/mesh/mesh.h"
#include "amesh/metric/interpolation.h"
#include "amesh/metric/metric2.h"
#include "amesh/metric/metric_field.h"

namespace amesh {

class BackgroundField final : public MetricField {
 public:
  // One metric per vertex of `mesh`. Validates: at least one triangle, every triangle index in
  // range, every triangle positively oriented, every metric SPD and finite ("metric at vertex 12:
  // not positive definite ..."), metrics.size() == number of vertices. Quads are split along
  // v0-v2 into two triangles. (Re)builds the adjacency.
  static Expected<std::shared_ptr<const BackgroundField>> create(
      Mesh mesh, std::vector<Metric2> metrics,
      MetricInterpolation interpolation = MetricInterpolation::kLinearSize);

  Metric2 at(Vec2 p, LocateHint& hint) const override;
  using MetricField::at;
  std::string describe() const override;

  // The background mesh (triangles only, with adjacency).
  const Mesh& mesh() const { return mesh_; }
  // The interpolated tensor per vertex (M_i^(-1/2), ln M_i or M_i: to_interpolated()).
  const std::vector<Sym2>& interpolated() const { return stored_; }
  MetricInterpolation interpolation() const { return mode_; }
  // M_i per vertex, as given.
  const std::vector<Metric2>& metrics() const { return metrics_; }

 private:
  BackgroundField(Mesh mesh, std::vector<Metric2> metrics, std::vector<Sym2> stored,
                  MetricInterpolation mode)
      : mesh_(std::move(mesh)),
        locator_(Locator::build(mesh_)),
        metrics_(std::move(metrics)),
        stored_(std::move(stored)),
        mode_(mode) {}

  Mesh mesh_;
  Locator locator_;  // built from mesh_ (declared after it)
  std::vector<Metric2> metrics_;
  std::vector<Sym2> stored_;
  MetricInterpolation mode_;
};

}  // namespace amesh
