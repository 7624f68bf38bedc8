# Tests of the closed adaptive loop (fe_bridge/adaptive_loop) and the log–log plot (io/draw_plot).
file(GLOB adaptive_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
aniquad_test(NAME adaptive_tests SOURCES ${adaptive_test_sources} DEPS aniquad::fe PkgConfig::CAIRO)  # cairo: the plot test reads the PNG back
