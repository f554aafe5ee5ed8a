// The `amesh` command line: local tools (stats, convert) and the client of an amesh server
// (adapt, health, capabilities). One file per subcommand; see commands.h for the registration
// interface and the exit codes:
//   0 ok, 1 usage error, 2 input error (missing/malformed file, bad metric, unknown case),
//   3 failure (meshing, server, writing output, not in this build), 4 cancelled (interrupted).
#include <exception>
#include <iostream>
#include <new>

#include <CLI/CLI.hpp>

#include "cli_util.h"
#include "commands.h"

#ifndef AMESH_VERSION
#define AMESH_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace amesh::cli;
  CLI::App app{"amesh: metric-aligned anisotropic 2D mesh adaptation (tools and client)", "amesh"};
  app.footer(kExitCodesHelp);
  app.set_version_flag("--version", AMESH_VERSION);
  app.require_subcommand(1, 1);
  Context ctx;
  app.add_flag("-v,--verbose", ctx.verbosity, "more output on stderr (repeatable)");

  register_stats(app, ctx);
  register_convert(app, ctx);
#if AMESH_CLI_REMOTE
  register_adapt(app, ctx);
  register_health(app, ctx);
  register_capabilities(app, ctx);
#else
  const char* why = "built without the gRPC client library";
  register_unavailable(app, ctx, "adapt", "Adapt a mesh on an amesh server", why);
  register_unavailable(app, ctx, "health", "Ask an amesh server whether it is serving", why);
  register_unavailable(app, ctx, "capabilities", "List what an amesh server offers", why);
#endif
  install_interrupt_handler();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help / --version end here with 0; every other parse error is a usage error.
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  } catch (const std::bad_alloc&) {
    std::cerr << "amesh: out of memory\n";
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "amesh: internal error: " << e.what() << "\n";
    return kExitFailure;
  }
  return ctx.exit_code;
}
