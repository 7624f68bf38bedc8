file(GLOB core_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
aniquad_test(NAME core_tests SOURCES ${core_test_sources} DEPS aniquad::core)
