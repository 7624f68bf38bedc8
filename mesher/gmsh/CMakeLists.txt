# The Gmsh adapter: the only code that includes gmsh.h.
file(GLOB gmsh_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
aniquad_library(NAME gmsh SOURCES ${gmsh_sources} DEPS aniquad::core gmsh::gmsh PRIVATE_DEPS fmt::fmt)
