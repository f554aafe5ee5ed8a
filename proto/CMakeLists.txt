# amesh_proto: the generated C++ code of the wire contract (amesh.v1), of the google.rpc error
# details it uses and of the grpc.health.v1 client stub. The one proto library linked by the
# server, the client library and the tests.
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

set(AMESH_PROTO_DIR "${CMAKE_CURRENT_SOURCE_DIR}" CACHE INTERNAL "Root of the amesh .proto files")
set(AMESH_PROTO_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/amesh/v1/mesh_adapter.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/google/rpc/status.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/google/rpc/error_details.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/grpc/health/v1/health.proto
  CACHE INTERNAL "The amesh .proto files")
set(_gen "${CMAKE_CURRENT_BINARY_DIR}/gen")
file(MAKE_DIRECTORY "${_gen}")

add_library(amesh_proto)
add_library(amesh::proto ALIAS amesh_proto)
target_sources(amesh_proto PRIVATE ${AMESH_PROTO_FILES})
target_compile_features(amesh_proto PUBLIC cxx_std_20)
protobuf_generate(TARGET amesh_proto LANGUAGE cpp
  IMPORT_DIRS "${CMAKE_CURRENT_SOURCE_DIR}" PROTOC_OUT_DIR "${_gen}")
protobuf_generate(OUT_VAR _grpc_srcs LANGUAGE grpc
  PROTOS ${CMAKE_CURRENT_SOURCE_DIR}/amesh/v1/mesh_adapter.proto
         ${CMAKE_CURRENT_SOURCE_DIR}/grpc/health/v1/health.proto
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
  IMPORT_DIRS "${CMAKE_CURRENT_SOURCE_DIR}" PROTOC_OUT_DIR "${_gen}")
target_sources(amesh_proto PRIVATE ${_grpc_srcs})
# Generated headers are not ours to warn about.
target_include_directories(amesh_proto SYSTEM PUBLIC $<BUILD_INTERFACE:${_gen}>)
target_link_libraries(amesh_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
