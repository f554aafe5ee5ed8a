# Helpers shared by every amesh target: warnings for the project's own code only.
function(amesh_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                             -Wno-sign-conversion -Wnon-virtual-dtor)
  endif()
endfunction()

# amesh_test(NAME src... [LIBS lib...]) : one GoogleTest binary, registered with CTest.
function(amesh_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    AMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AMESH_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  amesh_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()
