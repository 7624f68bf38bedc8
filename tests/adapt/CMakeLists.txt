# Tests of adapt/ (error estimator, metric).
file(GLOB adapt_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
aniquad_test(NAME adapt_tests SOURCES ${adapt_test_sources} DEPS aniquad::adapt aniquad::fe_solver aniquad_test_support)  # fe_solver: its grids as meshes
