// TLS, mTLS and bearer-token authentication: the right credentials are accepted, wrong ones
// refused. Certificates are made at test time with openssl (skipped when it is missing); no key
// is ever committed.
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"

namespace amesh::server {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;
using testing::TestServer;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct Pki {
  bool ok = false;
  std::string why;
  std::string ca, server_cert, server_key, client_cert, client_key;
  std::string other_ca, rogue_cert, rogue_key;  // a client certificate from another CA
};

// A CA, a server certificate for localhost / 127.0.0.1, a client certificate, and a second CA
// with its own client certificate; EC P-256 keys (fast), valid for one day.
Pki make_pki() {
  Pki p;
  if (testing::run_shell("command -v openssl >/dev/null 2>&1") != 0) {
    p.why = "openssl not found";
    return p;
  }
  const std::string d = testing::make_temp_dir("amesh-pki-");
  const std::string key = "-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes";
  std::ofstream(d + "/server.ext") << "subjectAltName=DNS:localhost,IP:127.0.0.1\n"
                                   << "extendedKeyUsage=serverAuth\n";
  std::ofstream(d + "/client.ext") << "extendedKeyUsage=clientAuth\n";
  const std::string script =
      "set -e; cd '" + d + "'; " + "openssl req -x509 " + key +
      " -days 1 -subj /CN=amesh-test-ca -keyout ca.key -out ca.pem; " + "openssl req -x509 " + key +
      " -days 1 -subj /CN=other-ca -keyout other.key -out other.pem; " + "openssl req " + key +
      " -subj /CN=localhost -keyout server.key -out server.csr; " +
      "openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial -days 1 " +
      "-extfile server.ext -out server.pem; " + "openssl req " + key +
      " -subj /CN=amesh-client -keyout client.key -out client.csr; " +
      "openssl x509 -req -in client.csr -CA ca.pem -CAkey ca.key -CAcreateserial -days 1 " +
      "-extfile client.ext -out client.pem; " + "openssl req " + key +
      " -subj /CN=rogue -keyout rogue.key -out rogue.csr; " +
      "openssl x509 -req -in rogue.csr -CA other.pem -CAkey other.key -CAcreateserial -days 1 " +
      "-extfile client.ext -out rogue.pem";
  if (testing::run_shell("(" + script + ") >/dev/null 2>&1") != 0) {
    p.why = "openssl could not make the test certificates";
    return p;
  }
  p.ca = slurp(d + "/ca.pem");
  p.server_cert = slurp(d + "/server.pem");
  p.server_key = slurp(d + "/server.key");
  p.client_cert = slurp(d + "/client.pem");
  p.client_key = slurp(d + "/client.key");
  p.other_ca = slurp(d + "/other.pem");
  p.rogue_cert = slurp(d + "/rogue.pem");
  p.rogue_key = slurp(d + "/rogue.key");
  std::filesystem::remove_all(d);  // the private keys live in memory only from here on
  p.ok = !p.ca.empty() && !p.server_key.empty() && !p.client_key.empty();
  if (!p.ok) p.why = "empty certificate files";
  return p;
}

const Pki& pki() {
  static const Pki p = make_pki();
  return p;
}

#define REQUIRE_PKI()                                            \
  do {                                                           \
    if (!pki().ok) GTEST_SKIP() << "no TLS test: " << pki().why; \
  } while (0)

std::chrono::system_clock::time_point in5s() { return std::chrono::system_clock::now() + 5s; }

client::Client tls_client(const TestServer& ts, const std::string& ca, const std::string& cert = {},
                          const std::string& key = {}, const std::string& token = {}) {
  client::ClientOptions o;
  o.credentials = client::tls_credentials(ca, cert, key);
  o.bearer_token = token;
  return client::Client(ts.target(), o);
}

ServerOptions tls_server(bool mtls) {
  ServerOptions o;
  o.tls_cert_pem = pki().server_cert;
  o.tls_key_pem = pki().server_key;
  if (mtls) o.client_ca_pem = pki().ca;
  return o;
}

TEST(Tls, AcceptsAClientThatTrustsTheServer) {
  REQUIRE_PKI();
  TestServer ts(testing::service_options(testing::fake_grid_adapt(3)), tls_server(false));
  auto r = tls_client(ts, pki().ca).adapt(testing::square_job(), {}, in5s());
  ASSERT_TRUE(r) << r.error().to_string();
  EXPECT_EQ(r->mesh.num_vertices(), 16u);
}

TEST(Tls, ClientRefusesAServerFromAnotherCa) {
  REQUIRE_PKI();
  TestServer ts(testing::service_options(testing::fake_grid_adapt(3)), tls_server(false));
  auto r = tls_client(ts, pki().other_ca).adapt(testing::square_job(), {}, in5s());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::UNAVAILABLE) << r.error().to_string();
}

