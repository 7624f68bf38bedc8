# aniquad::fe_solver: the small reference Poisson solver (P1 / Q1) that closes the adaptive loop.
file(GLOB fe_solver_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
aniquad_library(NAME fe_solver SOURCES ${fe_solver_sources} DEPS aniquad::core Eigen3::Eigen)
