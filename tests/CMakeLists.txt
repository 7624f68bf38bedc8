include(GoogleTest)
add_subdirectory(support)
# One folder per module, mirroring the sources; each folder owns its CMakeLists.txt.
foreach(dir core gmsh cases background smt adapt io fe_bridge adaptive architecture)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
