// ReflectionService: grpc.reflection.v1alpha.ServerReflection on gRPC's callback API, answered
// from the generated descriptor pool (private to the server). With a token configured every
// stream needs "authorization: Bearer <token>" (UNAUTHENTICATED at once otherwise); an open
// stream holds no thread, and each stream answers one request at a time (read, answer, write).
//
//   ReflectionService reflection(token, {"amesh.v1.MeshAdapter", "grpc.health.v1.Health"});
//   builder.RegisterService(&reflection);
#pragma once

#include <string>
#include <vector>

#include "grpc/reflection/v1alpha/reflection.grpc.pb.h"

namespace amesh::server {

class ReflectionService final
    : public grpc::reflection::v1alpha::ServerReflection::CallbackService {
 public:
  // `services`: the full names list_services reports (this service is added).
  ReflectionService(std::string auth_token, std::vector<std::string> services);

  grpc::ServerBidiReactor<grpc::reflection::v1alpha::ServerReflectionRequest,
                          grpc::reflection::v1alpha::ServerReflectionResponse>*
  ServerReflectionInfo(grpc::CallbackServerContext* context) override;

  const std::string& auth_token() const { return token_; }
  const std::vector<std::string>& services() const { return services_; }

 private:
  std::string token_;
  std::vector<std::string> services_;
};

}  // namespace amesh::server
