// File: amesh/quality/picture.h
//
// A picture of a mesh and its quality report as one SVG file: the mesh on the left (triangles
// and quads, thin strokes, optionally filled by metric quality or largest angle) and the
// 10-degree angle histogram with the report's headline figures on the right. Every element
// is one <polygon>; stroke width scales with the element size, so meshes of a few 100k
// elements stay readable (file size grows ~60 bytes per element).
//
//   amesh::PictureOptions o;
//   o.colour = amesh::PictureOptions::Colour::kQuality;
//   o.field = &field;  // needed for kQuality
//   AMESH_RETURN_IF_ERROR(amesh::write_svg(mesh, report, "pic.svg", o));
#pragma once

#include <string>

#include "amesh/common/status.h"
#include "amesh/mesh/mesh.h"
#include "amesh/metric/metric_field.h"
#include "amesh/quality/quality_report.h"

namespace amesh {

struct PictureOptions {
  enum class Colour {
    kPlain,     // light grey elements
    kQuality,   // metric quality, 0 (red) .. 1 (green); needs `field`
    kMaxAngle,  // largest corner angle, 60 (green) .. 180 (red) degrees
  };
  Colour colour = Colour::kPlain;
  const MetricField* field = nullptr;  // for Colour::kQuality; not owned
  int size = 900;                      // px of the longer side of the mesh panel, [100, 20000]
  bool histogram = true;               // the angle histogram and figures panel
  std::string title;                   // printed above the figures
};

// The SVG text. INVALID_ARGUMENT for kQuality without a field or a size out of range.
Expected<std::string> render_svg(const Mesh& mesh, const QualityReport& report,
                                 const PictureOptions& options = {});
// render_svg() written to `path` (IO_ERROR when it cannot be written).
Status write_svg(const Mesh& mesh, const QualityReport& report, const std::string& path,
                 const PictureOptions& options = {});

}  // namespace amesh
