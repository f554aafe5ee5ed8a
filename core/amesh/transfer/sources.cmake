# Sources of core/amesh/transfer (owned by that concept).
target_sources(amesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/supermesh.cc
  ${CMAKE_CURRENT_LIST_DIR}/transfer.cc)
