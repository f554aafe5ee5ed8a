amesh_test(mesh_test adjacency_test.cc validate_test.cc locate_test.cc locator_test.cc domain_test.cc
           fixtures_test.cc LIBS amesh::core amesh_test_fixtures)
