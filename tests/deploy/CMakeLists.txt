# Deployment tests: replicas behind one round-robin client, container and manifest checks.

# Three amesh-server processes on loopback behind one round-robin client (a few seconds).
amesh_test(replicas_test replicas_test.cc LIBS amesh_service_test_support
           nlohmann_json::nlohmann_json)
target_compile_definitions(replicas_test PRIVATE AMESH_SERVER_BIN="$<TARGET_FILE:amesh-server>")
add_dependencies(replicas_test amesh-server)

# Offline checks of deploy/: yamllint, kubectl kustomize + local parse (+ client dry-run when an
# API server answers), cross-checks of the manifests, compose file and Dockerfile against each
# other and against amesh-server --help. Skipped (77) without yamllint or kubectl.
find_program(AMESH_DEPLOY_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(AMESH_DEPLOY_PYTHON3)
  add_test(NAME deploy_manifests_test
           COMMAND ${AMESH_DEPLOY_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/manifests_test.py
                   --repo ${PROJECT_SOURCE_DIR} --server $<TARGET_FILE:amesh-server>)
  set_tests_properties(deploy_manifests_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120
                       LABELS deploy)
endif()

# The container image for real (deploy/test-container.sh: 15-30 min, needs root or a Docker
# engine). Opt-in: runs only with AMESH_CONTAINER_TESTS=1 in the environment, else skipped:
#   AMESH_CONTAINER_TESTS=1 ctest --test-dir build/dev -L container --output-on-failure
add_test(NAME deploy_container_test
         COMMAND bash ${PROJECT_SOURCE_DIR}/deploy/test-container.sh --if-enabled)
set_tests_properties(deploy_container_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 3600
                     LABELS container)
