// `amesh health [--server HOST:PORT] [--service NAME]`: grpc.health.v1 Check of an amesh server.
// Prints SERVING / NOT_SERVING (or JSON with --json). Exit 0 when serving, 3 when not serving or
// unreachable (see commands.h).
#include <chrono>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "amesh/client/connection.h"
#include "cli_util.h"
#include "commands.h"
#include "remote_options.h"

namespace amesh::cli {
namespace {

struct HealthOptions {
  std::string server = "localhost:50051";
  std::string service;
  client::Connection conn;
  double timeout = 5.0;
  bool json = false;
};

int run_health(const HealthOptions& o) {
  client::Connection c = o.conn;
  c.target = o.server;
  auto cl = client::connect(c);
  if (!cl) return fail("health", cl.error().to_string(), kExitUsage);
  const auto deadline = std::chrono::system_clock::now() +
                        std::chrono::duration_cast<std::chrono::system_clock::duration>(
                            std::chrono::duration<double>(o.timeout));
  auto h = cl->health(o.service, deadline);
  if (!h) {
    if (o.json) {
      nlohmann::ordered_json j;
      j["server"] = o.server;
      j["service"] = o.service;
      j["status"] = "UNREACHABLE";
      j["error"] = h.error().to_string();
      std::cout << j.dump() << "\n";
    }
    return fail("health", "server " + o.server + ": " + h.error().to_string(), kExitFailure);
  }
  if (o.json) {
    nlohmann::ordered_json j;
    j["server"] = o.server;
    j["service"] = o.service;
    j["status"] = client::health_status_name(*h);
    std::cout << j.dump() << "\n";
  } else {
    std::cout << client::health_status_name(*h) << "\n";
  }
  return *h == client::HealthStatus::kServing ? kExitOk : kExitFailure;
}

}  // namespace

void register_health(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<HealthOptions>();
  auto* sub = app.add_subcommand(
      "health", "Ask an amesh server whether it is serving (grpc.health.v1); exit 0 if so");
  sub->add_option("--server", o->server, "server target (host:port, dns:///..., ipv4:a:p,b:p)")
      ->envname("AMESH_SERVER")
      ->capture_default_str();
  sub->add_option("--service", o->service,
                  "service to check: \"\" (the server) or amesh.v1.MeshAdapter");
  add_connection_options(sub, o->conn);
  sub->add_option("--timeout", o->timeout, "seconds to wait for the answer")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_flag("--json", o->json, "print {\"server\", \"service\", \"status\"} as JSON");
  sub->callback([o, &ctx] { ctx.exit_code = run_health(*o); });
}

}  // namespace amesh::cli
