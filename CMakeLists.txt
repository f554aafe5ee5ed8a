cmake_minimum_required(VERSION 3.25)
project(amesh VERSION 0.1.0 DESCRIPTION "Metric-aligned anisotropic mesh adaptation service" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" AMESH_TOP_LEVEL)
option(AMESH_BUILD_TESTS "Build the test suites" ${AMESH_TOP_LEVEL})
option(AMESH_BUILD_SERVICE "Build the gRPC service, client library and CLI" ON)
option(AMESH_BUILD_BENCH "Build the benchmarks" ${AMESH_TOP_LEVEL})
option(AMESH_FUZZ "Build the libFuzzer harnesses (tests/fuzz; clang only, docs/fuzzing.md)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(AmeshTargets)
if(AMESH_FUZZ)
  # Before any target, so that the libraries the harnesses link are instrumented too.
  include(AmeshFuzz)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

if(AMESH_BUILD_TESTS OR AMESH_FUZZ)
  # Before any subdirectory, so that add_test() anywhere (e.g. the CLI's end-to-end tests) counts.
  enable_testing()
endif()

add_subdirectory(core)
if(AMESH_BUILD_SERVICE)
  add_subdirectory(proto)
  add_subdirectory(server)
  add_subdirectory(client)
endif()

if(AMESH_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(AMESH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
