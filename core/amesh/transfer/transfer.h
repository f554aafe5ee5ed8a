// File: amesh/transfer/transfer.h
//
// Solution transfer: a P1 scalar field (one value per vertex) on a source mesh, carried onto the
// vertices of a target mesh (typically the adapted mesh of the same domain), two ways:
//
//  * kP1 (interpolation): each target vertex is located in the source mesh (a walk from the
//    source triangle of a neighbouring target vertex, with amesh::Locator as fallback) and gets
//    the barycentric interpolant there. Bitwise exact at target vertices that coincide with a
//    source vertex; a target vertex outside the source mesh (a curved boundary resampled by
//    chords, a mismatch in rounding) takes the value at the nearest point of the source
//    boundary. Reproduces every linear field.
//
//  * kConservative (Galerkin L2 projection on the exact supermesh, Farrell et al. 2009): the
//    target P1 field u minimising ||u - u_src||_L2, from M u = B u_src where M is the target's
//    consistent mass matrix and B_ij = integral of phi_i (target) phi_j (source), integrated
//    exactly on the intersection polygons of every target triangle with the source triangles it
//    overlaps (convex clipping). Because constants lie in both spaces, the integral is
//    preserved: integral of u over the target = integral of u_src over (source ∩ target), to
//    rounding (about 1e-15 relative; a final constant correction absorbs the solver's residual).
//    Where the two domains coincide that is the source integral. Reproduces every linear field
//    on the overlap; may overshoot near steep layers (an L2 projection, not monotone).
//
// Quads (source or target) are split into triangles (v0 v1 v2) and (v0 v2 v3), the same split
// as amesh::signed_area (v1-v3 instead when the quad is reflex at v1 or v3, so that both halves
// are positive); a source field on a quad is P1 on that split, and the conservative
// target space is P1 on the split target. Neither mesh needs its adjacency built (the
// transfer builds what it needs on private copies).
//
//   AMESH_ASSIGN_OR_RETURN(std::vector<double> u_new, transfer_p1(old_mesh, u_old, new_mesh));
//   AMESH_ASSIGN_OR_RETURN(std::vector<double> m_new,
//                          transfer_conservative(old_mesh, mass, new_mesh, cancel));
//   // Several fields between the same meshes: locate / build the supermesh once.
//   AMESH_ASSIGN_OR_RETURN(FieldTransfer t,
//                          FieldTransfer::build(old_mesh, new_mesh, TransferMode::kConservative));
//   for (auto& f : fields) { AMESH_ASSIGN_OR_RETURN(f.values, t.apply(f.values)); }
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "amesh/common/status.h"
#include "amesh/mesh/mesh.h"

namespace amesh {

enum class TransferMode {
  kP1,            // interpolation by point location
  kConservative,  // L2 projection on the supermesh, preserves the integral
};
const char* transfer_mode_name(TransferMode mode);  // "p1", "conservative"

// Polled every few thousand vertices / triangles; true = stop with CANCELLED.
using TransferCancelFn = std::function<bool()>;

struct TransferStats {
  TransferMode mode = TransferMode::kP1;
  // kP1 (from the build): target vertices outside the source (by more than 1e-10 of its extent;
  // all outside ones take the value at the nearest point of the source boundary), and target
  // vertices on a source vertex (copied).
  std::int64_t outside_vertices = 0;
  std::int64_t coincident_vertices = 0;
  // kConservative (from the apply): the supermesh and the mass-matrix solve.
  std::int64_t supermesh_polygons = 0;  // non-empty (target triangle ∩ source triangle)
  double source_area = 0.0;             // area of the source mesh
  double target_area = 0.0;             // area of the target mesh
  double overlap_area = 0.0;     // area of target ∩ source (= both areas when the domains match:
                                 // when it is below source_area, the source's integral over the
                                 // rest is not carried over)
  int solver_iterations = 0;     // Jacobi-preconditioned CG, largest over the fields
  double solver_residual = 0.0;  // relative residual ||M u - b|| / ||b||, largest
};

// A transfer from one source mesh to one target mesh, built once and applied to any number of
// fields. Cheap to copy (shares its immutable data); apply() may run concurrently.
// Memory: kP1 keeps 3 indices and 3 weights per target vertex; kConservative keeps the two
// triangulations, a point locator and nothing per supermesh polygon (the supermesh is walked
// again by each apply_all(), for all its fields at once).
class FieldTransfer {
 public:
  // Locates the target vertices (kP1) or prepares the triangulations (kConservative).
  // INVALID_ARGUMENT (naming "source" / "target" and the element or vertex): a source without
  // elements, an element vertex index out of range, a non-finite coordinate, an element that is
  // not counter-clockwise (signed area <= 0), an edge shared by more than two triangles; for
  // kConservative also a target vertex in no element. CANCELLED when `cancel` said stop.
  static Expected<FieldTransfer> build(const Mesh& from, const Mesh& to, TransferMode mode,
                                       const TransferCancelFn& cancel = {});

  // The field on the target's vertices. INVALID_ARGUMENT: values.size() != the source's vertex
  // count, or a NaN / infinite value (naming its index). CANCELLED when `cancel` said stop.
  // `stats`, when given, receives the statistics of the build and of this apply.
  Expected<std::vector<double>> apply(std::span<const double> values,
                                      const TransferCancelFn& cancel = {},
                                      TransferStats* stats = nullptr) const;
  // Several fields at once (one supermesh walk for all of them); errors name the field's
  // position ("fields[2].values[17]: NaN").
  Expected<std::vector<std::vector<double>>> apply_all(
      std::span<const std::span<const double>> fields, const TransferCancelFn& cancel = {},
      TransferStats* stats = nullptr) const;

  TransferMode mode() const;
  Index source_vertices() const;
  Index target_vertices() const;

  struct Impl;

 private:
  explicit FieldTransfer(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

// FieldTransfer::build(from, to, mode).apply(values) for one field.
Expected<std::vector<double>> transfer_field(const Mesh& from, std::span<const double> values,
                                             const Mesh& to, TransferMode mode,
                                             const TransferCancelFn& cancel = {});
Expected<std::vector<double>> transfer_p1(const Mesh& from, std::span<const double> values,
                                          const Mesh& to, const TransferCancelFn& cancel = {});
Expected<std::vector<double>> transfer_conservative(const Mesh& from,
                                                    std::span<const double> values, const Mesh& to,
                                                    const TransferCancelFn& cancel = {});

// Exact integral of a P1 field over a mesh (triangles, and quads split as above):
// sum over triangles of |K| times the mean of its vertex values. 0 when values.size() differs
// from the vertex count or an index is out of range.
double integrate_p1(const Mesh& mesh, std::span<const double> values);

}  // namespace amesh
