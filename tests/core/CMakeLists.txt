# One GoogleTest binary per concept, mirroring core/amesh/<concept>.
foreach(concept common geometry metric mesh io quality generate transfer)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${concept}/CMakeLists.txt)
    add_subdirectory(${concept})
  endif()
endforeach()
