// File: remote_options.h
//
// The connection options every remote subcommand (adapt, health, capabilities) takes, in one
// place so that they read the same everywhere:
//
//   add_connection_options(sub, o->conn);   // --token-file (AMESH_TOKEN_FILE), --tls-*
#pragma once

#include <CLI/CLI.hpp>

#include "amesh/client/connection.h"

namespace amesh::cli {

inline void add_connection_options(CLI::App* sub, client::Connection& conn) {
  sub->add_option("--token-file", conn.token_file, "file with the server's bearer token")
      ->envname("AMESH_TOKEN_FILE");
  sub->add_option("--tls-ca", conn.tls_ca, "CA certificate of the server (PEM); enables TLS");
  sub->add_option("--tls-cert", conn.tls_cert, "client certificate (PEM) for mTLS");
  sub->add_option("--tls-key", conn.tls_key, "client key (PEM) for mTLS");
  sub->add_option("--tls-server-name", conn.tls_server_name,
                  "name to verify in the server certificate");
}

}  // namespace amesh::cli
