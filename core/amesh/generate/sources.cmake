# Sources of core/amesh/generate.
target_sources(amesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/domain.cc
  ${CMAKE_CURRENT_LIST_DIR}/adapt.cc
  ${CMAKE_CURRENT_LIST_DIR}/triangulation.cc
  ${CMAKE_CURRENT_LIST_DIR}/boundary.cc
  ${CMAKE_CURRENT_LIST_DIR}/reconstruct.cc
  ${CMAKE_CURRENT_LIST_DIR}/initial.cc
  ${CMAKE_CURRENT_LIST_DIR}/complexity.cc
  ${CMAKE_CURRENT_LIST_DIR}/reconnect.cc
  ${CMAKE_CURRENT_LIST_DIR}/keyset.cc
  ${CMAKE_CURRENT_LIST_DIR}/edge_measure.cc
  ${CMAKE_CURRENT_LIST_DIR}/placement.cc
  ${CMAKE_CURRENT_LIST_DIR}/inserter.cc
  ${CMAKE_CURRENT_LIST_DIR}/front.cc
  ${CMAKE_CURRENT_LIST_DIR}/scaffold.cc
  ${CMAKE_CURRENT_LIST_DIR}/fill.cc
  ${CMAKE_CURRENT_LIST_DIR}/repair.cc
  ${CMAKE_CURRENT_LIST_DIR}/flips.cc
  ${CMAKE_CURRENT_LIST_DIR}/smooth.cc
  ${CMAKE_CURRENT_LIST_DIR}/quads.cc)
