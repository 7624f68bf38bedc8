aniquad_test(NAME io_tests
             SOURCES io_fixtures.cpp test_roundtrip.cpp test_bad_files.cpp test_foreign.cpp
             DEPS aniquad::io)
