# Sources of core/amesh/mesh (owned by that concept).
target_sources(amesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/adjacency.cc
  ${CMAKE_CURRENT_LIST_DIR}/locate.cc
  ${CMAKE_CURRENT_LIST_DIR}/validate.cc)
