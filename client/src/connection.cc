// connect(): a Client from file-based connection settings.
#include "amesh/client/connection.h"

namespace amesh::client {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

}  // namespace

Result<Client> connect(const Connection& c) {
  ClientOptions o;
  if (!c.token_file.empty()) {
    auto token = read_text_file(c.token_file);
    if (!token) return token.error();
    o.bearer_token = trim(*token);
    if (o.bearer_token.empty())
      return Error(grpc::StatusCode::INVALID_ARGUMENT,
                   "the token file '" + c.token_file + "' is empty");
  }
  if (c.tls_cert.empty() != c.tls_key.empty())
    return Error(grpc::StatusCode::INVALID_ARGUMENT,
                 "a client certificate needs its key (--tls-cert with --tls-key)");
  if (c.tls || !c.tls_ca.empty() || !c.tls_cert.empty()) {
    std::string ca, cert, key;
    for (auto [path, dst] :
         {std::pair{&c.tls_ca, &ca}, std::pair{&c.tls_cert, &cert}, std::pair{&c.tls_key, &key}}) {
      if (path->empty()) continue;
      auto text = read_text_file(*path);
      if (!text) return text.error();
      *dst = *text;
    }
    o.credentials = tls_credentials(ca, cert, key);
    o.tls_server_name = c.tls_server_name;
  }
  return Client(c.target, o);
}

}  // namespace amesh::client
