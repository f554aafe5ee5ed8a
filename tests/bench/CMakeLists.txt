# Benchmarks: programs that print tables (not timed tests). See README "Benchmarks".
find_package(CLI11 REQUIRED)
add_executable(amesh_bench amesh_bench.cc)
target_link_libraries(amesh_bench PRIVATE amesh::core CLI11::CLI11)
amesh_warnings(amesh_bench)
