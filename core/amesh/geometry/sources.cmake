# Sources of core/amesh/geometry (owned by that concept).
#
# CGAL (header-only in Debian's libcgal-dev 5.5, GMP/MPFR for its exact fallback) is used by
# predicates.cc only: no CGAL type appears in an amesh header. predicates.cc is compiled in its
# own object library so that CGAL's compile requirements (-frounding-math, its definitions)
# stay on that one file; amesh_core takes the objects and only CGAL's link requirements.
find_package(CGAL REQUIRED)
add_library(amesh_predicates_obj OBJECT ${CMAKE_CURRENT_LIST_DIR}/predicates.cc)
target_compile_features(amesh_predicates_obj PRIVATE cxx_std_20)
target_include_directories(amesh_predicates_obj PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(amesh_predicates_obj PRIVATE Eigen3::Eigen CGAL::CGAL)
set_target_properties(amesh_predicates_obj PROPERTIES POSITION_INDEPENDENT_CODE ON)
amesh_warnings(amesh_predicates_obj)
target_sources(amesh_core PRIVATE $<TARGET_OBJECTS:amesh_predicates_obj>)
target_link_libraries(amesh_core PRIVATE $<LINK_ONLY:CGAL::CGAL>)
target_sources(amesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/crossings.cc
  ${CMAKE_CURRENT_LIST_DIR}/cubic_spline.cc
  ${CMAKE_CURRENT_LIST_DIR}/curve.cc)
