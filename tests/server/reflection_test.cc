// Server reflection (grpc.reflection.v1alpha, amesh's own callback service): behind the token
// when one is set, complete file descriptors (a client can rebuild every amesh.v1 type from
// them), errors for unknown names, and UNIMPLEMENTED when reflection is off.
#include <gmock/gmock.h>
#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>
#include <grpcpp/create_channel.h>
#include <gtest/gtest.h>

#include "grpc/reflection/v1alpha/reflection.grpc.pb.h"
#include "support/test_support.h"

namespace amesh::server {
namespace {

using namespace std::chrono_literals;
using ::testing::Contains;
using testing::TestServer;
namespace refl = grpc::reflection::v1alpha;
namespace pb = google::protobuf;

struct Answer {
  grpc::Status status;
  std::vector<refl::ServerReflectionResponse> responses;
};

// Sends `requests` on one stream, reads one answer per request, half-closes.
Answer ask(const TestServer& ts, const std::string& token,
           const std::vector<refl::ServerReflectionRequest>& requests) {
  auto stub = refl::ServerReflection::NewStub(
      grpc::CreateChannel(ts.target(), grpc::InsecureChannelCredentials()));
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + 10s);
  if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
  auto stream = stub->ServerReflectionInfo(&ctx);
  Answer a;
  for (const auto& r : requests) {
    refl::ServerReflectionResponse resp;
    if (!stream->Write(r) || !stream->Read(&resp)) break;
    a.responses.push_back(std::move(resp));
  }
  stream->WritesDone();
  a.status = stream->Finish();
  return a;
}

refl::ServerReflectionRequest list_services() {
  refl::ServerReflectionRequest r;
  r.set_list_services("");
  return r;
}

std::vector<std::string> service_names(const refl::ServerReflectionResponse& r) {
  std::vector<std::string> out;
  for (const auto& s : r.list_services_response().service()) out.push_back(s.name());
  return out;
}

ServiceOptions with_token() {
  auto o = testing::service_options(testing::fake_grid_adapt(2));
  o.auth_token = "reflect-token";
  return o;
}

TEST(Reflection, NeedsTheTokenWhenOneIsSet) {
  TestServer ts(with_token());
  for (const std::string token : {"", "wrong"}) {
    Answer a = ask(ts, token, {list_services()});
    EXPECT_EQ(a.status.error_code(), grpc::StatusCode::UNAUTHENTICATED)
        << "token '" << token << "'";
    EXPECT_TRUE(a.responses.empty());
  }
  Answer ok = ask(ts, "reflect-token", {list_services()});
  ASSERT_TRUE(ok.status.ok()) << ok.status.error_message();
  ASSERT_EQ(ok.responses.size(), 1u);
  EXPECT_THAT(service_names(ok.responses[0]), Contains("amesh.v1.MeshAdapter"));
  EXPECT_THAT(service_names(ok.responses[0]), Contains("grpc.health.v1.Health"));
  // Health stays open for probes.
  EXPECT_EQ(*ts.client().health("", std::chrono::system_clock::now() + 10s),
            client::HealthStatus::kServing);
}

TEST(Reflection, DescriptorsRebuildTheWholeContract) {
  TestServer ts;
  refl::ServerReflectionRequest sym;
  sym.set_file_containing_symbol("amesh.v1.MeshAdapter");
  refl::ServerReflectionRequest by_name;
  by_name.set_file_by_filename("grpc/health/v1/health.proto");
  refl::ServerReflectionRequest unknown;
  unknown.set_file_containing_symbol("no.such.Symbol");
  refl::ServerReflectionRequest exts;
  exts.set_all_extension_numbers_of_type("amesh.v1.AdaptHeader");
  refl::ServerReflectionRequest ext;
  ext.mutable_file_containing_extension()->set_containing_type("amesh.v1.AdaptHeader");
  ext.mutable_file_containing_extension()->set_extension_number(1000);
  Answer a = ask(ts, "", {list_services(), sym, by_name, unknown, exts, ext});
  ASSERT_TRUE(a.status.ok()) << a.status.error_message();
  ASSERT_EQ(a.responses.size(), 6u);
  EXPECT_THAT(service_names(a.responses[0]), Contains("amesh.v1.MeshAdapter"));

  // The file of the service and its dependencies: a fresh pool builds them all.
  const auto& files = a.responses[1].file_descriptor_response().file_descriptor_proto();
  ASSERT_GE(files.size(), 1);
  EXPECT_EQ(a.responses[1].original_request().file_containing_symbol(), "amesh.v1.MeshAdapter");
  pb::SimpleDescriptorDatabase db;
  for (const std::string& bytes : files) {
    pb::FileDescriptorProto f;
    ASSERT_TRUE(f.ParseFromString(bytes));
    db.Add(f);
  }
  pb::DescriptorPool pool(&db);
  const pb::ServiceDescriptor* svc = pool.FindServiceByName("amesh.v1.MeshAdapter");
  ASSERT_NE(svc, nullptr);
  ASSERT_NE(svc->FindMethodByName("Adapt"), nullptr);
  EXPECT_TRUE(svc->FindMethodByName("Adapt")->client_streaming());
  EXPECT_NE(pool.FindMessageTypeByName("amesh.v1.AdaptEvent"), nullptr);

  const auto& health = a.responses[2].file_descriptor_response().file_descriptor_proto();
  ASSERT_EQ(health.size(), 1);
  pb::FileDescriptorProto hf;
  ASSERT_TRUE(hf.ParseFromString(health[0]));
  EXPECT_EQ(hf.package(), "grpc.health.v1");

  EXPECT_EQ(a.responses[3].error_response().error_code(),
            static_cast<int>(grpc::StatusCode::NOT_FOUND));
  EXPECT_EQ(a.responses[4].all_extension_numbers_response().base_type_name(),
            "amesh.v1.AdaptHeader");
  EXPECT_EQ(a.responses[4].all_extension_numbers_response().extension_number_size(), 0);
  EXPECT_EQ(a.responses[5].error_response().error_code(),
            static_cast<int>(grpc::StatusCode::NOT_FOUND));
}

TEST(Reflection, OffIsUnimplemented) {
  ServerOptions base;
  base.reflection = false;
  TestServer ts(testing::service_options(testing::fake_grid_adapt(2)), base);
  Answer a = ask(ts, "", {list_services()});
  EXPECT_EQ(a.status.error_code(), grpc::StatusCode::UNIMPLEMENTED);
  EXPECT_EQ(*ts.client().health("", std::chrono::system_clock::now() + 10s),
            client::HealthStatus::kServing);
  EXPECT_TRUE(ts.client().adapt(testing::square_job(), {}, std::chrono::system_clock::now() + 10s));
}

}  // namespace
}  // namespace amesh::server