TEST(Tls, PlaintextClientIsRefused) {
  REQUIRE_PKI();
  TestServer ts(testing::service_options(testing::fake_grid_adapt(3)), tls_server(false));
  auto r = ts.client().adapt(testing::square_job(), {}, in5s());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::UNAVAILABLE) << r.error().to_string();
}

TEST(Tls, MutualTlsNeedsAClientCertificateFromTheCa) {
  REQUIRE_PKI();
  TestServer ts(testing::service_options(testing::fake_grid_adapt(3)), tls_server(true));
  auto good = tls_client(ts, pki().ca, pki().client_cert, pki().client_key)
                  .adapt(testing::square_job(), {}, in5s());
  ASSERT_TRUE(good) << good.error().to_string();
  auto none = tls_client(ts, pki().ca).adapt(testing::square_job(), {}, in5s());
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().code, grpc::StatusCode::UNAVAILABLE) << none.error().to_string();
  auto rogue = tls_client(ts, pki().ca, pki().rogue_cert, pki().rogue_key)
                   .adapt(testing::square_job(), {}, in5s());
  ASSERT_FALSE(rogue);
  EXPECT_EQ(rogue.error().code, grpc::StatusCode::UNAVAILABLE) << rogue.error().to_string();
}

TEST(Tls, InconsistentOptionsAreRejectedAtStart) {
  ServerOptions o;
  o.listen = "127.0.0.1:0";
  o.tls_cert_pem = "x";
  auto s = AmeshServer::start(o);
  ASSERT_FALSE(s);
  EXPECT_THAT(s.status().message(), HasSubstr("--tls-key"));
  ServerOptions o2;
  o2.listen = "127.0.0.1:0";
  o2.client_ca_pem = "x";
  EXPECT_FALSE(AmeshServer::start(o2));
}

TEST(Tls, AKeyThatIsNotTheCertificatesIsNamedAsSuch) {
  // The rogue key with the server's certificate: gRPC cannot add the port, which was reported
  // as "address in use".
  REQUIRE_PKI();
  ServerOptions o = tls_server(false);
  o.listen = "127.0.0.1:0";
  o.tls_key_pem = pki().rogue_key;
  auto s = AmeshServer::start(o);
  ASSERT_FALSE(s);
  EXPECT_THAT(s.status().message(), HasSubstr("certificate and key"));
}

ServiceOptions with_token(const std::string& token) {
  auto o = testing::service_options(testing::fake_grid_adapt(3));
  o.auth_token = token;
  return o;
}

TEST(Auth, RightTokenIsAccepted) {
  TestServer ts(with_token("s3cret-token"));
  auto r = ts.client("s3cret-token").adapt(testing::square_job(), {}, in5s());
  ASSERT_TRUE(r) << r.error().to_string();
  auto caps = ts.client("s3cret-token").capabilities(in5s());
  ASSERT_TRUE(caps) << caps.error().to_string();
  EXPECT_TRUE(caps->auth_required());
}

TEST(Auth, MissingOrWrongTokenIsUnauthenticated) {
  TestServer ts(with_token("s3cret-token"));
  for (const std::string token : {"", "s3cret", "s3cret-token2", "S3CRET-TOKEN"}) {
    auto r = ts.client(token).adapt(testing::square_job(), {}, in5s());
    ASSERT_FALSE(r) << "token '" << token << "'";
    EXPECT_EQ(r.error().code, grpc::StatusCode::UNAUTHENTICATED) << r.error().to_string();
    auto caps = ts.client(token).capabilities(in5s());
    ASSERT_FALSE(caps);
    EXPECT_EQ(caps.error().code, grpc::StatusCode::UNAUTHENTICATED);
  }
}

TEST(Auth, HealthNeedsNoToken) {
  TestServer ts(with_token("s3cret-token"));
  auto h = ts.client().health("", in5s());
  ASSERT_TRUE(h) << h.error().to_string();
  EXPECT_EQ(*h, client::HealthStatus::kServing);
}

TEST(Auth, TokenOverTls) {
  REQUIRE_PKI();
  TestServer ts(with_token("tok"), tls_server(false));
  EXPECT_TRUE(tls_client(ts, pki().ca, {}, {}, "tok").adapt(testing::square_job(), {}, in5s()));
  auto r = tls_client(ts, pki().ca, {}, {}, "bad").adapt(testing::square_job(), {}, in5s());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::UNAUTHENTICATED);
}

}  // namespace
}  // namespace amesh::server
