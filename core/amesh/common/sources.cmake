target_sources(amesh_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/status.cc)
