# Metric-conforming background triangles per patch: curves, parity, own remesher in (u,v).
file(GLOB background_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
aniquad_library(NAME background SOURCES ${background_sources} DEPS aniquad::core)
