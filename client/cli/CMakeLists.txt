# The `amesh` command line (one file per subcommand; see commands.h). Local subcommands need
# only the core; the remote ones (adapt, health, capabilities) are compiled when the gRPC
# client library (amesh_client, client/CMakeLists.txt) exists, else they are placeholders that
# exit 3.
find_package(CLI11 CONFIG REQUIRED)

add_executable(amesh
  main.cc
  cli_util.cc
  stats.cc
  convert.cc)
target_link_libraries(amesh PRIVATE amesh::core CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(amesh PRIVATE AMESH_VERSION="${PROJECT_VERSION}")
if(TARGET amesh_client)
  target_sources(amesh PRIVATE adapt.cc health.cc capabilities.cc)
  target_link_libraries(amesh PRIVATE amesh_client)
  target_compile_definitions(amesh PRIVATE AMESH_CLI_REMOTE=1)
endif()
amesh_warnings(amesh)
install(TARGETS amesh RUNTIME DESTINATION bin)

# End-to-end tests of the binary: files in, files out, JSON, exit codes.
# (tests/client/cli/cli_e2e.py, run with /usr/bin/python3; skipped when it is absent.)
if(AMESH_BUILD_TESTS AND EXISTS /usr/bin/python3)
  # The top level calls enable_testing() only after add_subdirectory(client), so neither client/
  # nor client/cli would get a CTestTestfile: enable testing here, and in client/ (the parent
  # scope) so that ctest descends from the top through client/ to these tests. Not needed once
  # enable_testing() comes before add_subdirectory(client) at the top level.
  enable_testing()
  set(CMAKE_TESTING_ENABLED ON PARENT_SCOPE)
  set(_script ${PROJECT_SOURCE_DIR}/tests/client/cli/cli_e2e.py)
  foreach(_case help usage_errors stats_table stats_json stats_background stats_picture
          convert_roundtrip convert_fields missing_file malformed_file unknown_case bad_metric
          stats_matches_evaluator adapt_geometry)
    add_test(NAME cli.${_case}
      COMMAND /usr/bin/python3 ${_script} --amesh $<TARGET_FILE:amesh>
              --shared ${PROJECT_SOURCE_DIR}/../shared ${_case})
    set_tests_properties(cli.${_case} PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
  endforeach()
endif()
