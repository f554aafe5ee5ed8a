# amesh_service: the gRPC side of amesh — wire checks, proto <-> core conversion, limits, the
# worker pool and cancellation, logging, metrics, health, reflection, TLS — and the
# amesh-server binary.
find_package(gRPC CONFIG REQUIRED)
find_package(prometheus-cpp CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)

add_library(amesh_service
  src/grpc_status.cc
  src/log.cc
  src/metrics.cc
  src/pipeline.cc
  src/server.cc
  src/service.cc
  src/upload.cc)
add_library(amesh::service ALIAS amesh_service)
target_compile_features(amesh_service PUBLIC cxx_std_20)
target_include_directories(amesh_service PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(amesh_service
  PUBLIC amesh_core amesh_proto gRPC::grpc++ spdlog::spdlog
  PRIVATE gRPC::grpc++_reflection prometheus-cpp::core prometheus-cpp::pull fmt::fmt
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
