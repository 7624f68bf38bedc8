# Tests of fe_bridge/solver (the reference FE solver of the adaptive loop).
file(GLOB solver_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
aniquad_test(NAME fe_solver_tests SOURCES ${solver_test_sources} DEPS aniquad::fe_solver aniquad_test_support)
