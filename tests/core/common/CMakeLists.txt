amesh_test(status_test status_test.cc LIBS amesh::core)
amesh_test(huge_pages_test huge_pages_test.cc LIBS amesh::core)
