#!/usr/bin/env bash
# Writes the upload_fuzz seeds (tests/fuzz/corpus/upload_fuzz): small Adapt uploads, each a
# sequence of AdaptRequest messages in text form, encoded with protoc and framed as the harness
# reads them (2-byte little-endian length, then the message).
#   tests/fuzz/make_upload_corpus.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
out=tests/fuzz/corpus/upload_fuzz
mkdir -p "$out"

# seed NAME MESSAGE...: one file, one message per argument.
seed() {
  local name=$1
  shift
  : >"$out/$name"
  for text in "$@"; do
    local bin
    bin=$(mktemp)
    printf '%s\n' "$text" | protoc -I proto --encode=amesh.v1.AdaptRequest \
      proto/amesh/v1/mesh_adapter.proto >"$bin"
    local n
    n=$(stat -c %s "$bin")
    printf "\\x$(printf %02x $((n & 255)))\\x$(printf %02x $((n >> 8)))" >>"$out/$name"
    cat "$bin" >>"$out/$name"
    rm -f "$bin"
  done
}

square_xy='vertices { xy: [0, 0, 1, 0, 1, 1, 0, 1] }'
square_edges='boundary_edges { vertices: [0, 1, 1, 2, 2, 3, 3, 0] refs: [1, 2, 3, 4] }'
square_tris='triangles { vertices: [0, 1, 2, 0, 2, 3] }'

seed analytic_square \
  'header { num_vertices: 4 num_boundary_edges: 4 num_corners: 4 metric { analytic { name: "uniform" params { key: "h" value: 0.1 } } } request_id: "seed-1" }' \
  "$square_xy" "$square_edges" 'corners { vertices: [0, 1, 2, 3] }'

seed per_vertex_metric \
  'header { num_vertices: 4 num_triangles: 2 metric { per_vertex {} interpolation: METRIC_INTERPOLATION_LOG_EUCLIDEAN sample_gradation: 1.5 } options { placement: PLACEMENT_ADVANCING_FRONT hmin: 0.01 hmax: 0.5 } }' \
  'vertices { xy: [0, 0, 1, 0] refs: [1, 1] }' 'vertices { xy: [1, 1, 0, 1] refs: [2, 2] }' \
  "$square_tris" 'metric { m: [100, 0, 100, 100, 0, 100] }' 'metric { m: [400, 10, 100, 1, 0, 1] }'

seed field_metric_transfer \
  'header { num_vertices: 4 num_triangles: 2 field_names: ["u", "w"] transfer_fields: ["w"] transfer_mode: TRANSFER_MODE_CONSERVATIVE metric { from_field { field: "u" norm: 2 complexity: 100 gradation: 1.5 } } output_chunk_bytes: 1 }' \
  "$square_xy" "$square_tris" 'field { name: "u" values: [0, 1, 2, 3] }' \
  'field { name: "w" values: [1, 1] }' 'field { name: "w" values: [1, 1] }'

seed fields_metric \
  'header { num_vertices: 4 num_triangles: 2 num_boundary_edges: 4 field_names: ["a", "b"] metric { from_fields { fields { field: "a" max_anisotropy: 10 } fields { field: "b" hmin: 0.001 hmax: 1 } complexity: 50 gradation: 2 } } options { quad_dominant: true corner_angle_deg: 45 equilateral_below: 2 max_vertices: 100 } }' \
  "$square_xy" "$square_tris" "$square_edges" 'field { name: "a" values: [0, 1, 0, 1] }' \
  'field { name: "b" values: [1, 0, 1, 0] }'

seed header_only_over_limits \
  'header { num_vertices: 1000000 num_triangles: 2000000 metric { analytic { name: "chi" } } }'
