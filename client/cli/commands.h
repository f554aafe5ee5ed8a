// File: client/cli/commands.h
//
// The `amesh` command line: one file per subcommand, each exposing
//
//   void register_<name>(CLI::App& app, Context& ctx);
//
// which adds the subcommand with its options to `app` and sets a callback that runs after a
// successful parse and stores the subcommand's exit code in ctx.exit_code. main.cc registers
// them all. Errors go to stderr as "amesh <subcommand>: <what went wrong>"; nothing throws out
// of a callback on bad input.
//
// Exit codes (also in `amesh --help`):
//   0  ok
//   1  usage error (bad or missing arguments, unsupported output format)
//   2  input error (missing or malformed file, bad metric, unknown case, rejected by the server
//      as INVALID_ARGUMENT)
//   3  failure (meshing failed, server unreachable or failing, output could not be written,
//      feature not in this build)
//   4  cancelled (interrupted by SIGINT/SIGTERM, deadline exceeded)
#pragma once

namespace CLI {
class App;
}

namespace amesh::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitUsage = 1,
  kExitInput = 2,
  kExitFailure = 3,
  kExitCancelled = 4,
};

inline constexpr const char* kExitCodesHelp =
    "Exit codes: 0 ok, 1 usage error, 2 input error (missing/malformed file, bad metric, "
    "unknown case), 3 failure (meshing, server, writing output, not in this build), "
    "4 cancelled (interrupted, deadline).";

// Shared by main and the subcommands.
struct Context {
  int exit_code = kExitOk;  // set by the subcommand that ran
  int verbosity = 0;        // -v given n times
};

// Local subcommands (need only the core).
void register_stats(CLI::App& app, Context& ctx);
void register_convert(CLI::App& app, Context& ctx);
// Remote subcommands (need the gRPC client library, amesh_client).
void register_adapt(CLI::App& app, Context& ctx);
void register_health(CLI::App& app, Context& ctx);
void register_capabilities(CLI::App& app, Context& ctx);

}  // namespace amesh::cli
