// `amesh health`: placeholder until the service side of the CLI lands (owned by the service
// work; replace this file). Registers the subcommand and exits 3, "not implemented in this
// build".
#include <CLI/CLI.hpp>

#include "cli_util.h"
#include "commands.h"

namespace amesh::cli {

void register_health(CLI::App& app, Context& ctx) {
  register_unavailable(app, ctx, "health",
                       "Ask an amesh server whether it is serving (grpc.health.v1)", "placeholder");
}

}  // namespace amesh::cli
