# Sources of core/amesh/generate (owned by that concept).
target_sources(amesh_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/domain.cc ${CMAKE_CURRENT_LIST_DIR}/adapt.cc)
