# The systemic merging technique and its global post-processing: aniquad::core only.
file(GLOB smt_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
aniquad_library(NAME smt SOURCES ${smt_sources} DEPS aniquad::core)
