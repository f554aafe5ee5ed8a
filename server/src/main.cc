// amesh-server: the gRPC mesh-adaptation service (see amesh/server/server.h).
//
//   amesh-server --listen 0.0.0.0:50051 --max-concurrent 8 --queue 16 --log-format json
//                  --metrics-listen 0.0.0.0:9464 --tls-cert srv.pem --tls-key srv.key
//
// Every flag can also be set by an environment variable (AMESH_LISTEN, AMESH_MAX_CONCURRENT,
// AMESH_UPLOAD_IDLE_TIMEOUT, AMESH_MAX_CALL_DURATION, ...; the flag wins). SIGTERM / SIGINT: drain
// (health NOT_SERVING, refuse new calls, let running ones finish up to --grace-seconds), then exit
// 0; a second signal stops at once. Exit codes: 0 after a drain, 1 when the server cannot start, 2
// for bad flags.
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <pthread.h>
#include <CLI/CLI.hpp>

#include "amesh/server/server.h"

namespace {

std::optional<std::string> read_file(const std::string& path, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "cannot open '" + path + "'";
    return std::nullopt;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace amesh::server;
  CLI::App app{"amesh-server: metric-aligned anisotropic mesh adaptation over gRPC (amesh.v1)"};
  std::string listen = "0.0.0.0:50051", log_level = "info", log_format = "text";
  std::string metrics_listen, tls_cert, tls_key, client_ca, token_file;
  int workers = 0, queue = -1;
  std::uint64_t max_vertices = 10'000'000;
  double max_request_mb = 1024.0, grace_seconds = 30.0;
  double upload_idle_timeout = 30.0, download_stall_timeout = 60.0, max_call_duration = 3600.0;
  bool no_reflection = false;
  app.add_option("--listen", listen, "Address to serve gRPC on (host:port)")
      ->envname("AMESH_LISTEN")
      ->capture_default_str();
  app.add_option("--max-concurrent", workers,
                 "Adaptations running at once (worker threads; 0 = number of cores)")
      ->envname("AMESH_MAX_CONCURRENT")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--queue", queue,
                 "Admitted calls that may wait for a worker (-1 = 2 x workers); beyond workers + "
                 "queue calls get RESOURCE_EXHAUSTED")
      ->envname("AMESH_QUEUE")
      ->check(CLI::Range(-1, 1000000))
      ->capture_default_str();
  app.add_option("--max-vertices", max_vertices, "Largest input and output vertex count")
      ->envname("AMESH_MAX_VERTICES")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-request-mb", max_request_mb, "Largest upload of one call, MiB")
      ->envname("AMESH_MAX_REQUEST_MB")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|critical|off")
      ->envname("AMESH_LOG_LEVEL")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  app.add_option("--log-format", log_format, "text|json")
      ->envname("AMESH_LOG_FORMAT")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  app.add_option("--metrics-listen", metrics_listen,
                 "Serve Prometheus metrics on host:port at /metrics (off when empty)")
      ->envname("AMESH_METRICS_LISTEN");
  app.add_option("--tls-cert", tls_cert, "Server certificate chain (PEM file); enables TLS")
      ->envname("AMESH_TLS_CERT")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-key", tls_key, "Server private key (PEM file)")
      ->envname("AMESH_TLS_KEY")
      ->check(CLI::ExistingFile);
  app.add_option("--client-ca", client_ca,
                 "CA of accepted client certificates (PEM file); enables mTLS")
      ->envname("AMESH_CLIENT_CA")
      ->check(CLI::ExistingFile);
  app.add_option("--auth-token-file", token_file,
                 "File holding the bearer token every call must present")
      ->envname("AMESH_AUTH_TOKEN_FILE")
      ->check(CLI::ExistingFile);
  app.add_option("--grace-seconds", grace_seconds,
                 "On SIGTERM/SIGINT, how long running calls may take to finish")
      ->envname("AMESH_GRACE_SECONDS")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--upload-idle-timeout", upload_idle_timeout,
                 "Seconds an Adapt upload may go without a message (also before the first) "
                 "before the call ends with DEADLINE_EXCEEDED; 0 = no limit")
      ->envname("AMESH_UPLOAD_IDLE_TIMEOUT")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--download-stall-timeout", download_stall_timeout,
                 "Seconds a sent message may wait for the client to take it before the call "
                 "ends with DEADLINE_EXCEEDED; 0 = no limit")
      ->envname("AMESH_DOWNLOAD_STALL_TIMEOUT")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option(
         "--max-call-duration", max_call_duration,
         "Longest Adapt call in seconds, on top of the client's deadline (DEADLINE_EXCEEDED "
         "past it); 0 = no limit")
      ->envname("AMESH_MAX_CALL_DURATION")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--no-reflection", no_reflection, "Do not serve gRPC server reflection")
      ->envname("AMESH_NO_REFLECTION");
  app.set_version_flag("--version", AMESH_VERSION);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  const LogFormat format = *parse_log_format(log_format);
  auto logger = make_logger(format, spdlog::level::from_str(log_level));
  auto fail = [&](const std::string& what) {
    log_event(*logger, format, spdlog::level::critical, "startup failed", {{"error", what}});
    return 1;
  };

  ServerOptions opt;
  opt.listen = listen;
  opt.metrics_listen = metrics_listen;
  opt.reflection = !no_reflection;
  opt.service.workers = workers;
  opt.service.queue = queue;
  opt.service.limits.max_vertices = max_vertices;
  opt.service.limits.max_request_bytes = static_cast<std::uint64_t>(max_request_mb * 1048576.0);
  opt.service.logger = logger;
  opt.service.log_format = format;
  auto millis = [](double seconds) {
    return std::chrono::milliseconds(static_cast<std::int64_t>(seconds * 1000.0 + 0.5));
  };
  opt.service.upload_idle_timeout = millis(upload_idle_timeout);
  opt.service.download_stall_timeout = millis(download_stall_timeout);
  opt.service.max_call_duration = millis(max_call_duration);
  std::string err;
  for (auto [path, dst] :
       {std::pair{&tls_cert, &opt.tls_cert_pem}, std::pair{&tls_key, &opt.tls_key_pem},
        std::pair{&client_ca, &opt.client_ca_pem}}) {
    if (path->empty()) continue;
    auto text = read_file(*path, &err);
    if (!text) return fail(err);
    *dst = *text;
  }
  if (!token_file.empty()) {
    auto text = read_file(token_file, &err);
    if (!text) return fail(err);
    opt.service.auth_token = trim(*text);
    if (opt.service.auth_token.empty()) return fail("the token file '" + token_file + "' is empty");
  }

  // Signals are taken synchronously by this thread only: block them before gRPC makes threads.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto started = AmeshServer::start(opt);
  if (!started) return fail(started.status().to_string());
  std::unique_ptr<AmeshServer> server = std::move(*started);
  log_event(
      *logger, format, spdlog::level::info, "listening",
      {{"address", listen},
       {"port", server->port()},
       {"tls", !opt.tls_cert_pem.empty()},
       {"mtls", !opt.client_ca_pem.empty()},
       {"auth", !opt.service.auth_token.empty()},
       {"workers", server->service().workers()},
       {"queue", server->service().queue_capacity()},
       {"max_vertices", opt.service.limits.max_vertices},
       {"upload_idle_timeout_ms",
        static_cast<std::int64_t>(opt.service.upload_idle_timeout.count())},
       {"download_stall_timeout_ms",
        static_cast<std::int64_t>(opt.service.download_stall_timeout.count())},
       {"max_call_duration_ms", static_cast<std::int64_t>(opt.service.max_call_duration.count())},
       {"reflection", opt.reflection},
       {"metrics_port", server->metrics_port()},
       {"version", AMESH_VERSION}});

  int sig = 0;
  while (sigwait(&signals, &sig) != 0) {
  }
  log_event(*logger, format, spdlog::level::info, "signal",
            {{"signal", sig == SIGTERM ? "SIGTERM" : "SIGINT"}});
  // Drain on a helper thread; a second signal cuts the grace period short.
  std::atomic<bool> drained{false};
  int left = 0;
  std::thread drainer([&] {
    left = server->drain(std::chrono::milliseconds(static_cast<long>(grace_seconds * 1000)));
    drained.store(true);
  });
  const timespec tick{0, 50'000'000};
  while (!drained.load()) {
    if (sigtimedwait(&signals, nullptr, &tick) > 0) {
      log_event(*logger, format, spdlog::level::warn, "second signal: stopping now", {});
      server->end_grace_now();
      break;
    }
  }
  drainer.join();
  log_event(*logger, format, spdlog::level::info, "stopped", {{"cancelled", left}});
  return 0;
}
