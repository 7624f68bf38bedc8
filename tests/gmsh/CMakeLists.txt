file(GLOB gmsh_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
aniquad_test(NAME gmsh_tests SOURCES ${gmsh_test_sources} DEPS aniquad::gmsh)
