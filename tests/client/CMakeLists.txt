# tests/client: the client library alone (no mesher linked: proves the dependency boundary) and
# the CLI's remote subcommands end to end against a spawned amesh-server.
amesh_test(client_test client_test.cc LIBS amesh_client)

find_program(AMESH_SYSTEM_PYTHON3_CLI NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(AMESH_SYSTEM_PYTHON3_CLI AND TARGET amesh)
  foreach(_case adapt_files local_matches_remote background_metric field_transfer
          errors_and_exit_codes token health_and_capabilities)
    add_test(NAME cli_remote.${_case}
             COMMAND ${AMESH_SYSTEM_PYTHON3_CLI} ${CMAKE_CURRENT_SOURCE_DIR}/cli_remote_e2e.py
                     --amesh $<TARGET_FILE:amesh> --server-bin $<TARGET_FILE:amesh-server> ${_case})
    set_tests_properties(cli_remote.${_case} PROPERTIES TIMEOUT 180)
  endforeach()
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
