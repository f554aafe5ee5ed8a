# tests/server: wire checks, the pipeline and the gRPC service in process, TLS/auth, a spawned
# amesh-server process, and a Python client generated from the .proto.
add_library(amesh_service_test_support STATIC support/test_support.cc support/process.cc)
target_include_directories(amesh_service_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(amesh_service_test_support PUBLIC amesh_service amesh_client)

amesh_test(upload_test upload_test.cc LIBS amesh_service_test_support)
amesh_test(service_test service_test.cc LIBS amesh_service_test_support amesh_local
           nlohmann_json::nlohmann_json)
amesh_test(tls_auth_test tls_auth_test.cc LIBS amesh_service_test_support)
amesh_test(server_process_test server_process_test.cc LIBS amesh_service_test_support
           nlohmann_json::nlohmann_json)
target_compile_definitions(server_process_test PRIVATE AMESH_SERVER_BIN="$<TARGET_FILE:amesh-server>")
add_dependencies(server_process_test amesh-server)
