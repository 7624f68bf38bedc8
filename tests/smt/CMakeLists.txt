aniquad_test(NAME smt_tests
  SOURCES test_smt_random.cpp test_smt_units.cpp test_smt_fallback.cpp test_smt_seam.cpp test_smt_smoothing.cpp test_smt_optimize.cpp test_smt_untangle.cpp test_smt_cavity.cpp
  DEPS aniquad::smt aniquad::background aniquad::cases aniquad_test_support_gmsh)
add_executable(smt_bench smt_bench.cpp)
target_link_libraries(smt_bench PRIVATE aniquad::smt aniquad_test_support_gmsh)
aniquad_warnings(smt_bench)
add_executable(smt_cases smt_cases.cpp)
target_link_libraries(smt_cases PRIVATE aniquad::smt aniquad::background aniquad::cases)
aniquad_warnings(smt_cases)
