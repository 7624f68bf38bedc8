# The built-in reference cases: OCC geometry (through mesher/gmsh) + analytic metric fields.
file(GLOB cases_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
aniquad_library(NAME cases SOURCES ${cases_sources} DEPS aniquad::gmsh aniquad::core)
