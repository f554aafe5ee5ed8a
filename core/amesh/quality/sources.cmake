# Sources of core/amesh/quality (owned by that concept).
target_sources(amesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/quality_report.cc
  ${CMAKE_CURRENT_LIST_DIR}/quality_report_json.cc
  ${CMAKE_CURRENT_LIST_DIR}/picture.cc)
