# Sources of core/amesh/metric (owned by that concept).
target_sources(amesh_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/metric2.cc)
target_sources(amesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/metric_field.cc
  ${CMAKE_CURRENT_LIST_DIR}/analytic_field.cc
  ${CMAKE_CURRENT_LIST_DIR}/sampled_background.cc
  ${CMAKE_CURRENT_LIST_DIR}/interpolation.cc
  ${CMAKE_CURRENT_LIST_DIR}/background_field.cc
  ${CMAKE_CURRENT_LIST_DIR}/hessian.cc
  ${CMAKE_CURRENT_LIST_DIR}/gradation.cc
  ${CMAKE_CURRENT_LIST_DIR}/bend_limit.cc)
