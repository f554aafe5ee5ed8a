amesh_test(geometry_test predicates_test.cc crossings_test.cc curve_test.cc LIBS amesh::core)
