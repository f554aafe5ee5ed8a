amesh_test(metric2_test metric2_test.cc LIBS amesh::core)
