// `amesh convert IN OUT`: a mesh from one format to another (.mesh .meshb .msh in; .mesh
// .meshb .msh .vtu out), carrying the per-vertex fields: those of a .msh input and of
// --sol IN.sol go into a .msh/.vtu output and, with --sol-out, into a .sol/.solb file (Medit
// meshes carry no fields). A .vtu output gets the cells' largest angle, and their metric
// quality when a metric is given (--case / --metric).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "amesh/io/io.h"
#include "amesh/quality/quality_report.h"
#include "cli_util.h"
#include "commands.h"

namespace amesh::cli {
namespace {

struct ConvertOptions {
  std::string in, out, sol_in, sol_out;
  int meshb_version = 2;
  MetricOptions metric;
};

bool carries_fields(io::Format f) { return f == io::Format::kGmsh || f == io::Format::kVtu; }

int run_convert(const ConvertOptions& o) {
  const std::string cmd = "convert";
  // Check the output names before reading anything.
  auto out_format = io::format_from_path(o.out);
  if (!out_format || *out_format == io::Format::kSol || *out_format == io::Format::kSolBinary)
    return fail(cmd, o.out + ": unsupported output format (use .mesh, .meshb, .msh or .vtu)",
                kExitUsage);
  if (!o.sol_out.empty()) {
    auto f = io::format_from_path(o.sol_out);
    if (!f || (*f != io::Format::kSol && *f != io::Format::kSolBinary))
      return fail(cmd, o.sol_out + ": --sol-out must end in .sol or .solb", kExitUsage);
  }

  auto in = io::read_mesh_with_fields(o.in);
  if (!in) return fail(cmd, "cannot read " + o.in, in.status(), input_exit_code(in.status()));
  Mesh& mesh = in->mesh;
  std::vector<io::Field> fields = std::move(in->fields);
  if (!o.sol_in.empty()) {
    auto sol = io::read_sol(o.sol_in, mesh.num_vertices());
    if (!sol)
      return fail(cmd, "cannot read " + o.sol_in, sol.status(), input_exit_code(sol.status()));
    for (auto& f : sol->fields) fields.push_back(std::move(f));
  }

  io::WriteOptions wo;
  wo.meshb_version = o.meshb_version;
  if (*out_format == io::Format::kVtu) {
    wo.cell_fields.push_back({"max_angle", io::FieldType::kScalar, element_max_angle(mesh)});
    if (o.metric.given()) {
      auto field = make_metric(o.metric);
      if (!field)
        return fail(cmd, "bad metric (" + o.metric.describe() + ")", field.status(),
                    input_exit_code(field.status()));
      wo.cell_fields.push_back(
          {"quality_metric", io::FieldType::kScalar, element_metric_quality(mesh, **field)});
    }
  }
  const bool in_mesh = carries_fields(*out_format);
  if (Status st = io::write_mesh(mesh, o.out, in_mesh ? fields : std::vector<io::Field>{}, wo);
      !st.ok()) {
    // Bad content (an index out of range, a NaN) is the input's fault; a refused write is not.
    const int code = st.code() == StatusCode::kIoError ? kExitFailure : kExitInput;
    return fail(cmd, "cannot write " + o.out, st, code);
  }
  if (!o.sol_out.empty()) {
    io::Solution sol;
    sol.num_vertices = mesh.num_vertices();
    sol.fields = fields;
    if (Status st = io::write_sol(sol, o.sol_out, wo); !st.ok())
      return fail(cmd, "cannot write " + o.sol_out, st,
                  st.code() == StatusCode::kIoError ? kExitFailure : kExitInput);
  } else if (!fields.empty() && !in_mesh) {
    std::cerr << "amesh convert: note: " << fields.size()
              << " vertex field(s) not written (Medit meshes carry none): add --sol-out OUT.sol\n";
  }
  return kExitOk;
}

}  // namespace

void register_convert(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<ConvertOptions>();
  auto* sub = app.add_subcommand(
      "convert", "Convert a mesh between .mesh, .meshb, .msh (and .vtu output), with its fields");
  sub->add_option("input", o->in, "input mesh (.mesh, .meshb, .msh)")->required();
  sub->add_option("output", o->out, "output mesh (.mesh, .meshb, .msh, .vtu)")->required();
  sub->add_option("--sol", o->sol_in, "per-vertex fields of the input (.sol, .solb)");
  sub->add_option("--sol-out", o->sol_out, "write the per-vertex fields to this .sol/.solb");
  sub->add_option("--meshb-version", o->meshb_version, "version of binary Medit output")
      ->check(CLI::IsMember({2, 3, 4}));
  add_metric_options(sub, o->metric);
  sub->callback([o, &ctx] { ctx.exit_code = run_convert(*o); });
}

}  // namespace amesh::cli
