// `amesh capabilities`: placeholder until the service side of the CLI lands (owned by the service
// work; replace this file). Registers the subcommand and exits 3, "not implemented in this
// build".
#include <CLI/CLI.hpp>

#include "cli_util.h"
#include "commands.h"

namespace amesh::cli {

void register_capabilities(CLI::App& app, Context& ctx) {
  register_unavailable(app, ctx, "capabilities",
                       "List what an amesh server offers (metric sources, limits, versions)",
                       "placeholder");
}

}  // namespace amesh::cli
