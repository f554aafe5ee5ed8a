# tests/server: wire checks, the pipeline and the gRPC service in process, TLS/auth, a spawned
# amesh-server process, and a Python client generated from the .proto.
add_library(amesh_service_test_support STATIC support/test_support.cc support/process.cc)
target_include_directories(amesh_service_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(amesh_service_test_support PUBLIC amesh_service amesh_client)

amesh_test(upload_test upload_test.cc LIBS amesh_service_test_support)
amesh_test(service_test service_test.cc LIBS amesh_service_test_support amesh_local
           nlohmann_json::nlohmann_json)
amesh_test(tls_auth_test tls_auth_test.cc LIBS amesh_service_test_support)
amesh_test(hostile_clients_test hostile_clients_test.cc LIBS amesh_service_test_support)
amesh_test(reflection_test reflection_test.cc LIBS amesh_service_test_support)
amesh_test(transfer_service_test transfer_service_test.cc LIBS amesh_service_test_support)
amesh_test(server_process_test server_process_test.cc LIBS amesh_service_test_support
           nlohmann_json::nlohmann_json)
target_compile_definitions(server_process_test PRIVATE AMESH_SERVER_BIN="$<TARGET_FILE:amesh-server>")
add_dependencies(server_process_test amesh-server)

# A Python client generated from the .proto at test time (Debian's protoc, grpc_python_plugin,
# python3-grpcio and python3-protobuf); skipped (77) when the Python packages are missing.
find_program(AMESH_SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
if(AMESH_SYSTEM_PYTHON3 AND TARGET gRPC::grpc_python_plugin)
  add_test(NAME python_client_test
           COMMAND ${AMESH_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python_client_test.py
                   --server $<TARGET_FILE:amesh-server> --protoc ${Protobuf_PROTOC_EXECUTABLE}
                   --plugin $<TARGET_FILE:gRPC::grpc_python_plugin> --proto-dir ${AMESH_PROTO_DIR})
  set_tests_properties(python_client_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()

# Benchmark (not a test): remote vs in-process on chi and chi eps/64, streaming MB/s, server
# memory per request. Built on demand: --target amesh_remote_bench.
add_executable(amesh_remote_bench EXCLUDE_FROM_ALL bench/remote_bench.cc)
target_link_libraries(amesh_remote_bench PRIVATE amesh_service_test_support amesh_local
                      nlohmann_json::nlohmann_json)
target_compile_definitions(amesh_remote_bench PRIVATE AMESH_SERVER_BIN="$<TARGET_FILE:amesh-server>")
add_dependencies(amesh_remote_bench amesh-server)

# A real ~1M-vertex result (about a minute): label "slow", runs only with AMESH_SLOW_TESTS=1.
add_executable(service_slow_test service_slow_test.cc)
target_link_libraries(service_slow_test PRIVATE amesh_service_test_support amesh_local
                      GTest::gtest GTest::gtest_main)
amesh_warnings(service_slow_test)
gtest_discover_tests(service_slow_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow TIMEOUT 1200)

# The core transfer suite (tests/core/transfer) is added from here until tests/core/CMakeLists.txt
# lists the concept `transfer` (then this is a no-op).
if(NOT TARGET transfer_test)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/core/transfer ${CMAKE_CURRENT_BINARY_DIR}/core_transfer)
endif()
