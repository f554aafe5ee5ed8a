# Benchmarks: programs that print tables (not timed tests). See README "Benchmarks".
find_package(CLI11 REQUIRED)
add_executable(amesh_bench amesh_bench.cc bamg_runner.cc)
target_link_libraries(amesh_bench PRIVATE amesh::core CLI11::CLI11)
amesh_warnings(amesh_bench)
add_executable(amesh_stress amesh_stress.cc)
target_link_libraries(amesh_stress PRIVATE amesh::core CLI11::CLI11)
amesh_warnings(amesh_stress)

# stress_sweep: 60 random domain/metric cases (README "Benchmarks"), a few seconds; fails when a
# run errors or a mesh is invalid (long edges a metric forces are flagged, not failed).
add_test(NAME stress_sweep COMMAND amesh_stress --seeds 60)
set_tests_properties(stress_sweep PROPERTIES TIMEOUT 300)

# bench_smoke (label "bench", opt-in: runs with AMESH_BENCH_TESTS=1, else skipped) keeps the
# bench from rotting: one small case table (diag from the background, AP aligned, triangles and
# quads, BAMG when ffbamg is installed, files written) and a two-level diag growth table (BAMG
# from amesh's mesh): a few seconds (~6 s with BAMG on a busy 2-core machine). The bench
# exits 1 when a run fails or gives an invalid mesh.
#   AMESH_BENCH_TESTS=1 ctest --test-dir build/dev -L bench
add_test(NAME bench_smoke
         COMMAND sh -c "test \"$AMESH_BENCH_TESTS\" = 1 || { echo 'bench_smoke: set AMESH_BENCH_TESTS=1 to run'; exit 77; }; \"$0\" --case diag --source bg --placement ap --aligned 1 --bamg-ratio 0 --out \"$1\" && \"$0\" --growth --growth-case diag --growth-divs 2 --growth-source exact --growth-bamg amesh"
                 $<TARGET_FILE:amesh_bench> ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke_out)
set_tests_properties(bench_smoke PROPERTIES LABELS bench SKIP_RETURN_CODE 77 TIMEOUT 120)
