# amesh_service: the gRPC side of amesh — wire checks, proto <-> core conversion, limits, the
# worker pool and cancellation, logging, metrics, health, reflection, TLS — and the
# amesh-server binary.
find_package(gRPC CONFIG REQUIRED)
find_package(prometheus-cpp CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)

# grpc.reflection.v1alpha: generated here from proto/grpc/reflection (Debian's libgrpc++-dev ships
# no generated reflection code); served by amesh's own callback service, so grpc++_reflection
# (a sync service, which would also register the same descriptors again) is not linked.
find_package(Protobuf REQUIRED)
set(_refl_gen "${CMAKE_CURRENT_BINARY_DIR}/gen")
file(MAKE_DIRECTORY "${_refl_gen}")
set(_refl_proto "${PROJECT_SOURCE_DIR}/proto/grpc/reflection/v1alpha/reflection.proto")
# protoc directly: protobuf_generate names outputs relative to this directory, not to proto/.
set(_refl_out "${_refl_gen}/grpc/reflection/v1alpha/reflection")
set(_refl_srcs ${_refl_out}.pb.cc ${_refl_out}.pb.h ${_refl_out}.grpc.pb.cc ${_refl_out}.grpc.pb.h)
add_custom_command(
  OUTPUT ${_refl_srcs}
  COMMAND protobuf::protoc -I "${PROJECT_SOURCE_DIR}/proto" --cpp_out "${_refl_gen}"
          --grpc_out "${_refl_gen}" --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
          "${_refl_proto}"
  DEPENDS "${_refl_proto}" protobuf::protoc gRPC::grpc_cpp_plugin
  COMMENT "Generating the grpc.reflection.v1alpha code"
  VERBATIM)
add_library(amesh_reflection_proto STATIC ${_refl_srcs})
target_compile_features(amesh_reflection_proto PUBLIC cxx_std_20)
target_include_directories(amesh_reflection_proto SYSTEM PUBLIC $<BUILD_INTERFACE:${_refl_gen}>)
target_link_libraries(amesh_reflection_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

add_library(amesh_service
  src/adapt_call.cc
  src/auth.cc
  src/call_timer.cc
  src/grpc_status.cc
  src/log.cc
  src/metrics.cc
  src/pipeline.cc
  src/reflection_service.cc
  src/server.cc
  src/service.cc
  src/upload.cc)
add_library(amesh::service ALIAS amesh_service)
target_compile_features(amesh_service PUBLIC cxx_std_20)
target_include_directories(amesh_service PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(amesh_service
  PUBLIC amesh_core amesh_proto gRPC::grpc++ spdlog::spdlog amesh_reflection_proto
  PRIVATE prometheus-cpp::core prometheus-cpp::pull fmt::fmt
          nlohmann_json::nlohmann_json)
target_compile_definitions(amesh_service PRIVATE AMESH_VERSION="${PROJECT_VERSION}")
amesh_warnings(amesh_service)

add_executable(amesh-server src/main.cc)
target_link_libraries(amesh-server PRIVATE amesh_service CLI11::CLI11 fmt::fmt)
target_compile_definitions(amesh-server PRIVATE AMESH_VERSION="${PROJECT_VERSION}")
amesh_warnings(amesh-server)
install(TARGETS amesh-server RUNTIME DESTINATION bin)

# amesh_local: the same pipeline in process, for the CLI's --local and the tests.
add_library(amesh_local src/local.cc)
add_library(amesh::local ALIAS amesh_local)
target_link_libraries(amesh_local PUBLIC amesh_service amesh_client PRIVATE fmt::fmt)
amesh_warnings(amesh_local)
