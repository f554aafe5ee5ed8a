# The generator's suites (core/amesh/generate): one binary, one source per stage.
amesh_test(generate_test boundary_test.cc initial_test.cc reconnect_test.cc placement_test.cc smooth_test.cc
           keyset_test.cc complexity_test.cc scaffold_test.cc tri_test.cc inserter_test.cc flips_test.cc
           edge_measure_test.cc
           adapt_test.cc curved_boundary_test.cc kept_entities_test.cc
           LIBS amesh::core amesh_test_fixtures)
