amesh_test(metric2_test metric2_test.cc LIBS amesh::core)
amesh_test(metric_field_test metric_field_test.cc LIBS amesh::core)
amesh_test(analytic_field_test analytic_field_test.cc LIBS amesh::core)
