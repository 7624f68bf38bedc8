file(GLOB background_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
aniquad_test(NAME background_tests SOURCES ${background_test_sources} DEPS aniquad::background)
