amesh_test(transfer_test transfer_test.cc LIBS amesh::core amesh_test_fixtures)
