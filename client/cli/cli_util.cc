// Helpers shared by the amesh subcommands (see cli_util.h).
#include "cli_util.h"

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "amesh/io/io.h"
#include "amesh/metric/analytic_field.h"
#include "amesh/metric/background_field.h"

namespace amesh::cli {

int fail(const std::string& command, const std::string& message, int code) {
  std::cerr << "amesh " << command << ": " << message << "\n";
  return code;
}

int fail(const std::string& command, const std::string& what, const Status& status, int code) {
  return fail(command, what + ": " + status.to_string(), code);
}

int input_exit_code(const Status& status) {
  switch (status.code()) {
    case StatusCode::kCancelled:
      return kExitCancelled;
    case StatusCode::kInternal:
    case StatusCode::kUnimplemented:
      return kExitFailure;
    default:
      return kExitInput;
  }
}

std::string MetricOptions::describe() const {
  if (!background.empty()) {
    std::string s = "background";
    for (const auto& b : background) s += " " + b;
    return s;
  }
  return "case " + case_name;
}

void add_metric_options(CLI::App* sub, MetricOptions& o) {
  auto* c = sub->add_option("--case", o.case_name,
                            "analytic metric: cross, circle, diag, chi, uniform, isotropic_ramp");
  sub->add_option("--eps", o.eps, "eps of a Hessian case (diag, chi); default: calibrated")
      ->needs(c);
  sub->add_option("--scale", o.scale, "metric scale (divides eps for diag/chi)")->needs(c);
  sub->add_option("--param", o.params, "other case parameter, key=value (repeatable)")
      ->allow_extra_args(false)
      ->needs(c);
  auto* m = sub->add_option("--metric", o.background,
                            "background metric: BG.mesh BG.sol (a type-3 tensor field)")
                ->expected(2)
                ->type_name("MESH SOL");
  c->excludes(m);
}

Expected<std::map<std::string, double>> parse_params(const std::vector<std::string>& pairs) {
  std::map<std::string, double> out;
  for (const auto& p : pairs) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0)
      return invalid_argument("--param '" + p + "': expected key=value");
    const std::string key = p.substr(0, eq), val = p.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(val.c_str(), &end);
    if (val.empty() || end != val.c_str() + val.size())
      return invalid_argument("--param '" + p + "': '" + val + "' is not a number");
    out[key] = v;
  }
  return out;
}

Expected<std::shared_ptr<const MetricField>> make_metric(const MetricOptions& o) {
  if (!o.background.empty()) {
    if (o.background.size() != 2)
      return invalid_argument("--metric needs two files: BG.mesh BG.sol");
    AMESH_ASSIGN_OR_RETURN(Mesh bg, io::read_mesh(o.background[0]));
    auto sol = io::read_sol(o.background[1], bg.num_vertices());
    if (!sol) return sol.status().with_context(o.background[1]);
    const io::Field* tensor = nullptr;
    for (const auto& f : sol->fields) {
      if (f.type == io::FieldType::kTensor) {
        tensor = &f;
        break;
      }
    }
    if (tensor == nullptr) {
      std::string types;
      for (const auto& f : sol->fields)
        types += (types.empty() ? "" : ", ") + std::to_string(static_cast<int>(f.type));
      return invalid_argument(o.background[1] + ": no metric field (type 3, m11 m12 m22) among " +
                              std::to_string(sol->fields.size()) + " field(s) of type " +
                              (types.empty() ? "-" : types));
    }
    const std::size_t nv = bg.xy.size();
    if (tensor->values.size() != 3 * nv)
      return invalid_argument(o.background[1] + ": " + std::to_string(tensor->values.size() / 3) +
                              " tensors for " + std::to_string(nv) + " vertices");
    std::vector<Metric2> metrics(nv);
    for (std::size_t i = 0; i < nv; ++i)
      metrics[i] = {tensor->values[3 * i], tensor->values[3 * i + 1], tensor->values[3 * i + 2]};
    auto field = BackgroundField::create(std::move(bg), std::move(metrics));
    if (!field) return field.status().with_context("--metric " + o.background[0]);
    return std::shared_ptr<const MetricField>(*field);
  }
  if (o.case_name.empty()) return invalid_argument("no metric: give --case NAME or --metric");
  AMESH_ASSIGN_OR_RETURN(auto params, parse_params(o.params));
  if (o.eps) params["eps"] = *o.eps;
  if (o.scale) params["scale"] = *o.scale;
  return make_analytic_field(o.case_name, params);
}

namespace {
std::atomic<int> g_signals{0};
extern "C" void on_signal(int sig) {
  if (g_signals.fetch_add(1) >= 1) {  // second signal: default action
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}
}  // namespace

void install_interrupt_handler() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool interrupted() { return g_signals.load() > 0; }

Status write_text_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) return io_error("cannot open " + path + " for writing");
  f << text;
  f.close();
  if (!f) return io_error("writing " + path + " failed");
  return {};
}

void register_unavailable(CLI::App& app, Context& ctx, const std::string& name,
                          const std::string& description, const std::string& why) {
  auto* sub = app.add_subcommand(name, description + " [not in this build]");
  sub->allow_extras();
  sub->callback([&ctx, name, why] {
    ctx.exit_code = fail(name, "not implemented in this build (" + why + ")", kExitFailure);
  });
}

}  // namespace amesh::cli
