// `amesh capabilities [--server HOST:PORT | --local] [--json]`: what an amesh server offers —
// API version, analytic metrics, metric sources, placements, limits, workers and queue.
// Exit 0, or 3 when the server cannot be reached (see commands.h).
#include <chrono>
#include <iostream>
#include <memory>

#include <google/protobuf/util/json_util.h>
#include <CLI/CLI.hpp>

#include "amesh/client/connection.h"
#include "amesh/server/service.h"
#include "cli_util.h"
#include "commands.h"
#include "remote_options.h"

namespace amesh::cli {
namespace {

struct CapabilitiesOptions {
  std::string server = "localhost:50051";
  bool local = false;
  client::Connection conn;
  double timeout = 5.0;
  bool json = false;
};

template <typename List>
std::string joined(const List& items) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ", ") + std::string(i);
  return s;
}

int run_capabilities(const CapabilitiesOptions& o) {
  v1::Capabilities caps;
  if (o.local) {
    server::ServiceOptions so;
    so.workers = 1;
    server::MeshAdapterService(so).capabilities(&caps);
    caps.clear_workers();
    caps.clear_queue();
  } else {
    client::Connection c = o.conn;
    c.target = o.server;
    auto cl = client::connect(c);
    if (!cl) return fail("capabilities", cl.error().to_string(), kExitUsage);
    const auto deadline = std::chrono::system_clock::now() +
                          std::chrono::duration_cast<std::chrono::system_clock::duration>(
                              std::chrono::duration<double>(o.timeout));
    auto r = cl->capabilities(deadline);
    if (!r)
      return fail("capabilities", "server " + o.server + ": " + r.error().to_string(),
                  kExitFailure);
    caps = *r;
  }
  if (o.json) {
    std::string text;
    google::protobuf::util::JsonPrintOptions jo;
    jo.add_whitespace = true;
    jo.preserve_proto_field_names = true;
    jo.always_print_primitive_fields = true;
    if (!google::protobuf::util::MessageToJsonString(caps, &text, jo).ok())
      return fail("capabilities", "cannot print the answer as JSON", kExitFailure);
    std::cout << text;
    return kExitOk;
  }
  std::vector<std::string> placements;
  for (int p : caps.placements()) placements.push_back(v1::Placement_Name(p));
  std::cout << "api_version:        " << caps.api_version() << "\n"
            << "server_version:     " << caps.server_version() << "\n"
            << "analytic_metrics:   " << joined(caps.analytic_metrics()) << "\n"
            << "metric_sources:     " << joined(caps.metric_sources()) << "\n"
            << "placements:         " << joined(placements) << "\n"
            << "field_transfer:     " << (caps.field_transfer() ? "yes" : "no") << "\n"
            << "max_vertices:       " << caps.max_vertices() << "\n"
            << "max_request_bytes:  " << caps.max_request_bytes() << "\n"
            << "max_message_bytes:  " << caps.max_message_bytes() << "\n"
            << "output_chunk_bytes: " << caps.default_output_chunk_bytes() << " (max "
            << caps.max_output_chunk_bytes() << ")\n";
  if (!o.local)
    std::cout << "workers:            " << caps.workers() << "\n"
              << "queue:              " << caps.queue() << "\n"
              << "auth_required:      " << (caps.auth_required() ? "yes" : "no") << "\n"
              << "time limits (s):    upload idle " << caps.upload_idle_timeout_seconds()
              << ", download stall " << caps.download_stall_timeout_seconds() << ", call "
              << caps.max_call_duration_seconds() << " (0 = none)\n";
  return kExitOk;
}

}  // namespace

void register_capabilities(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<CapabilitiesOptions>();
  auto* sub = app.add_subcommand(
      "capabilities", "List what an amesh server offers (metrics, sources, limits, versions)");
  auto* server =
      sub->add_option("--server", o->server, "server target (host:port, dns:///..., ipv4:a:p,b:p)")
          ->envname("AMESH_SERVER")
          ->capture_default_str();
  sub->add_flag("--local", o->local, "what this build offers in process (adapt --local)")
      ->excludes(server);
  add_connection_options(sub, o->conn);
  sub->add_option("--timeout", o->timeout, "seconds to wait for the answer")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_flag("--json", o->json, "print the Capabilities message as JSON");
  sub->callback([o, &ctx] { ctx.exit_code = run_capabilities(*o); });
}

}  // namespace amesh::cli
