# Sources of core/amesh/io (owned by that concept).
target_sources(amesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/io.cc
  ${CMAKE_CURRENT_LIST_DIR}/io_common.cc
  ${CMAKE_CURRENT_LIST_DIR}/medit_common.cc
  ${CMAKE_CURRENT_LIST_DIR}/medit_ascii.cc
  ${CMAKE_CURRENT_LIST_DIR}/medit_binary.cc
  ${CMAKE_CURRENT_LIST_DIR}/gmsh_read.cc
  ${CMAKE_CURRENT_LIST_DIR}/gmsh_write.cc
  ${CMAKE_CURRENT_LIST_DIR}/vtu.cc)
