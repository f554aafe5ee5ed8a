# amesh_core: the mesher library. Depends on Eigen (public headers), spdlog, nlohmann-json and
# CGAL (private). No gRPC, protobuf or networking here.
add_library(amesh_core)
add_library(amesh::core ALIAS amesh_core)
target_compile_features(amesh_core PUBLIC cxx_std_20)
target_include_directories(amesh_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(amesh_core PUBLIC Eigen3::Eigen PRIVATE spdlog::spdlog nlohmann_json::nlohmann_json)
amesh_warnings(amesh_core)
# The core never reads errno after a math call: without this, every sqrt is followed by a test
# and a call into libm for a negative argument (3% of adapt()'s instructions on chi). Results
# are bit-identical.
target_compile_options(amesh_core PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>)

# Each concept lists its own sources.
include(amesh/common/sources.cmake)
include(amesh/geometry/sources.cmake)
include(amesh/metric/sources.cmake)
include(amesh/mesh/sources.cmake)
include(amesh/io/sources.cmake)
include(amesh/quality/sources.cmake)
include(amesh/generate/sources.cmake)
include(amesh/transfer/sources.cmake)
