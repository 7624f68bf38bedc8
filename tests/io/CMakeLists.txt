aniquad_test(NAME io_tests
             SOURCES io_fixtures.cpp test_roundtrip.cpp
             DEPS aniquad::io)
