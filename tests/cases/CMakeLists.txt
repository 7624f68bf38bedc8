file(GLOB cases_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
aniquad_test(NAME cases_tests SOURCES ${cases_test_sources} DEPS aniquad::cases)
