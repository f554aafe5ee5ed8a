amesh_test(quality_report_test quality_report_test.cc evaluate_crosscheck_test.cc picture_test.cc
  LIBS amesh::core nlohmann_json::nlohmann_json)
target_compile_definitions(quality_report_test PRIVATE
  AMESH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
