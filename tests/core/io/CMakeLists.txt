amesh_test(io_test
  medit_ascii_test.cc
  medit_binary_test.cc
  gmsh_test.cc
  vtu_test.cc
  malformed_test.cc
  perf_test.cc
  mutation_test.cc
  memory_test.cc
  LIBS amesh::core)
