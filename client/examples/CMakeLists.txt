# Example solvers that adapt their meshes through a running amesh-server (docs/solver.md):
# amesh_poisson_loop, a P1 finite-element Poisson solver (Eigen) on adapt_loop; poisson_loop.py,
# the same loop in Python over the .proto-generated stubs; plot_convergence.py, the table and the
# pictures from their CSV output.
find_package(CLI11 CONFIG REQUIRED)

add_library(amesh_example_poisson STATIC poisson/fem.cc)
target_include_directories(amesh_example_poisson PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(amesh_example_poisson PUBLIC amesh_client Eigen3::Eigen)
amesh_warnings(amesh_example_poisson)

add_executable(amesh_poisson_loop poisson_loop.cc)
target_link_libraries(amesh_poisson_loop PRIVATE amesh_example_poisson CLI11::CLI11)
amesh_warnings(amesh_poisson_loop)
