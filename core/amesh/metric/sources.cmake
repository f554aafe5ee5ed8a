# Sources of core/amesh/metric (owned by that concept).
target_sources(amesh_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/metric2.cc)
