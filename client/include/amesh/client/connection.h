// File: amesh/client/connection.h
//
// Connection settings as a command line or a config file gives them (paths, not PEM text), and
// a Client built from them: reads the token and certificate files, picks TLS when a CA or a
// client certificate is given.
//
//   amesh::client::Connection c;
//   c.target = "dns:///amesh.internal:50051";
//   c.token_file = "/run/secrets/amesh-token";
//   c.tls_ca = "ca.pem";
//   auto client = amesh::client::connect(c);    // Result<Client>
//   if (!client) { std::cerr << client.error().to_string(); return 3; }
#pragma once

#include <string>

#include "amesh/client/client.h"

namespace amesh::client {

struct Connection {
  std::string target = "localhost:50051";
  std::string token_file;         // bearer token (whitespace around it is ignored)
  std::string tls_ca;             // CA of the server certificate (PEM); enables TLS
  std::string tls_cert, tls_key;  // client certificate and key for mTLS (PEM)
  std::string tls_server_name;    // name to verify instead of the target's host
  bool tls = false;               // TLS with the system roots when no tls_ca is given
};

// NOT_FOUND naming a file that cannot be read, INVALID_ARGUMENT for a cert without a key or an
// empty token.
Result<Client> connect(const Connection& connection);

}  // namespace amesh::client
