# Sources of core/amesh/generate.
target_sources(amesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/domain.cc
  ${CMAKE_CURRENT_LIST_DIR}/adapt.cc
  ${CMAKE_CURRENT_LIST_DIR}/triangulation.cc
  ${CMAKE_CURRENT_LIST_DIR}/boundary.cc
  ${CMAKE_CURRENT_LIST_DIR}/initial.cc
  ${CMAKE_CURRENT_LIST_DIR}/complexity.cc
  ${CMAKE_CURRENT_LIST_DIR}/reconnect.cc
  ${CMAKE_CURRENT_LIST_DIR}/advance.cc
  ${CMAKE_CURRENT_LIST_DIR}/smooth.cc
  ${CMAKE_CURRENT_LIST_DIR}/quads.cc)
