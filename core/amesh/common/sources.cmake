target_sources(amesh_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/status.cc
                                  ${CMAKE_CURRENT_LIST_DIR}/huge_pages.cc)
