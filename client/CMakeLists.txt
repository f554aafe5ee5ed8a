# amesh_client: a thin C++ client over the amesh.v1 stub (chunked upload, reassembly, errors with
# the server's details, round-robin over several addresses). Depends on the proto and gRPC only,
# never on the mesher. Then the `amesh` CLI (client/cli), which links the core as well.
find_package(gRPC CONFIG REQUIRED)

add_library(amesh_client
  src/client.cc
  src/connection.cc
  src/error.cc
  src/geometry_text.cc
  src/loop.cc
  src/stream.cc)
add_library(amesh::client ALIAS amesh_client)
target_compile_features(amesh_client PUBLIC cxx_std_20)
target_include_directories(amesh_client PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(amesh_client PUBLIC amesh_proto gRPC::grpc++)
amesh_warnings(amesh_client)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()

# Example solvers driving adapt_loop through a server (client/examples/README in docs/solver.md).
add_subdirectory(examples)

# The CLI's adapt --local and capabilities --local run the server's pipeline in process.
if(TARGET amesh)
  target_link_libraries(amesh PRIVATE amesh_local)
endif()
