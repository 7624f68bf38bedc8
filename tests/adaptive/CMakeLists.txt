# Tests of the closed adaptive loop (fe_bridge/adaptive_loop) and the log–log plot (io/draw_plot).
aniquad_test(NAME adaptive_tests SOURCES test_adaptive_loop.cpp test_draw_plot.cpp DEPS aniquad::fe)
