// Bearer-token check shared by the amesh services (MeshAdapter, reflection).
#pragma once

#include <map>
#include <string>

#include <grpcpp/support/status.h>
#include <grpcpp/support/string_ref.h>

namespace amesh::server {

// OK when `token` is empty or the metadata carries "authorization: Bearer <token>" (compared in
// constant time); UNAUTHENTICATED saying what is missing or wrong otherwise.
grpc::Status check_bearer(const std::multimap<grpc::string_ref, grpc::string_ref>& metadata,
                          const std::string& token);

}  // namespace amesh::server
