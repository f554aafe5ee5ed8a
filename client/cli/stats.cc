// `amesh stats MESH (--case NAME [--eps E] [--scale S] | --metric BG.mesh BG.sol)`: the quality
// report of a mesh against a metric (DESIGN.md §4, the figures of shared/eval/evaluate.py),
// printed as a table, or as JSON with --json; --out writes the JSON, --picture an SVG.
#include <chrono>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "amesh/io/io.h"
#include "amesh/quality/picture.h"
#include "amesh/quality/quality_report.h"
#include "cli_util.h"
#include "commands.h"

namespace amesh::cli {
namespace {

struct StatsOptions {
  std::string mesh;
  MetricOptions metric;
  bool json = false;
  std::string out, picture, colour = "quality";
  int threads = 0;
  bool fail_invalid = false;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run_stats(const StatsOptions& o, int verbosity) {
  const std::string cmd = "stats";
  auto t0 = std::chrono::steady_clock::now();
  auto mesh = io::read_mesh(o.mesh);
  if (!mesh)
    return fail(cmd, "cannot read " + o.mesh, mesh.status(), input_exit_code(mesh.status()));
  auto field = make_metric(o.metric);
  if (!field)
    return fail(cmd, "bad metric (" + o.metric.describe() + ")", field.status(),
                input_exit_code(field.status()));
  if (verbosity > 0)
    std::cerr << "amesh stats: read " << o.mesh << " and the metric in " << seconds_since(t0)
              << " s\n";
  QualityOptions qo;
  qo.threads = o.threads;
  const QualityReport report = compute_quality(*mesh, **field, qo);
  if (verbosity > 0) std::cerr << "amesh stats: report in " << report.compute_seconds << " s\n";

  if (!o.out.empty()) {
    if (Status st = write_text_file(o.out, to_json(report) + "\n"); !st.ok())
      return fail(cmd, "cannot write the report", st, kExitFailure);
  }
  if (!o.picture.empty()) {
    PictureOptions po;
    po.colour = o.colour == "quality" ? PictureOptions::Colour::kQuality
                : o.colour == "angle" ? PictureOptions::Colour::kMaxAngle
                                      : PictureOptions::Colour::kPlain;
    po.field = field->get();
    po.title = o.mesh + " (" + o.metric.describe() + ")";
    if (Status st = write_svg(*mesh, report, o.picture, po); !st.ok())
      return fail(cmd, "cannot write the picture", st, kExitFailure);
  }
  if (o.json)
    std::cout << to_json(report) << "\n";
  else
    std::cout << to_text(report);
  if (o.fail_invalid && !report.validity.ok)
    return fail(cmd, "the mesh is not valid: " + report.validity.first_problem, kExitFailure);
  return kExitOk;
}

}  // namespace

void register_stats(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<StatsOptions>();
  auto* sub = app.add_subcommand(
      "stats",
      "Quality report of a mesh in a metric (angles, metric edge lengths and quality, "
      "alignment, validity)");
  sub->add_option("mesh", o->mesh, "mesh file (.mesh, .meshb, .msh)")->required();
  add_metric_options(sub, o->metric);
  sub->add_flag("--json", o->json, "print the report as JSON instead of a table");
  sub->add_option("--out", o->out, "also write the JSON report to this file");
  sub->add_option("--picture", o->picture, "write an SVG picture (mesh + angle histogram)");
  sub->add_option("--colour,--color", o->colour, "picture fill: quality, angle or none")
      ->check(CLI::IsMember({"quality", "angle", "none"}));
  sub->add_option("--threads", o->threads, "threads for the metric evaluations (0 = all cores)")
      ->check(CLI::Range(0, 256));
  sub->add_flag("--fail-invalid", o->fail_invalid, "exit 3 when the mesh is not valid");
  sub->callback([o, sub, &ctx] {
    if (!o->metric.given()) {
      ctx.exit_code =
          fail("stats", "a metric is needed: --case NAME or --metric BG.mesh BG.sol", kExitUsage);
      std::cerr << sub->help();
      return;
    }
    ctx.exit_code = run_stats(*o, ctx.verbosity);
  });
}

}  // namespace amesh::cli
