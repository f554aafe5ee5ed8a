amesh_test(status_test status_test.cc LIBS amesh::core)
