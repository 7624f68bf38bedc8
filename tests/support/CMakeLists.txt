# Shared fixtures: tiny named meshes, analytic patches, random generators.
# Files named *_gmsh.cpp need Gmsh and go to a separate library, so the core tests stay
# Eigen-only.
file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER support_sources EXCLUDE REGEX "_gmsh\\.cpp$")
file(GLOB support_gmsh_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_gmsh.cpp)
add_library(aniquad_test_support STATIC ${support_sources})
target_include_directories(aniquad_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aniquad_test_support PUBLIC aniquad::core GTest::gtest)
aniquad_warnings(aniquad_test_support)
if(support_gmsh_sources)
  add_library(aniquad_test_support_gmsh STATIC ${support_gmsh_sources})
  target_link_libraries(aniquad_test_support_gmsh PUBLIC aniquad_test_support gmsh::gmsh)
  aniquad_warnings(aniquad_test_support_gmsh)
endif()
