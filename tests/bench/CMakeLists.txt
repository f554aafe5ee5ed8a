# Benchmarks: programs that print tables (not timed tests). See docs/benchmarks.md.
find_package(CLI11 REQUIRED)
add_executable(amesh_bench amesh_bench.cc bamg_runner.cc)
target_link_libraries(amesh_bench PRIVATE amesh::core CLI11::CLI11)
amesh_warnings(amesh_bench)
add_executable(amesh_stress amesh_stress.cc)
target_link_libraries(amesh_stress PRIVATE amesh::core CLI11::CLI11)
# The generator suites' helpers (metric fields from a lambda, the nearest wall).
target_include_directories(amesh_stress PRIVATE ${PROJECT_SOURCE_DIR}/tests/core/generate)
amesh_warnings(amesh_stress)

# stress_sweep: 60 random domain/metric cases (docs/benchmarks.md), a few seconds, and
# stress_sweep_shapes: 40 of the other domains (airfoils, wedges, stars, disks, narrow gaps,
# combs); each fails when a run errors, a mesh is invalid or has an edge above 2 in the metric
# (seeds 0-999 of either set: none). stress_thin_shock: seed 749, a circular shock 0.004 wide
# past two holes in a mesh of ~240 vertices, which cheaper samplings jumped (the fill's screen
# at the edge's middle only, 3.62; steps measured at their quarters only, 3.71).
add_test(NAME stress_sweep COMMAND amesh_stress --seeds 60 --strict)
add_test(NAME stress_sweep_shapes COMMAND amesh_stress --shapes more --seeds 40 --strict)
add_test(NAME stress_thin_shock COMMAND amesh_stress --first 749 --seeds 1 --strict)
# stress_rings: 30 curved layers finer than their long size allows (--kind rings); the mean
# share of angles above 160 degrees is 0.31% with AdaptOptions::bend_limit, 12.9% without
# (1.20% and 13.4% before the walls' second pass).
add_test(NAME stress_rings COMMAND amesh_stress --kind rings --seeds 30 --strict
                                   --max-mean-gt160 3)
set_tests_properties(stress_sweep stress_sweep_shapes stress_thin_shock stress_rings
                     PROPERTIES TIMEOUT 300)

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

# geometry_bench: the curved-wall tables of docs/geometry.md (hole loop beside mmg2d, NACA 0012
# layer, cylinder layer against the circle and a 4000-gon).
add_executable(geometry_bench geometry_bench.cc)
target_link_libraries(geometry_bench PRIVATE amesh::core CLI11::CLI11)
amesh_warnings(geometry_bench)
