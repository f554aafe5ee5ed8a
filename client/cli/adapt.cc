// `amesh adapt`: placeholder until the service side of the CLI lands (owned by the service
// work; replace this file). Registers the subcommand and exits 3, "not implemented in this
// build".
#include <CLI/CLI.hpp>

#include "cli_util.h"
#include "commands.h"

namespace amesh::cli {

void register_adapt(CLI::App& app, Context& ctx) {
  register_unavailable(
      app, ctx, "adapt",
      "Adapt a mesh on an amesh server (streams the domain and metric, writes the result)",
      "placeholder");
}

}  // namespace amesh::cli
