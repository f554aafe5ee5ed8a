// File: client/cli/cli_util.h
//
// Small helpers shared by the `amesh` subcommands: error reporting with the documented exit
// codes, the metric options (--case/--eps/--scale/--param or --metric BG.mesh BG.sol) and
// building a MetricField from them, interrupt handling, writing text files.
//
//   MetricOptions mo;
//   add_metric_options(sub, mo);                      // in register_<name>
//   auto field = make_metric(mo);                     // in the callback
//   if (!field) return fail("stats", field.status(), kExitInput);
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "amesh/common/status.h"
#include "amesh/metric/metric_field.h"
#include "commands.h"

namespace CLI {
class App;
}

namespace amesh::cli {

// Prints "amesh <command>: <message>" to stderr and returns `code`.
int fail(const std::string& command, const std::string& message, int code);
// Same with the status text ("PARSE_ERROR: line 12: ...") after `what`.
int fail(const std::string& command, const std::string& what, const Status& status, int code);
// Exit code for a Status from reading input: 4 when cancelled, 3 for internal errors and
// unimplemented features, 2 otherwise.
int input_exit_code(const Status& status);

struct MetricOptions {
  std::string case_name;                // --case
  std::optional<double> eps, scale;     // --eps, --scale
  std::vector<std::string> params;      // --param key=value (any parameter of the case)
  std::vector<std::string> background;  // --metric BG.mesh BG.sol
  bool given() const { return !case_name.empty() || !background.empty(); }
  std::string describe() const;
};
// Adds --case, --eps, --scale, --param and --metric to `sub` (--case and --metric exclude
// each other).
void add_metric_options(CLI::App* sub, MetricOptions& options);
// The analytic field of the case, or the background field of BG.mesh with the first type-3
// (tensor) field of BG.sol. INVALID_ARGUMENT / PARSE_ERROR / NOT_FOUND naming the culprit.
Expected<std::shared_ptr<const MetricField>> make_metric(const MetricOptions& options);
// "key=value" pairs to a map; INVALID_ARGUMENT naming a malformed pair.
Expected<std::map<std::string, double>> parse_params(const std::vector<std::string>& pairs);

// SIGINT/SIGTERM set a flag instead of killing the process (a second signal kills it).
void install_interrupt_handler();
bool interrupted();

// Writes `text` to `path` (IO_ERROR naming the path).
Status write_text_file(const std::string& path, const std::string& text);

// Registers a placeholder subcommand that prints "not implemented in this build" and exits 3.
void register_unavailable(CLI::App& app, Context& ctx, const std::string& name,
                          const std::string& description, const std::string& why);

}  // namespace amesh::cli
