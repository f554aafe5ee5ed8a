# tests/fuzz: one libFuzzer harness per reader / assembler / generator entry point (AMESH_FUZZ=ON,
# preset `fuzz`; docs/fuzzing.md). Each is also a ctest (label "fuzz") that runs it over its
# committed seeds for AMESH_FUZZ_SECONDS; new inputs go to the build tree, never to the seeds.
set(AMESH_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz ctest runs its harness")

# amesh_fuzzer(NAME [DICT file] LIBS lib...): tests/fuzz/NAME.cc, seeds in corpus/NAME.
function(amesh_fuzzer name)
  cmake_parse_arguments(ARG "" "DICT" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  amesh_warnings(${name})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
  file(MAKE_DIRECTORY ${work}/corpus)
  set(dict "")
  if(ARG_DICT)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${ARG_DICT})
  endif()
  # A fixed seed: the same binary and seeds explore the same inputs, only as far as time allows.
  add_test(NAME ${name}
           COMMAND ${name} -seed=1 -max_total_time=${AMESH_FUZZ_SECONDS} -timeout=5
                   -rss_limit_mb=1024
                   -print_final_stats=1 -artifact_prefix=${work}/ ${dict}
                   ${work}/corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
           WORKING_DIRECTORY ${work})
  math(EXPR timeout "${AMESH_FUZZ_SECONDS} + 120")
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT ${timeout}
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1")
endfunction()

amesh_fuzzer(medit_read_fuzz DICT medit.dict LIBS amesh::core)
amesh_fuzzer(gmsh_read_fuzz DICT gmsh.dict LIBS amesh::core)
amesh_fuzzer(sol_read_fuzz DICT medit.dict LIBS amesh::core)
amesh_fuzzer(adapt_fuzz LIBS amesh::core)
if(AMESH_BUILD_SERVICE)
  # The assembler's own sources, not all of amesh_service: the harness needs no server.
  find_package(fmt REQUIRED)
  amesh_fuzzer(upload_fuzz LIBS amesh_core amesh_proto fmt::fmt)
  target_sources(upload_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/server/src/upload.cc
                                     ${PROJECT_SOURCE_DIR}/server/src/grpc_status.cc)
  target_include_directories(upload_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/server/include)
endif()
