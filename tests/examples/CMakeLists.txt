# Solver-workflow tests: the example adaptation loops (C++ and Python) through a real server.
# loop_test: adapt_loop's schedule, reports, stop rules and errors against a fake server.
amesh_test(loop_test loop_test.cc LIBS amesh_client)
# fem_test: the example's P1 solver (closed-form norms, convergence rates, Dirichlet data).
amesh_test(fem_test fem_test.cc LIBS amesh_example_poisson)
# poisson_loop_test: amesh_poisson_loop end to end through a spawned amesh-server.
amesh_test(poisson_loop_test poisson_loop_test.cc LIBS amesh_service_test_support
           amesh_example_poisson nlohmann_json::nlohmann_json)
target_compile_definitions(poisson_loop_test PRIVATE
  AMESH_SERVER_BIN="$<TARGET_FILE:amesh-server>"
  AMESH_POISSON_LOOP_BIN="$<TARGET_FILE:amesh_poisson_loop>")
add_dependencies(poisson_loop_test amesh-server amesh_poisson_loop)

# The Python loop (client/examples/poisson_loop.py) through a spawned amesh-server, with stubs
# generated from the .proto; skipped (77) without python3-grpcio / python3-protobuf / numpy.
find_program(AMESH_EXAMPLES_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
if(AMESH_EXAMPLES_PYTHON3 AND TARGET gRPC::grpc_python_plugin)
  add_test(NAME python_poisson_loop_test
           COMMAND ${AMESH_EXAMPLES_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python_loop_test.py
                   --server $<TARGET_FILE:amesh-server>
                   --example ${PROJECT_SOURCE_DIR}/client/examples/poisson_loop.py
                   --protoc ${Protobuf_PROTOC_EXECUTABLE}
                   --plugin $<TARGET_FILE:gRPC::grpc_python_plugin> --proto-dir ${AMESH_PROTO_DIR})
  set_tests_properties(python_poisson_loop_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# FreeFEM as a client (client/examples/freefem/lshape_loop.edp: the L-shape loop through the amesh
# CLI beside adaptmesh) with a spawned amesh-server; skipped (77) without FreeFem++ (freefem++).
find_program(AMESH_FREEFEM NAMES FreeFem++-nw FreeFem++)
if(AMESH_EXAMPLES_PYTHON3)
  add_test(NAME freefem_loop_test
           COMMAND ${AMESH_EXAMPLES_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/freefem_loop_test.py
                   --server $<TARGET_FILE:amesh-server> --amesh $<TARGET_FILE:amesh>
                   --script ${PROJECT_SOURCE_DIR}/client/examples/freefem/lshape_loop.edp
                   "--freefem=$<$<BOOL:${AMESH_FREEFEM}>:${AMESH_FREEFEM}>")
  set_tests_properties(freefem_loop_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
